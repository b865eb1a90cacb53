/* SysTick on the core clock, one interrupt per millisecond extending the
 * 24-bit down-counter to 64 bits (168,000 counts per period at 168 MHz,
 * within its 24 bits). The same reading as mps2-an386's: a reload whose
 * interrupt is still pending is seen in ICSR with interrupts masked, so
 * the clock never goes back. */
#include "board.h"
#include "nd2.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_CSR_ENABLE 0x1u
#define SYST_CSR_TICKINT 0x2u
#define SYST_CSR_CLKSOURCE 0x4u /* 1: the core clock */
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)
#define SCB_ICSR_PENDSTSET (1u << 26)

void SysTick_Handler(void);

static volatile uint64_t tick_periods;
static uint64_t tick_last; /* the last time read: time never goes back */
static uint32_t tick_period, tick_hz;

void SysTick_Handler(void)
{
    tick_periods++;
}

void nd2_tick_init(uint32_t hz)
{
    tick_hz = hz;
    tick_period = hz / 1000u;
    SYST_RVR = tick_period - 1u;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_TICKINT | SYST_CSR_ENABLE;
}

uint64_t board_clock_ticks(void)
{
    uint32_t primask;
    __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    uint64_t periods = tick_periods;
    uint32_t v = SYST_CVR;
    if (SCB_ICSR & SCB_ICSR_PENDSTSET) {
        v = SYST_CVR;
        periods++;
    }
    uint64_t t = periods * tick_period + (tick_period - 1u - v);
    if (t < tick_last) {
        t += tick_period;
    }
    tick_last = t;
    __asm__ volatile("msr primask, %0" ::"r"(primask) : "memory");
    return t;
}

uint32_t board_clock_hz(void)
{
    return tick_hz;
}
