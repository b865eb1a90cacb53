/* Resets in QEMU, as the board has them: a power cut in the middle of a
 * parameter save, and a hang in a control step that the watchdog resets.
 * One image, three starts:
 *   1. power on: learn, save copy A, learn on, and save again: a hook in
 *      the flash driver (--wrap=board_flash_program) stops that save
 *      RESET_CUT_BYTES bytes in and resets the core (SCB AIRCR
 *      SYSRESETREQ), as a power cut would leave the flash;
 *   2. after that reset: copy A loads, learning resumes from it and is
 *      saved (copy C); the watchdog is armed and a control step hangs
 *      (the network's learning step is an endless loop);
 *   3. after the watchdog's reset: the board says so, its NMI stopped
 *      the motors before the reset (what went on the UART while the
 *      watchdog was armed, kept across the reset by a tap on the driver,
 *      --wrap=board_uart_putc: one COMMAND of zero speeds, seq -1), copy
 *      C loads, and learning goes on with the watchdog kicked.
 * Run with -icount shift=0 (mk/mcu.mk), so the watchdog's clock counts
 * instructions and a loaded host cannot expire it.
 * Why this and not a QEMU exit and rerun: QEMU keeps RAM and the code
 * memory (the emulated flash) across a system reset, whether requested
 * or the watchdog's, and loads the ELF's sections again; a new QEMU
 * starts from a zeroed board. So the flash slots and the .noinit RAM this
 * test keeps its state in (its counts, the copies it expects) are there
 * after each reset, as on a real board after a reset (a real power cut
 * would lose the RAM, not the flash). */
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_setup.h"
#include "board.h"
#include "hal.h"
#include "it2_err.h"
#include "mcu_harness.h"
#include "mcu_proto.h"
#include "net/it2fnn.h"

int main(void);
int __real_board_flash_program(unsigned s, size_t w, const uint32_t *words, size_t n);
int __wrap_board_flash_program(unsigned s, size_t w, const uint32_t *words, size_t n);
void __real_board_uart_putc(uint8_t byte);
void __wrap_board_uart_putc(uint8_t byte);

#define RESET_TESTS 9u
#define RESET_MAGIC 0x54455352u /* "RSET" */
#define RESET_CUT_BYTES 1000u   /* into the programming: in the payload */
#define RESET_WDOG_MS 20u  /* a control step is 0.1 ms, a save 1 ms */
#define RESET_TAP_BYTES 128u /* room for two stop commands */
#define SCB_AIRCR (*(volatile uint32_t *)0xE000ED0Cu)
#define SCB_AIRCR_SYSRESETREQ 0x05FA0004u

/* What the test keeps across the resets. */
struct reset_state {
    uint32_t magic;
    uint32_t boot;   /* starts so far */
    struct harness_saved h;
    uint8_t a[sizeof(struct it2fnn_params)]; /* copy A, saved whole */
    uint8_t c[sizeof(struct it2fnn_params)]; /* copy C, saved after the cut */
    uint32_t tap_on; /* 1 from the watchdog's arming to the reset */
    uint32_t tap_n;  /* bytes sent on the UART meanwhile */
    uint8_t tap[RESET_TAP_BYTES]; /* the first of them */
};
static BOARD_NOINIT struct reset_state st;

static struct it2_app app;
static uint8_t scratch[64];
static uint32_t cut_left; /* bytes the flash takes before the power goes; 0: no cut */

static __attribute__((noreturn)) void reset_core(void)
{
    harness_save(&st.h);
    SCB_AIRCR = SCB_AIRCR_SYSRESETREQ;
    __asm__ volatile("dsb" ::: "memory");
    for (;;) {
    }
}

/* The UART driver, its bytes kept while the tap is on. */
void __wrap_board_uart_putc(uint8_t byte)
{
    if (st.tap_on) {
        if (st.tap_n < RESET_TAP_BYTES) {
            st.tap[st.tap_n] = byte;
        }
        st.tap_n++;
    }
    __real_board_uart_putc(byte);
}

/* The flash driver with a power cut: the word at the cut gets its first
 * bytes only (the rest stay erased), then the core resets. */
int __wrap_board_flash_program(unsigned s, size_t w, const uint32_t *words, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (cut_left > 0u && cut_left < 4u) {
            uint32_t part = words[i] | (0xFFFFFFFFu << (8u * cut_left));
            __real_board_flash_program(s, w + i, &part, 1);
            reset_core();
        }
        if (cut_left > 0u) {
            cut_left -= 4u;
            if (cut_left == 0u) {
                __real_board_flash_program(s, w + i, &words[i], 1);
                reset_core();
            }
        }
        int err = __real_board_flash_program(s, w + i, &words[i], 1);
        if (err < 0) {
            return err;
        }
    }
    return IT2_OK;
}

static void setup(void)
{
    struct it2_run_cfg c;
    it2_run_cfg_default(&c);
    it2_app_setup(&app, &c);
}

static const uint8_t *params(void)
{
    return app.agent.model.params;
}

static int holds(const uint8_t *p)
{
    return memcmp(params(), p, sizeof st.a) == 0;
}

/* n control steps of a training episode, frames changing from call to
 * call; the watchdog kicked after each, as the image does. */
static uint32_t learn_t;
static int32_t learn_episode;

static void learn(int n)
{
    learn_episode++;
    for (int i = 0; i < n; i++, learn_t++) {
        struct hal_frame f;
        struct hal_command c;
        memset(&f, 0, sizeof f);
        f.seq = (int32_t)learn_t;
        f.episode = learn_episode;
        f.step = i;
        for (int b = 0; b < HAL_BEAMS; b++) {
            f.ranges_m[b] = 0.4f + (float)((learn_t * 7u + (uint32_t)b * 13u) % 40u) * 0.1f;
        }
        f.range_max_m = 5.0f;
        f.goal_dist_m = 6.0f - 0.02f * (float)i;
        f.goal_angle_rad = 0.1f * (float)(learn_t % 20u) - 1.0f;
        it2_app_step(&app, &f, &c);
        board_watchdog_kick();
    }
}

static int save(void)
{
    return it2_app_save(&app, scratch, sizeof scratch);
}

static int load(void)
{
    return it2_app_load(&app, scratch, sizeof scratch);
}

/* The learning step that never returns. */
static __attribute__((noreturn)) int hang_update(void *net, const struct it2_transition *t,
                                                 float *td_error)
{
    (void)net;
    (void)t;
    (void)td_error;
    for (;;) {
        __asm__ volatile("" ::: "memory");
    }
}

static void first_start(void)
{
    harness_begin(RESET_TESTS);
    harness_start("first_start_reads_as_a_power_on");
    HARNESS_CHECK(board_reset_cause() == BOARD_RESET_POWER, board_reset_cause(), BOARD_RESET_POWER);
    harness_finish("first_start_reads_as_a_power_on");

    harness_start("a_save_loads_back");
    board_flash_erase(0);
    board_flash_erase(1);
    setup();
    learn(20);
    memcpy(st.a, params(), sizeof st.a);
    HARNESS_CHECK(save() == IT2_OK, 0, 0);
    learn(5);
    int err = load();
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(holds(st.a), 0, 0);
    harness_finish("a_save_loads_back");

    learn(20);
    harness_line("reset_test: the power goes 1000 bytes into the next save (SYSRESETREQ)");
    cut_left = RESET_CUT_BYTES;
    save();
    harness_line("reset_test: the save was not cut");
    harness_end();
}

static void after_the_cut(void)
{
    harness_start("a_reset_request_reads_as_neither_power_on_nor_watchdog");
    HARNESS_CHECK(board_reset_cause() == BOARD_RESET_OTHER, board_reset_cause(), BOARD_RESET_OTHER);
    harness_finish("a_reset_request_reads_as_neither_power_on_nor_watchdog");

    harness_start("power_cut_in_a_save_boots_with_the_last_good_copy");
    setup();
    HARNESS_CHECK(!holds(st.a), 0, 0); /* the seed's weights until it loads */
    int err = load();
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(holds(st.a), 0, 0);
    harness_finish("power_cut_in_a_save_boots_with_the_last_good_copy");

    harness_start("learning_resumes_from_it");
    learn(10);
    HARNESS_CHECK(!holds(st.a), 0, 0);
    memcpy(st.c, params(), sizeof st.c);
    err = save();
    HARNESS_CHECK(err == IT2_OK, err, 0);
    setup();
    err = load();
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(holds(st.c), 0, 0);
    harness_finish("learning_resumes_from_it");

    harness_line("reset_test: watchdog armed (20 ms), then a control step hangs");
    harness_save(&st.h);
    st.tap_n = 0u;
    st.tap_on = 1u;
    board_watchdog_start(RESET_WDOG_MS);
    learn(3);
    app.agent.model.update = hang_update;
    learn(3);
    harness_line("reset_test: the control step returned");
    harness_end();
}

static void after_the_watchdog(void)
{
    harness_start("a_hang_in_a_control_step_is_reset_by_the_watchdog");
    HARNESS_CHECK(board_reset_cause() == BOARD_RESET_WATCHDOG, board_reset_cause(),
          BOARD_RESET_WATCHDOG);
    harness_finish("a_hang_in_a_control_step_is_reset_by_the_watchdog");

    /* Nothing but the NMI sends on the UART in that start: learn() calls
     * the control step directly, the harness writes by semihosting. */
    harness_start("the_watchdog_stopped_the_motors_before_its_reset");
    struct mcu_rx rx;
    struct hal_command cmd;
    int frames = 0, other = 0, err = IT2_E_NODATA;
    mcu_rx_init(&rx);
    for (uint32_t i = 0; i < st.tap_n && i < RESET_TAP_BYTES; i++) {
        int r = mcu_rx_push(&rx, st.tap[i]);
        if (r == 1 && rx.type == MCU_MSG_COMMAND) {
            frames++;
            err = mcu_command_decode(rx.buf, rx.len, &cmd);
        } else if (r != 0) {
            other++;
        }
    }
    HARNESS_CHECK(st.tap_n == 4u + MCU_COMMAND_BYTES + 4u, st.tap_n, 4u + MCU_COMMAND_BYTES + 4u);
    HARNESS_CHECK(frames == 1 && other == 0, frames, other);
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(err != IT2_OK || cmd.seq == -1, cmd.seq, -1);
    HARNESS_CHECK(err != IT2_OK || (cmd.left_mps == 0.0f && cmd.right_mps == 0.0f), 0, 0);
    HARNESS_CHECK(err != IT2_OK || cmd.action == -1, cmd.action, -1);
    harness_finish("the_watchdog_stopped_the_motors_before_its_reset");

    harness_start("after_the_watchdog_reset_the_last_good_copy_loads");
    setup();
    err = load();
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(holds(st.c), 0, 0);
    harness_finish("after_the_watchdog_reset_the_last_good_copy_loads");

    /* Learning, then waiting three watchdog periods kicking it: no reset. */
    harness_start("the_run_goes_on_with_the_watchdog_kicked");
    board_watchdog_start(RESET_WDOG_MS);
    learn(10);
    HARNESS_CHECK(!holds(st.c), 0, 0);
    uint64_t t0 = hal_time_us();
    while (hal_time_us() - t0 < 3u * 1000u * RESET_WDOG_MS) {
        board_watchdog_kick();
    }
    memcpy(st.a, params(), sizeof st.a);
    err = save();
    HARNESS_CHECK(err == IT2_OK, err, 0);
    setup();
    err = load();
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(holds(st.a), 0, 0);
    harness_finish("the_run_goes_on_with_the_watchdog_kicked");
    harness_end();
}

int main(void)
{
    st.tap_on = 0u; /* a start of the board: the tap of the last one is read */
    hal_init();
    if (st.magic != RESET_MAGIC) {
        memset(&st, 0, sizeof st);
        st.magic = RESET_MAGIC;
    } else {
        harness_restore(&st.h);
    }
    st.boot++;
    if (st.boot == 1u) {
        first_start();
    } else if (st.boot == 2u) {
        after_the_cut();
    } else if (st.boot == 3u) {
        after_the_watchdog();
    }
    harness_start("no_reset_after_the_last_test");
    harness_line("  a fourth start: the board reset where no test asked it to");
    harness_result("no_reset_after_the_last_test", 0);
    harness_end();
}
