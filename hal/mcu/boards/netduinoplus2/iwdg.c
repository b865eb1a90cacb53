/* The STM32F405's independent watchdog (IWDG), on the LSI oscillator
 * (32 kHz nominal, 17 to 47 kHz across parts and temperature, so a
 * period is good to a factor of about 1.5 either way; MCU_WATCHDOG_MS is
 * 500 ms against control steps of under 1 ms).
 *
 * Start: the start key (0xCCCC, which also starts the LSI), the access
 * key (0x5555) that opens PR and RLR for writing, the prescaler and the
 * reload, a wait until the update flags (PVU, RVU) clear, and the reload
 * key (0xAAAA) so the new period counts from now. A kick is the reload
 * key. Nothing stops the watchdog but a reset; it resets the part
 * outright (no early interrupt), and RCC_CSR's IWDGRSTF says so after
 * (rcc.c). QEMU's netduinoplus2 has no IWDG model: the writes go nowhere
 * and no watchdog reset happens there. */
#include "board.h"
#include "it2_err.h"
#include "nd2.h"

static uint32_t nd2_wdog_ms;

/* Prescaler code (0: /4 ... 6: /256) and reload for ms at the nominal
 * LSI: the finest prescaler whose reload fits 12 bits. */
static void period(uint32_t ms, uint32_t *pr, uint32_t *rlr)
{
    uint32_t code = 0;
    uint64_t ticks = 0;
    for (; code < 6u; code++) {
        ticks = (uint64_t)ms * ND2_LSI_HZ / 1000u / (4u << code);
        if (ticks <= IWDG_RLR_MAX + 1u) {
            break;
        }
    }
    ticks = (uint64_t)ms * ND2_LSI_HZ / 1000u / (4u << code);
    if (ticks < 1u) {
        ticks = 1u;
    }
    if (ticks > IWDG_RLR_MAX + 1u) {
        ticks = IWDG_RLR_MAX + 1u;
    }
    *pr = code;
    *rlr = (uint32_t)ticks - 1u;
}

int nd2_iwdg_set_timeout(uint32_t timeout_ms)
{
    struct nd2_iwdg *w = ND2_IWDG;
    uint32_t pr, rlr;
    period(timeout_ms, &pr, &rlr);
    ND2_WR(w->KR, IWDG_KEY_ACCESS);
    ND2_WR(w->PR, pr);
    ND2_WR(w->RLR, rlr);
    int err = IT2_E_TIMEOUT;
    for (uint32_t i = 0; i < ND2_IWDG_POLLS; i++) {
        if (!(ND2_RD(w->SR) & (IWDG_SR_PVU | IWDG_SR_RVU))) {
            err = IT2_OK;
            break;
        }
    }
    ND2_WR(w->KR, IWDG_KEY_RELOAD);
    return err;
}

uint32_t nd2_iwdg_timeout(void)
{
    return nd2_wdog_ms;
}

void board_watchdog_start(uint32_t timeout_ms)
{
    struct nd2_iwdg *w = ND2_IWDG;
    ND2_WR(w->KR, IWDG_KEY_START);
    (void)nd2_iwdg_set_timeout(timeout_ms); /* on a timeout the old period (reset: 512 ms) holds */
    nd2_wdog_ms = timeout_ms;
}

void board_watchdog_kick(void)
{
    if (nd2_wdog_ms != 0u) {
        ND2_WR(ND2_IWDG->KR, IWDG_KEY_RELOAD);
    }
}
