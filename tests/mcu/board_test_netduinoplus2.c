/* The netduinoplus2 board in QEMU 7.2, as far as QEMU models it: what
 * the startup code leaves, where the stack is, the clock setup against
 * QEMU's RCC stub (it falls back to HSI and says so; SysTick counts
 * QEMU's 168 MHz), the parameter slots in RAM with NOR rules, parameters
 * through the firmware's own save and load, and across a system reset
 * (SCB AIRCR SYSRESETREQ): the slots and .noinit kept, the reset told
 * from a power-on. One QEMU run, two starts. The flash controller, the
 * IWDG and RCC's PLL are QEMU stubs: tests/mcu/test_nd2_regs.c. */
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "board.h"
#include "hal.h"
#include "it2_err.h"
#include "mcu_harness.h"
#include "mcu_params.h"
#include "nd2.h"
#include "net/it2fnn.h"

int main(void);

#define CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_AIRCR (*(volatile uint32_t *)0xE000ED0Cu)
#define SCB_AIRCR_SYSRESETREQ 0x05FA0004u
#define STATE_MAGIC 0x3244464Eu /* "NFD2" */

extern uint32_t __stack_start__[], __stack_end__[], __data_start__[];

/* What the test keeps across the reset. */
static BOARD_NOINIT struct {
    uint32_t magic, boot;
    struct harness_saved h;
    struct it2fnn_params saved; /* what was stored before the reset */
} st;

static volatile uint32_t data_word = 0x600DF00Du;
static volatile uint32_t bss_words[64];
static struct it2_app app;
static uint8_t blob[IT2_BLOB_SIZE(sizeof(struct it2fnn_params))];

static void make_app(uint32_t seed)
{
    struct it2_model model;
    struct it2_agent agent;
    struct it2_agent_cfg acfg;
    struct it2_app_cfg cfg;
    it2_models_create(IT2_ALGO_IT2FNN_Q, seed, &model);
    it2_agent_cfg_default(&acfg);
    it2_agent_init(&agent, &model, &acfg, seed);
    it2_app_cfg_default(&cfg);
    it2_app_init(&app, &agent, &cfg);
}

static void test_startup_copies_data_zeroes_bss_and_enables_the_fpu(void)
{
    uint32_t nonzero = 0;
    for (size_t i = 0; i < 64; i++) {
        nonzero += bss_words[i] != 0u;
    }
    HARNESS_CHECK(data_word == 0x600DF00Du, data_word, 0x600DF00Du);
    HARNESS_CHECK(nonzero == 0u, nonzero, 0);
    HARNESS_CHECK((CPACR & (0xFu << 20)) == (0xFu << 20), CPACR, 0xFu << 20);
}

/* The stack at the bottom of the CCM stand-in, below the SRAM's data. */
static void test_the_stack_is_below_the_data_at_the_start_of_ram(void)
{
    volatile uint32_t here = 0;
    uintptr_t sp = (uintptr_t)&here;
    HARNESS_CHECK((uintptr_t)__stack_start__ == 0x20000000u, (uintptr_t)__stack_start__, 0x20000000u);
    HARNESS_CHECK(sp >= (uintptr_t)__stack_start__ && sp < (uintptr_t)__stack_end__, sp, 0);
    HARNESS_CHECK((uintptr_t)__data_start__ >= 0x20010000u, (uintptr_t)__data_start__, 0x20010000u);
}

static void test_qemus_rcc_stub_leaves_the_core_on_hsi_and_it_is_recorded(void)
{
    HARNESS_CHECK(nd2_clocks()->source == ND2_CLOCK_HSI_NO_HSE, nd2_clocks()->source,
                  ND2_CLOCK_HSI_NO_HSE);
    HARNESS_CHECK(nd2_clocks()->core_hz == 16000000u, nd2_clocks()->core_hz, 16000000u);
}

static void test_clock_runs_forward_at_qemus_168_mhz(void)
{
    uint64_t t0 = board_clock_ticks(), prev = t0, now = t0;
    uint32_t backwards = 0, hz = board_clock_hz();
    HARNESS_CHECK(hz == 168000000u, hz, 168000000u);
    while (now - t0 < (uint64_t)hz / 100u) { /* 10 ms: ten SysTick periods */
        now = board_clock_ticks();
        backwards += now < prev;
        prev = now;
    }
    HARNESS_CHECK(backwards == 0u, backwards, 0);
    uint64_t u0 = hal_time_us();
    while (hal_time_us() - u0 < 3000u) {
    }
    uint64_t du = hal_time_us() - u0;
    HARNESS_CHECK(du >= 3000u && du < 5000u, du, 3000);
}

static void test_ram_slots_erase_to_ones_and_programming_only_clears_bits(void)
{
    uint32_t a = 0x12345678u, b = 0x12340000u, c = 0x00000001u;
    HARNESS_CHECK(board_flash_erase(0) == IT2_OK, 0, 0);
    size_t bad = 0;
    for (size_t i = 0; i < board_flash_slot_size() / 4u; i++) {
        bad += board_flash_slot(0)[i] != BOARD_FLASH_ERASED;
    }
    HARNESS_CHECK(bad == 0u, bad, 0);
    HARNESS_CHECK(board_flash_program(0, 5, &a, 1) == IT2_OK, 0, 0);
    HARNESS_CHECK(board_flash_program(0, 5, &b, 1) == IT2_OK, 0, 0);
    HARNESS_CHECK(board_flash_program(0, 5, &c, 1) == IT2_E_IO, 0, 0);
    HARNESS_CHECK(board_flash_slot(0)[5] == (b & c), board_flash_slot(0)[5], b & c);
    HARNESS_CHECK(board_flash_slot(0)[6] == BOARD_FLASH_ERASED, board_flash_slot(0)[6], 0);
}

static void test_ram_slots_refuse_a_write_past_the_slot(void)
{
    uint32_t w[2] = { 0, 0 };
    size_t n = board_flash_slot_size() / 4u;
    HARNESS_CHECK(board_flash_program(0, n - 1, w, 2) == IT2_E_INVAL, 0, 0);
    HARNESS_CHECK(board_flash_program(2, 0, w, 1) == IT2_E_INVAL, 0, 0);
    HARNESS_CHECK(board_flash_erase(2) == IT2_E_INVAL, 0, 0);
}

static void test_the_first_start_is_a_power_on(void)
{
    HARNESS_CHECK(board_reset_cause() == BOARD_RESET_POWER, board_reset_cause(), BOARD_RESET_POWER);
}

static void test_parameters_saved_load_back_bit_for_bit(void)
{
    board_flash_erase(0);
    board_flash_erase(1);
    make_app(3u);
    memcpy(&st.saved, app.agent.model.params, sizeof st.saved);
    HARNESS_CHECK(it2_app_save(&app, blob, sizeof blob) == IT2_OK, 0, 0);
    make_app(4u); /* other weights */
    HARNESS_CHECK(memcmp(&st.saved, app.agent.model.params, sizeof st.saved) != 0, 0, 0);
    int err = it2_app_load(&app, blob, sizeof blob);
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(memcmp(&st.saved, app.agent.model.params, sizeof st.saved) == 0, 0, 0);
}

/* ---- after the reset ---- */

static void test_a_reset_request_is_told_from_a_power_on(void)
{
    HARNESS_CHECK(board_reset_cause() == BOARD_RESET_OTHER, board_reset_cause(), BOARD_RESET_OTHER);
}

static void test_parameters_stored_before_a_system_reset_load_after_it(void)
{
    make_app(9u);
    HARNESS_CHECK(memcmp(&st.saved, app.agent.model.params, sizeof st.saved) != 0, 0, 0);
    int err = it2_app_load(&app, blob, sizeof blob);
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(memcmp(&st.saved, app.agent.model.params, sizeof st.saved) == 0, 0, 0);
}

struct board_case {
    const char *name;
    void (*run)(void);
};

#define CASE(f) { #f, test_##f }
static const struct board_case first[] = {
    CASE(startup_copies_data_zeroes_bss_and_enables_the_fpu),
    CASE(the_stack_is_below_the_data_at_the_start_of_ram),
    CASE(qemus_rcc_stub_leaves_the_core_on_hsi_and_it_is_recorded),
    CASE(clock_runs_forward_at_qemus_168_mhz),
    CASE(ram_slots_erase_to_ones_and_programming_only_clears_bits),
    CASE(ram_slots_refuse_a_write_past_the_slot),
    CASE(the_first_start_is_a_power_on),
    CASE(parameters_saved_load_back_bit_for_bit),
};
static const struct board_case second[] = {
    CASE(a_reset_request_is_told_from_a_power_on),
    CASE(parameters_stored_before_a_system_reset_load_after_it),
};

static void run(const struct board_case *c, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        harness_start(c[i].name);
        c[i].run();
        harness_finish(c[i].name);
    }
}

int main(void)
{
    hal_init();
    if (st.magic != STATE_MAGIC) {
        memset(&st, 0, sizeof st);
        st.magic = STATE_MAGIC;
        harness_begin((unsigned)(sizeof first / sizeof first[0] + sizeof second / sizeof second[0]));
    } else {
        harness_restore(&st.h);
    }
    st.boot++;
    if (st.boot == 1u) {
        run(first, sizeof first / sizeof first[0]);
        harness_save(&st.h);
        SCB_AIRCR = SCB_AIRCR_SYSRESETREQ;
        __asm__ volatile("dsb" ::: "memory");
        for (;;) {
        }
    }
    if (st.boot == 2u) {
        run(second, sizeof second / sizeof second[0]);
    } else {
        harness_start("no_reset_after_the_last_test");
        harness_line("  a third start: the board reset where no test asked it to");
        harness_result("no_reset_after_the_last_test", 0);
    }
    harness_end();
}
