/* Clocks and the reset cause of the STM32F405 (RCC, the flash wait
 * states).
 *
 * The clock setup is the real part's: HSE on, the PLL from it to
 * 168 MHz (VCO input 1 MHz, VCO 336 MHz, P /2, Q /7 for a 48 MHz USB
 * clock), the flash's wait states raised before the core goes faster
 * (the flash is read one wait state per 30 MHz at 2.7-3.6 V), APB1 /4
 * (42 MHz, its maximum), APB2 /2 (84 MHz), then SYSCLK switched to the
 * PLL. Every ready flag is waited for a bounded number of polls: QEMU
 * stubs RCC (every register reads 0), and a real board may have a dead
 * crystal. Whatever fails leaves the core on HSI (16 MHz, the reset
 * clock) at 0 wait states, and says so in nd2_clocks()->source. */
#include "board.h"
#include "nd2.h"

static struct nd2_clocks nd2_clk;

/* Wait until (reg & mask) == want; 1 when it got there. */
static int wait_for(const nd2_reg *reg, uint32_t mask, uint32_t want)
{
    for (uint32_t i = 0; i < ND2_RCC_POLLS; i++) {
        if ((ND2_RD(*reg) & mask) == want) {
            return 1;
        }
    }
    return 0;
}

/* Back to HSI: the switch first, the wait states after (a core slower
 * than the flash needs no wait states; one faster than them crashes). */
static void fall_back(struct nd2_clocks *out, enum nd2_clock_source why)
{
    struct nd2_rcc *rcc = ND2_RCC;
    struct nd2_flash *fl = ND2_FLASH;
    ND2_WR(rcc->CFGR, RCC_CFGR_SW_HSI);
    (void)wait_for(&rcc->CFGR, RCC_CFGR_SWS_MASK, 0u);
    ND2_WR(rcc->CR, (ND2_RD(rcc->CR) & ~(RCC_CR_PLLON | RCC_CR_HSEON)) | RCC_CR_HSION);
    ND2_WR(fl->ACR, FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN);
    out->core_hz = ND2_HSI_HZ;
    out->apb2_hz = ND2_HSI_HZ;
    out->source = (uint8_t)why;
}

void nd2_clock_init(void)
{
    struct nd2_clocks *out = &nd2_clk;
    struct nd2_rcc *rcc = ND2_RCC;
    struct nd2_flash *fl = ND2_FLASH;
    const uint32_t m = ND2_HSE_HZ / 1000000u; /* VCO input 1 MHz */
    const uint32_t n = 336u, q = 7u; /* and P = 2: PLLP's field 0 */

    ND2_WR(rcc->CR, ND2_RD(rcc->CR) | RCC_CR_HSEON);
    if (!wait_for(&rcc->CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) {
        fall_back(out, ND2_CLOCK_HSI_NO_HSE);
        return;
    }
    ND2_WR(rcc->PLLCFGR, RCC_PLLCFGR_SRC_HSE | m | (n << 6) | (q << 24));
    ND2_WR(rcc->CR, ND2_RD(rcc->CR) | RCC_CR_PLLON);
    if (!wait_for(&rcc->CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        fall_back(out, ND2_CLOCK_HSI_NO_PLL);
        return;
    }
    ND2_WR(fl->ACR, FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN | ND2_PLL_WAIT_STATES);
    if ((ND2_RD(fl->ACR) & FLASH_ACR_LATENCY_MASK) != ND2_PLL_WAIT_STATES) {
        fall_back(out, ND2_CLOCK_HSI_NO_LATENCY);
        return;
    }
    ND2_WR(rcc->CFGR, RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2 | RCC_CFGR_SW_PLL);
    if (!wait_for(&rcc->CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLL)) {
        fall_back(out, ND2_CLOCK_HSI_NO_SWITCH);
        return;
    }
    out->core_hz = ND2_PLL_HZ;
    out->apb2_hz = ND2_PLL_HZ / 2u;
    out->source = ND2_CLOCK_PLL;
}

const struct nd2_clocks *nd2_clocks(void)
{
    return &nd2_clk;
}

/* ---- why the board started ---- */

#define ND2_BOOTED 0x544F4F42u /* "BOOT" */

static BOARD_NOINIT volatile uint32_t nd2_boot; /* ND2_BOOTED after the first start */
static int nd2_cause;

/* RCC_CSR's flags add up across resets until cleared (RMVF), so they
 * are read once and cleared. A power-on sets PORRSTF with PINRSTF (the
 * supervisor holds the pin), so the power flags come first. QEMU's RCC
 * reads 0: there a word in .noinit tells the first start from a later
 * one, as on mps2-an386 (QEMU starts with RAM zeroed), and no watchdog
 * reset exists (QEMU has no IWDG model). */
void nd2_reset_cause_init(void)
{
    struct nd2_rcc *rcc = ND2_RCC;
    uint32_t csr = ND2_RD(rcc->CSR);
    if (csr & (RCC_CSR_PORRSTF | RCC_CSR_BORRSTF)) {
        nd2_cause = BOARD_RESET_POWER;
    } else if (csr & (RCC_CSR_IWDGRSTF | RCC_CSR_WWDGRSTF)) {
        nd2_cause = BOARD_RESET_WATCHDOG;
    } else if (csr & RCC_CSR_FLAGS) {
        nd2_cause = BOARD_RESET_OTHER;
    } else {
        nd2_cause = nd2_boot == ND2_BOOTED ? BOARD_RESET_OTHER : BOARD_RESET_POWER;
    }
    ND2_WR(rcc->CSR, ND2_RD(rcc->CSR) | RCC_CSR_RMVF);
    nd2_boot = ND2_BOOTED;
}

int board_reset_cause(void)
{
    return nd2_cause;
}
