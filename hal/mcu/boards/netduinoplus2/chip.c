/* What the real part's image has where the QEMU image has qemu.c: the
 * parameter slots in flash (flash.c, linked with this file), SysTick on
 * the core clock the clock setup ended with, and an end that stops the
 * core: with interrupts off it waits for the watchdog, which resets the
 * part (the motors were stopped before; nothing hears an exit status). */
#include "board.h"
#include "nd2.h"

uint32_t nd2_systick_hz(void)
{
    return nd2_clocks()->core_hz;
}

void board_exit(int code)
{
    (void)code;
    __asm__ volatile("cpsid i" ::: "memory");
    for (;;) {
        __asm__ volatile("wfi");
    }
}
