/* The netduinoplus2 board's drivers for what QEMU does not model (the
 * flash controller, the independent watchdog, RCC's oscillators, PLL
 * and reset flags), and its USART receive ring, on the host against a
 * register-level fake. The .c files are the image's own
 * (hal/mcu/boards/netduinoplus2/), built with -DND2_FAKE_REGS: every
 * register access goes through nd2_fake_read/nd2_fake_write below, which
 * act as the peripheral does (RM0090): the flash's key sequence and
 * LOCK, its BSY and error flags, write-protected IWDG_PR/RLR, ready
 * flags that come up or never do. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "board.h"
#include "it2_err.h"
#include "nd2.h"

/* ---- the fake ---- */

struct nd2_rcc nd2_fake_rcc;
struct nd2_flash nd2_fake_flash;
struct nd2_iwdg nd2_fake_iwdg;
struct nd2_usart nd2_fake_usart;
struct nd2_gpio nd2_fake_gpio;
#define PARAM_WORDS (2u * ND2_SECTOR_BYTES / 4u)
uint32_t nd2_fake_params[PARAM_WORDS];

static struct {
    /* flash controller */
    int key1_seen;
    int keys_refused;         /* a wrong key was written: locked until reset */
    uint32_t busy_per_op;     /* BSY reads after each operation starts */
    uint32_t busy_left;
    int busy_forever;
    uint32_t fail_flag;       /* error flag the next operation raises */
    uint32_t sr_reads;
    unsigned erases, programs, writes_while_busy;
    uint32_t erased_sector;
    uint32_t iwdg_rlr_at_erase, iwdg_pr_at_erase;
    unsigned dcache_resets;   /* DCRST written while DCEN was clear */
    /* RCC */
    int hse_starts, pll_locks, latency_sticks, switch_works;
    uint32_t acr_at_switch;
    /* IWDG */
    uint32_t kr_log[32];
    unsigned kr_n;
    int iwdg_access;
    uint32_t iwdg_busy_left;
    unsigned reload_while_updating;
    /* USART */
    uint8_t tx[64];
    unsigned tx_n;
} fk;

static int is_param(const nd2_reg *reg)
{
    return (const volatile uint32_t *)reg >= nd2_fake_params &&
           (const volatile uint32_t *)reg < nd2_fake_params + PARAM_WORDS;
}

uint32_t nd2_fake_read(const nd2_reg *reg)
{
    if (reg == &nd2_fake_flash.SR) {
        fk.sr_reads++;
        if (fk.busy_forever || fk.busy_left > 0u) {
            if (fk.busy_left > 0u) {
                fk.busy_left--;
            }
            return nd2_fake_flash.SR | FLASH_SR_BSY;
        }
        return nd2_fake_flash.SR;
    }
    if (reg == &nd2_fake_flash.ACR && fk.latency_sticks) {
        return nd2_fake_flash.ACR & ~FLASH_ACR_LATENCY_MASK;
    }
    if (reg == &nd2_fake_rcc.CR) {
        uint32_t v = nd2_fake_rcc.CR | RCC_CR_HSIRDY;
        if (fk.hse_starts && (v & RCC_CR_HSEON)) {
            v |= RCC_CR_HSERDY;
        }
        if (fk.pll_locks && (v & RCC_CR_PLLON)) {
            v |= RCC_CR_PLLRDY;
        }
        return v;
    }
    if (reg == &nd2_fake_rcc.CFGR) {
        uint32_t sw = nd2_fake_rcc.CFGR & RCC_CFGR_SW_MASK;
        return (nd2_fake_rcc.CFGR & ~RCC_CFGR_SWS_MASK) | ((fk.switch_works ? sw : 0u) << 2);
    }
    if (reg == &nd2_fake_iwdg.SR) {
        if (fk.iwdg_busy_left > 0u) {
            fk.iwdg_busy_left--;
            return IWDG_SR_PVU | IWDG_SR_RVU;
        }
        return 0u;
    }
    return *reg;
}

static void flash_operation_starts(void)
{
    fk.busy_left = fk.busy_per_op;
    nd2_fake_flash.SR |= fk.fail_flag;
}

static void flash_cr_write(uint32_t v)
{
    struct nd2_flash *fl = &nd2_fake_flash;
    if (fl->CR & FLASH_CR_LOCK) {
        return; /* write-protected while locked */
    }
    fl->CR = v & ~FLASH_CR_STRT;
    if ((v & FLASH_CR_STRT) && (v & FLASH_CR_SER)) {
        if (fk.busy_left > 0u) {
            fk.writes_while_busy++;
        }
        fk.erases++;
        fk.erased_sector = (v & FLASH_CR_SNB_MASK) >> FLASH_CR_SNB_SHIFT;
        fk.iwdg_pr_at_erase = nd2_fake_iwdg.PR;
        fk.iwdg_rlr_at_erase = nd2_fake_iwdg.RLR;
        if (fk.fail_flag == 0u && fk.erased_sector >= ND2_PARAMS_SECTOR) {
            uint32_t *w = nd2_fake_params + (fk.erased_sector - ND2_PARAMS_SECTOR) * (ND2_SECTOR_BYTES / 4u);
            for (size_t i = 0; i < ND2_SECTOR_BYTES / 4u; i++) {
                w[i] = BOARD_FLASH_ERASED;
            }
        }
        flash_operation_starts();
    }
}

static void flash_memory_write(nd2_reg *reg, uint32_t v)
{
    struct nd2_flash *fl = &nd2_fake_flash;
    if ((fl->CR & FLASH_CR_LOCK) || !(fl->CR & FLASH_CR_PG)) {
        fl->SR |= FLASH_SR_PGSERR; /* a write that is no programming */
        return;
    }
    if (fk.busy_left > 0u) {
        fk.writes_while_busy++;
    }
    fk.programs++;
    if (fk.fail_flag == 0u) {
        *reg &= v; /* NOR: programming only clears bits */
    }
    flash_operation_starts();
}

void nd2_fake_write(nd2_reg *reg, uint32_t v)
{
    if (reg == &nd2_fake_flash.KEYR) {
        if (fk.keys_refused) {
            return;
        }
        if (v == FLASH_KEY1 && !fk.key1_seen) {
            fk.key1_seen = 1;
        } else if (v == FLASH_KEY2 && fk.key1_seen) {
            nd2_fake_flash.CR &= ~FLASH_CR_LOCK;
            fk.key1_seen = 0;
        } else {
            fk.keys_refused = 1;
        }
    } else if (reg == &nd2_fake_flash.CR) {
        if ((nd2_fake_flash.CR & FLASH_CR_LOCK) == 0u && (v & FLASH_CR_LOCK)) {
            nd2_fake_flash.CR = FLASH_CR_LOCK; /* LOCK clears PG and SER too */
            return;
        }
        flash_cr_write(v);
    } else if (reg == &nd2_fake_flash.SR) {
        nd2_fake_flash.SR &= ~(v & (FLASH_SR_ERRORS | FLASH_SR_EOP));
    } else if (is_param(reg)) {
        flash_memory_write(reg, v);
    } else if (reg == &nd2_fake_flash.ACR) {
        if ((v & FLASH_ACR_DCRST) && !(nd2_fake_flash.ACR & FLASH_ACR_DCEN) && !(v & FLASH_ACR_DCEN)) {
            fk.dcache_resets++;
        }
        nd2_fake_flash.ACR = v;
    } else if (reg == &nd2_fake_rcc.CFGR) {
        if ((v & RCC_CFGR_SW_MASK) == RCC_CFGR_SW_PLL) {
            fk.acr_at_switch = nd2_fake_flash.ACR;
        }
        nd2_fake_rcc.CFGR = v;
    } else if (reg == &nd2_fake_rcc.CSR) {
        nd2_fake_rcc.CSR = (v & RCC_CSR_RMVF) ? (nd2_fake_rcc.CSR & ~RCC_CSR_FLAGS) : v;
    } else if (reg == &nd2_fake_iwdg.KR) {
        if (fk.kr_n < 32u) {
            fk.kr_log[fk.kr_n++] = v;
        }
        if (v == IWDG_KEY_RELOAD && fk.iwdg_busy_left > 0u) {
            fk.reload_while_updating++;
        }
        fk.iwdg_access = v == IWDG_KEY_ACCESS; /* any other key protects PR and RLR again */
    } else if (reg == &nd2_fake_iwdg.PR || reg == &nd2_fake_iwdg.RLR) {
        if (fk.iwdg_access) {
            *reg = v;
            fk.iwdg_busy_left = 20u; /* the update crosses into the LSI domain */
        }
    } else if (reg == &nd2_fake_usart.DR) {
        if (fk.tx_n < sizeof fk.tx) {
            fk.tx[fk.tx_n++] = (uint8_t)v;
        }
    } else {
        *reg = v;
    }
}

/* Reset values (RM0090): the flash locked, IWDG PR 0 / RLR 0xFFF, RCC
 * with HSI on; a USART with an empty transmitter. */
static int setup(void **state)
{
    (void)state;
    memset(&fk, 0, sizeof fk);
    memset(&nd2_fake_rcc, 0, sizeof nd2_fake_rcc);
    memset(&nd2_fake_flash, 0, sizeof nd2_fake_flash);
    memset(&nd2_fake_iwdg, 0, sizeof nd2_fake_iwdg);
    memset(&nd2_fake_usart, 0, sizeof nd2_fake_usart);
    memset(nd2_fake_params, 0xFF, sizeof nd2_fake_params);
    nd2_fake_flash.CR = FLASH_CR_LOCK;
    nd2_fake_iwdg.RLR = IWDG_RLR_MAX;
    nd2_fake_rcc.CR = RCC_CR_HSION;
    nd2_fake_usart.SR = USART_SR_TXE | USART_SR_TC;
    fk.hse_starts = fk.pll_locks = fk.switch_works = 1;
    fk.busy_per_op = 3u;
    /* The watchdog's state is the driver's own: a period of 0 is "not
     * started", as after a reset. */
    return 0;
}

/* ---- the register maps ---- */

static void test_register_offsets_are_those_of_rm0090(void **state)
{
    (void)state;
    assert_int_equal(offsetof(struct nd2_rcc, CFGR), 0x08);
    assert_int_equal(offsetof(struct nd2_rcc, AHB1ENR), 0x30);
    assert_int_equal(offsetof(struct nd2_rcc, APB2ENR), 0x44);
    assert_int_equal(offsetof(struct nd2_rcc, BDCR), 0x70);
    assert_int_equal(offsetof(struct nd2_rcc, CSR), 0x74);
    assert_int_equal(offsetof(struct nd2_flash, SR), 0x0C);
    assert_int_equal(offsetof(struct nd2_flash, CR), 0x10);
    assert_int_equal(offsetof(struct nd2_iwdg, SR), 0x0C);
    assert_int_equal(offsetof(struct nd2_usart, CR1), 0x0C);
    assert_int_equal(offsetof(struct nd2_usart, GTPR), 0x18);
    assert_int_equal(offsetof(struct nd2_gpio, AFR[1]), 0x24);
}

/* ---- the flash controller ---- */

static void test_unlock_takes_the_two_keys_in_order(void **state)
{
    (void)state;
    assert_int_equal(nd2_flash_unlock(), IT2_OK);
    assert_int_equal(nd2_fake_flash.CR & FLASH_CR_LOCK, 0);
    assert_false(fk.keys_refused);
}

static void test_programming_is_refused_while_the_controller_stays_locked(void **state)
{
    (void)state;
    fk.keys_refused = 1; /* a wrong key earlier: locked until reset */
    uint32_t w = 0x12345678u;
    assert_int_equal(nd2_flash_program_words(ND2_PARAMS_BASE, &w, 1), IT2_E_IO);
    assert_int_equal(fk.programs, 0);
    assert_int_equal(nd2_fake_params[0], BOARD_FLASH_ERASED);
}

static void test_programming_writes_the_words_and_locks_again(void **state)
{
    (void)state;
    uint32_t w[3] = { 0x11111111u, 0x22222222u, 0x00000000u };
    assert_int_equal(board_flash_program(0, 7, w, 3), IT2_OK);
    assert_memory_equal(&nd2_fake_params[7], w, sizeof w);
    assert_int_equal(fk.programs, 3);
    assert_int_not_equal(nd2_fake_flash.CR & FLASH_CR_LOCK, 0);
    assert_int_equal(nd2_fake_flash.CR & FLASH_CR_PG, 0);
}

static void test_each_word_waits_for_busy_to_clear(void **state)
{
    (void)state;
    fk.busy_per_op = 50u;
    uint32_t w[4] = { 1u, 2u, 3u, 4u };
    assert_int_equal(board_flash_program(1, 0, w, 4), IT2_OK);
    assert_int_equal(fk.writes_while_busy, 0);
    assert_int_equal(nd2_fake_params[ND2_SECTOR_BYTES / 4u + 3u], 4u);
}

static void test_a_controller_busy_for_ever_times_out_after_a_bounded_wait(void **state)
{
    (void)state;
    fk.busy_forever = 1;
    uint32_t w = 0u;
    assert_int_equal(board_flash_program(0, 0, &w, 1), IT2_E_TIMEOUT);
    assert_true(fk.sr_reads <= ND2_FLASH_WORD_POLLS + 4u);
    assert_int_equal(fk.programs, 0);
    assert_int_not_equal(nd2_fake_flash.CR & FLASH_CR_LOCK, 0);
}

static void test_a_programming_error_flag_is_an_io_error_and_cleared(void **state)
{
    (void)state;
    fk.fail_flag = FLASH_SR_PGPERR;
    uint32_t w = 0x5A5A5A5Au;
    assert_int_equal(board_flash_program(0, 0, &w, 1), IT2_E_IO);
    fk.fail_flag = 0u;
    assert_int_equal(nd2_fake_flash.SR & FLASH_SR_ERRORS, 0);
}

static void test_a_write_protection_error_ends_the_programming_at_that_word(void **state)
{
    (void)state;
    fk.fail_flag = FLASH_SR_WRPERR;
    uint32_t w[3] = { 1u, 2u, 3u };
    assert_int_equal(board_flash_program(0, 0, w, 3), IT2_E_IO);
    assert_int_equal(fk.programs, 1);
}

static void test_error_flags_left_from_before_are_cleared_not_reported(void **state)
{
    (void)state;
    nd2_fake_flash.SR = FLASH_SR_PGSERR | FLASH_SR_PGAERR;
    uint32_t w = 0xCAFEF00Du;
    assert_int_equal(board_flash_program(0, 0, &w, 1), IT2_OK);
    assert_int_equal(nd2_fake_params[0], 0xCAFEF00Du);
}

static void test_a_word_that_was_not_erased_does_not_read_back_and_is_an_io_error(void **state)
{
    (void)state;
    uint32_t a = 0x0000FFFFu, b = 0xFFFF0000u;
    assert_int_equal(board_flash_program(0, 9, &a, 1), IT2_OK);
    assert_int_equal(board_flash_program(0, 9, &b, 1), IT2_E_IO);
    assert_int_equal(nd2_fake_params[9], 0u);
}

static void test_writes_outside_the_slots_are_refused(void **state)
{
    (void)state;
    uint32_t w[2] = { 0u, 0u };
    size_t n = board_flash_slot_size() / 4u;
    assert_int_equal(board_flash_program(0, n - 1u, w, 2), IT2_E_INVAL);
    assert_int_equal(board_flash_program(2, 0, w, 1), IT2_E_INVAL);
    assert_int_equal(board_flash_erase(2), IT2_E_INVAL);
    assert_int_equal(fk.programs + fk.erases, 0);
}

static void test_erasing_slot_1_erases_sector_11_and_locks_again(void **state)
{
    (void)state;
    nd2_fake_params[ND2_SECTOR_BYTES / 4u + 5u] = 0u;
    nd2_fake_params[5] = 0u;
    assert_int_equal(board_flash_erase(1), IT2_OK);
    assert_int_equal(fk.erased_sector, 11);
    assert_int_equal(board_flash_slot(1)[5], BOARD_FLASH_ERASED);
    assert_int_equal(board_flash_slot(0)[5], 0u);
    assert_int_not_equal(nd2_fake_flash.CR & FLASH_CR_LOCK, 0);
    assert_int_equal(nd2_fake_flash.CR & FLASH_CR_SER, 0);
}

static void test_the_data_cache_is_reset_after_an_erase_while_disabled(void **state)
{
    (void)state;
    nd2_fake_flash.ACR = FLASH_ACR_ICEN | FLASH_ACR_DCEN | 5u;
    assert_int_equal(board_flash_erase(0), IT2_OK);
    assert_true(fk.dcache_resets >= 1u);
    assert_int_equal(nd2_fake_flash.ACR, FLASH_ACR_ICEN | FLASH_ACR_DCEN | 5u);
}

static void test_an_erase_error_flag_is_an_io_error(void **state)
{
    (void)state;
    fk.fail_flag = FLASH_SR_WRPERR;
    assert_int_equal(board_flash_erase(0), IT2_E_IO);
}

static void test_the_slots_are_sectors_10_and_11(void **state)
{
    (void)state;
    assert_int_equal(board_flash_slot_size(), 128u * 1024u);
    assert_ptr_equal(board_flash_slot(0), nd2_fake_params);
    assert_ptr_equal(board_flash_slot(1), nd2_fake_params + 128u * 1024u / 4u);
}

/* ---- the independent watchdog ---- */

/* Its period from PR and RLR at the nominal LSI, in ms. */
static uint32_t iwdg_ms(uint32_t pr, uint32_t rlr)
{
    return (uint32_t)((uint64_t)(4u << pr) * (rlr + 1u) * 1000u / ND2_LSI_HZ);
}

static void test_watchdog_start_writes_the_start_access_and_reload_keys_in_order(void **state)
{
    (void)state;
    board_watchdog_start(500u);
    assert_int_equal(fk.kr_n, 3);
    assert_int_equal(fk.kr_log[0], IWDG_KEY_START);
    assert_int_equal(fk.kr_log[1], IWDG_KEY_ACCESS);
    assert_int_equal(fk.kr_log[2], IWDG_KEY_RELOAD);
}

static void test_watchdog_period_is_the_one_asked_for_at_the_nominal_lsi(void **state)
{
    (void)state;
    board_watchdog_start(500u);
    assert_int_equal(iwdg_ms(nd2_fake_iwdg.PR, nd2_fake_iwdg.RLR), 500);
    board_watchdog_start(20u);
    assert_int_equal(iwdg_ms(nd2_fake_iwdg.PR, nd2_fake_iwdg.RLR), 20);
    board_watchdog_start(30000u); /* a coarser prescaler once RLR's 12 bits run out */
    assert_true(nd2_fake_iwdg.RLR <= IWDG_RLR_MAX);
    assert_int_equal(iwdg_ms(nd2_fake_iwdg.PR, nd2_fake_iwdg.RLR), 30000);
}

static void test_watchdog_reloads_only_after_the_update_flags_clear(void **state)
{
    (void)state;
    board_watchdog_start(500u);
    assert_int_equal(fk.reload_while_updating, 0);
    assert_int_equal(fk.iwdg_busy_left, 0);
}

static void test_watchdog_kick_is_the_reload_key(void **state)
{
    (void)state;
    board_watchdog_start(500u);
    fk.kr_n = 0;
    board_watchdog_kick();
    assert_int_equal(fk.kr_n, 1);
    assert_int_equal(fk.kr_log[0], IWDG_KEY_RELOAD);
}

static void test_the_watchdog_is_lengthened_for_an_erase_and_set_back_after(void **state)
{
    (void)state;
    board_watchdog_start(500u);
    assert_int_equal(board_flash_erase(0), IT2_OK);
    assert_true(iwdg_ms(fk.iwdg_pr_at_erase, fk.iwdg_rlr_at_erase) >= ND2_ERASE_WATCHDOG_MS);
    assert_int_equal(iwdg_ms(nd2_fake_iwdg.PR, nd2_fake_iwdg.RLR), 500);
}

/* ---- clocks ---- */

static void test_clock_runs_the_pll_at_168_mhz_when_hse_and_the_pll_come_up(void **state)
{
    (void)state;
    nd2_clock_init();
    assert_int_equal(nd2_clocks()->source, ND2_CLOCK_PLL);
    assert_int_equal(nd2_clocks()->core_hz, 168000000u);
    assert_int_equal(nd2_clocks()->apb2_hz, 84000000u);
    assert_int_equal(nd2_fake_rcc.CFGR & RCC_CFGR_SW_MASK, RCC_CFGR_SW_PLL);
}

static void test_clock_sets_five_wait_states_before_switching_to_the_pll(void **state)
{
    (void)state;
    nd2_clock_init();
    assert_int_equal(fk.acr_at_switch & FLASH_ACR_LATENCY_MASK, 5);
}

static void test_pll_settings_give_168_mhz_and_48_mhz_from_the_crystal(void **state)
{
    (void)state;
    nd2_clock_init();
    uint32_t c = nd2_fake_rcc.PLLCFGR;
    uint32_t m = c & 0x3Fu, n = (c >> 6) & 0x1FFu, p = 2u * (((c >> 16) & 3u) + 1u), q = (c >> 24) & 0xFu;
    assert_int_not_equal(c & RCC_PLLCFGR_SRC_HSE, 0);
    assert_int_equal(ND2_HSE_HZ / m, 1000000u); /* VCO input 1 MHz */
    assert_int_equal(ND2_HSE_HZ / m * n / p, 168000000u);
    assert_int_equal(ND2_HSE_HZ / m * n / q, 48000000u);
}

static void test_clock_falls_back_to_hsi_when_hse_never_starts(void **state)
{
    (void)state;
    fk.hse_starts = 0; /* also QEMU's case: its RCC reads 0 */
    nd2_clock_init();
    assert_int_equal(nd2_clocks()->source, ND2_CLOCK_HSI_NO_HSE);
    assert_int_equal(nd2_clocks()->core_hz, 16000000u);
    assert_int_equal(nd2_fake_rcc.CFGR & RCC_CFGR_SW_MASK, RCC_CFGR_SW_HSI);
    assert_int_equal(nd2_fake_flash.ACR & FLASH_ACR_LATENCY_MASK, 0);
}

static void test_clock_falls_back_to_hsi_and_stops_hse_when_the_pll_never_locks(void **state)
{
    (void)state;
    fk.pll_locks = 0;
    nd2_clock_init();
    assert_int_equal(nd2_clocks()->source, ND2_CLOCK_HSI_NO_PLL);
    assert_int_equal(nd2_fake_rcc.CR & (RCC_CR_HSEON | RCC_CR_PLLON), 0);
    assert_int_equal(nd2_clocks()->apb2_hz, 16000000u);
}

static void test_clock_stays_on_hsi_when_the_wait_states_do_not_take(void **state)
{
    (void)state;
    fk.latency_sticks = 1;
    nd2_clock_init();
    assert_int_equal(nd2_clocks()->source, ND2_CLOCK_HSI_NO_LATENCY);
    assert_int_equal(fk.acr_at_switch, 0); /* never switched to the PLL */
}

static void test_clock_falls_back_when_the_switch_to_the_pll_never_shows(void **state)
{
    (void)state;
    fk.switch_works = 0;
    nd2_clock_init();
    assert_int_equal(nd2_clocks()->source, ND2_CLOCK_HSI_NO_SWITCH);
    assert_int_equal(nd2_fake_rcc.CFGR & RCC_CFGR_SW_MASK, RCC_CFGR_SW_HSI);
    assert_int_equal(nd2_fake_flash.ACR & FLASH_ACR_LATENCY_MASK, 0);
}

/* ---- reset cause ---- */

static void test_reset_by_the_watchdog_reads_iwdgrstf_and_clears_the_flags(void **state)
{
    (void)state;
    nd2_fake_rcc.CSR = RCC_CSR_IWDGRSTF | RCC_CSR_PINRSTF;
    nd2_reset_cause_init();
    assert_int_equal(board_reset_cause(), BOARD_RESET_WATCHDOG);
    assert_int_equal(nd2_fake_rcc.CSR & RCC_CSR_FLAGS, 0);
}

static void test_power_on_sets_porrstf_with_pinrstf_and_is_a_power_reset(void **state)
{
    (void)state;
    nd2_fake_rcc.CSR = RCC_CSR_PORRSTF | RCC_CSR_PINRSTF | RCC_CSR_BORRSTF;
    nd2_reset_cause_init();
    assert_int_equal(board_reset_cause(), BOARD_RESET_POWER);
}

static void test_a_software_reset_is_other(void **state)
{
    (void)state;
    nd2_fake_rcc.CSR = RCC_CSR_SFTRSTF;
    nd2_reset_cause_init();
    assert_int_equal(board_reset_cause(), BOARD_RESET_OTHER);
}

/* QEMU: RCC_CSR reads 0; the .noinit word tells a later start from the
 * first (a start with flags sets it, as any start does). */
static void test_with_no_reset_flags_a_later_start_is_told_from_the_first_by_noinit(void **state)
{
    (void)state;
    nd2_fake_rcc.CSR = RCC_CSR_PORRSTF;
    nd2_reset_cause_init(); /* the word now says booted */
    nd2_fake_rcc.CSR = 0u;
    nd2_reset_cause_init();
    assert_int_equal(board_reset_cause(), BOARD_RESET_OTHER);
}

/* ---- USART1's receive ring ---- */

static void receive(uint8_t b)
{
    nd2_fake_usart.DR = b;
    nd2_fake_usart.SR |= USART_SR_RXNE;
    USART1_IRQHandler();
    nd2_fake_usart.SR &= ~USART_SR_RXNE;
}

static void test_uart_init_sets_115200_at_pclk2_and_the_receive_interrupt(void **state)
{
    (void)state;
    nd2_uart_init(84000000u);
    assert_int_equal(nd2_fake_usart.BRR, 729); /* 84 MHz / 115200 = 45.5625: 0x2D9 */
    uint32_t want = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE;
    assert_int_equal(nd2_fake_usart.CR1 & want, want);
}

static void test_received_bytes_come_out_of_the_ring_in_order(void **state)
{
    (void)state;
    nd2_uart_init(84000000u);
    assert_int_equal(board_uart_getc(), -1);
    for (unsigned i = 0; i < 300u; i++) { /* past the ring's wrap */
        receive((uint8_t)i);
        assert_int_equal(board_uart_getc(), (int)(i & 0xFFu));
    }
    assert_int_equal(board_uart_getc(), -1);
}

static void test_a_byte_with_no_room_in_the_ring_is_dropped_and_counted(void **state)
{
    (void)state;
    nd2_uart_init(84000000u);
    for (unsigned i = 0; i < ND2_UART_RING + 9u; i++) {
        receive((uint8_t)i);
    }
    assert_int_equal(nd2_uart_dropped(), 10); /* the ring holds 255 */
    for (unsigned i = 0; i < ND2_UART_RING - 1u; i++) {
        assert_int_equal(board_uart_getc(), (int)i);
    }
    assert_int_equal(board_uart_getc(), -1);
}

static void test_an_overrun_is_counted_and_its_byte_kept(void **state)
{
    (void)state;
    nd2_uart_init(84000000u);
    nd2_fake_usart.SR |= USART_SR_ORE;
    receive(0x42u);
    assert_int_equal(nd2_uart_overruns(), 1);
    assert_int_equal(board_uart_getc(), 0x42);
}

static void test_putc_writes_the_byte_to_dr(void **state)
{
    (void)state;
    board_uart_putc(0xA5u);
    assert_int_equal(fk.tx_n, 1);
    assert_int_equal(fk.tx[0], 0xA5u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_register_offsets_are_those_of_rm0090, setup),
        cmocka_unit_test_setup(test_unlock_takes_the_two_keys_in_order, setup),
        cmocka_unit_test_setup(test_programming_is_refused_while_the_controller_stays_locked, setup),
        cmocka_unit_test_setup(test_programming_writes_the_words_and_locks_again, setup),
        cmocka_unit_test_setup(test_each_word_waits_for_busy_to_clear, setup),
        cmocka_unit_test_setup(test_a_controller_busy_for_ever_times_out_after_a_bounded_wait, setup),
        cmocka_unit_test_setup(test_a_programming_error_flag_is_an_io_error_and_cleared, setup),
        cmocka_unit_test_setup(test_a_write_protection_error_ends_the_programming_at_that_word, setup),
        cmocka_unit_test_setup(test_error_flags_left_from_before_are_cleared_not_reported, setup),
        cmocka_unit_test_setup(test_a_word_that_was_not_erased_does_not_read_back_and_is_an_io_error, setup),
        cmocka_unit_test_setup(test_writes_outside_the_slots_are_refused, setup),
        cmocka_unit_test_setup(test_erasing_slot_1_erases_sector_11_and_locks_again, setup),
        cmocka_unit_test_setup(test_the_data_cache_is_reset_after_an_erase_while_disabled, setup),
        cmocka_unit_test_setup(test_an_erase_error_flag_is_an_io_error, setup),
        cmocka_unit_test_setup(test_the_slots_are_sectors_10_and_11, setup),
        cmocka_unit_test_setup(test_watchdog_start_writes_the_start_access_and_reload_keys_in_order, setup),
        cmocka_unit_test_setup(test_watchdog_period_is_the_one_asked_for_at_the_nominal_lsi, setup),
        cmocka_unit_test_setup(test_watchdog_reloads_only_after_the_update_flags_clear, setup),
        cmocka_unit_test_setup(test_watchdog_kick_is_the_reload_key, setup),
        cmocka_unit_test_setup(test_the_watchdog_is_lengthened_for_an_erase_and_set_back_after, setup),
        cmocka_unit_test_setup(test_clock_runs_the_pll_at_168_mhz_when_hse_and_the_pll_come_up, setup),
        cmocka_unit_test_setup(test_clock_sets_five_wait_states_before_switching_to_the_pll, setup),
        cmocka_unit_test_setup(test_pll_settings_give_168_mhz_and_48_mhz_from_the_crystal, setup),
        cmocka_unit_test_setup(test_clock_falls_back_to_hsi_when_hse_never_starts, setup),
        cmocka_unit_test_setup(test_clock_falls_back_to_hsi_and_stops_hse_when_the_pll_never_locks, setup),
        cmocka_unit_test_setup(test_clock_stays_on_hsi_when_the_wait_states_do_not_take, setup),
        cmocka_unit_test_setup(test_clock_falls_back_when_the_switch_to_the_pll_never_shows, setup),
        cmocka_unit_test_setup(test_reset_by_the_watchdog_reads_iwdgrstf_and_clears_the_flags, setup),
        cmocka_unit_test_setup(test_power_on_sets_porrstf_with_pinrstf_and_is_a_power_reset, setup),
        cmocka_unit_test_setup(test_a_software_reset_is_other, setup),
        cmocka_unit_test_setup(test_with_no_reset_flags_a_later_start_is_told_from_the_first_by_noinit, setup),
        cmocka_unit_test_setup(test_uart_init_sets_115200_at_pclk2_and_the_receive_interrupt, setup),
        cmocka_unit_test_setup(test_received_bytes_come_out_of_the_ring_in_order, setup),
        cmocka_unit_test_setup(test_a_byte_with_no_room_in_the_ring_is_dropped_and_counted, setup),
        cmocka_unit_test_setup(test_an_overrun_is_counted_and_its_byte_kept, setup),
        cmocka_unit_test_setup(test_putc_writes_the_byte_to_dr, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
