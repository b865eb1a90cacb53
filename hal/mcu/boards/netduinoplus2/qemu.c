/* What the QEMU image has where the real part's image has the flash and
 * its own clock (chip.c, flash.c): chosen at build time, the image for
 * QEMU links this file (board.mk's BOARD_SRCS), the one for the part
 * links chip.c and flash.c (BOARD_CHIP_SRCS).
 *
 * - Parameters in RAM: QEMU 7.2's netduinoplus2 maps the flash as ROM
 *   and stubs the flash controller, so nothing can be programmed there.
 *   The two slots are a NOLOAD section of SRAM (.params_ram) that the
 *   startup code leaves alone and a system reset keeps (QEMU reloads
 *   only the ELF segments with file bytes), with NOR rules emulated as
 *   on mps2-an386: erase sets ones, programming clears bits, a word that
 *   does not read back is IT2_E_IO. A slot is taken only when its magic
 *   and CRC check (mcu_params.c), so what RAM holds after a power-on
 *   does not load (but at the CRC's odds of 2^-32). Like mps2-an386's code memory, it does not outlive
 *   the QEMU process.
 * - SysTick counts at QEMU's fixed 168 MHz (hw/arm/netduinoplus2.c,
 *   SYSCLK_FRQ) whatever RCC is set to; QEMU's RCC reads 0, so the clock
 *   setup falls back to HSI (rcc.c), which is recorded and changes
 *   nothing here.
 * - The exit status goes to QEMU by semihosting. */
#include "board.h"
#include "it2_err.h"
#include "nd2.h"
#include "semihost.h"

#define ND2_QEMU_SYSCLK_HZ 168000000u
#define ND2_RAM_SLOT_WORDS (16384u / 4u) /* 16 KiB, as mps2-an386's */

static uint32_t nd2_params_ram[BOARD_FLASH_SLOTS][ND2_RAM_SLOT_WORDS]
    __attribute__((section(".params_ram"), aligned(4)));

uint32_t nd2_systick_hz(void)
{
    return ND2_QEMU_SYSCLK_HZ;
}

void board_exit(int code)
{
    semihost_exit(code);
}

size_t board_flash_slot_size(void)
{
    return sizeof nd2_params_ram[0];
}

const uint32_t *board_flash_slot(unsigned s)
{
    return nd2_params_ram[s];
}

int board_flash_erase(unsigned s)
{
    if (s >= BOARD_FLASH_SLOTS) {
        return IT2_E_INVAL;
    }
    volatile uint32_t *w = nd2_params_ram[s];
    for (size_t i = 0; i < ND2_RAM_SLOT_WORDS; i++) {
        w[i] = BOARD_FLASH_ERASED;
    }
    return IT2_OK;
}

int board_flash_program(unsigned s, size_t w, const uint32_t *words, size_t n)
{
    if (s >= BOARD_FLASH_SLOTS || w > ND2_RAM_SLOT_WORDS || n > ND2_RAM_SLOT_WORDS - w) {
        return IT2_E_INVAL;
    }
    volatile uint32_t *cell = nd2_params_ram[s] + w;
    int err = IT2_OK;
    for (size_t i = 0; i < n; i++) {
        cell[i] &= words[i];
        if (cell[i] != words[i]) {
            err = IT2_E_IO;
        }
    }
    return err;
}
