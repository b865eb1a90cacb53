/* netduinoplus2 (STM32F405RG): vector table, fault handler, init. */
#include "board.h"
#include "nd2.h"

void Reset_Handler(void);
void SysTick_Handler(void);
void nd2_fault(void);

extern uint32_t __stack_end__[];

#define ND2_IRQS 82u /* the STM32F405's peripheral interrupts, 0 to 81 */

/* The core exceptions, and USART1's interrupt, the one the image
 * enables; every other entry is a fault. The table is at the start of
 * flash, which the part aliases at 0 and boots from; its 98 words need
 * 512-byte alignment for VTOR, which 0x08000000 has. */
#define F nd2_fault
__attribute__((section(".isr_vector"), used))
static void (*const nd2_vectors[16u + ND2_IRQS])(void) = {
    (void (*)(void))(uintptr_t)__stack_end__,
    Reset_Handler,
    F, /* NMI: the clock security system's, not on */
    F, F, F, F, /* HardFault, MemManage, BusFault, UsageFault */
    0, 0, 0, 0,
    F, F, /* SVCall, DebugMonitor */
    0,
    F, /* PendSV */
    SysTick_Handler,
    F, F, F, F, F, F, F, F, /* IRQ 0 */
    F, F, F, F, F, F, F, F,
    F, F, F, F, F, F, F, F,
    F, F, F, F, F, F, F, F,
    F, F, F, F, F, USART1_IRQHandler, F, F, /* IRQ 37: USART1 */
    F, F, F, F, F, F, F, F,
    F, F, F, F, F, F, F, F,
    F, F, F, F, F, F, F, F,
    F, F, F, F, F, F, F, F,
    F, F, F, F, F, F, F, F,
    F, F,
};
#undef F

/* An exception nothing handles: board_exit with 128 + its number (QEMU:
 * the exit status; the real part: stopped, the watchdog resets it). */
void nd2_fault(void)
{
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    board_exit(128 + (int)(ipsr & 0x1FFu));
}

void board_init(void)
{
    nd2_reset_cause_init();
    nd2_clock_init();
    nd2_uart_init(nd2_clocks()->apb2_hz);
    nd2_tick_init(nd2_systick_hz());
    __asm__ volatile("cpsie i" ::: "memory");
}
