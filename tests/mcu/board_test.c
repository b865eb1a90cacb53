/* The board layer in QEMU: what the startup code leaves behind, the
 * emulated flash's NOR rules, parameter storage through the firmware's
 * own save/load, the clock, the stack measurement, and the bridge's
 * messages received as Ethernet packets (sent here through the LAN9118's
 * PHY loopback). */
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_setup.h"
#include "board.h"
#include "hal.h"
#include "it2_err.h"
#include "mcu_harness.h"
#include "mcu_params.h"
#include "mcu_stack.h"
#include "mps2.h"
#include "net/it2fnn.h"
#include "params/it2_blob.h"

int main(void);

#define CPACR (*(volatile uint32_t *)0xE000ED88u)


static volatile uint32_t data_word = 0x600DF00Du;
static volatile uint32_t bss_words[64];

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

static void test_flash_erase_sets_every_word_of_the_slot_to_ones(void)
{
    HARNESS_CHECK(board_flash_erase(1) == IT2_OK, 0, 0);
    const uint32_t *w = board_flash_slot(1);
    size_t bad = 0;
    for (size_t i = 0; i < board_flash_slot_size() / 4u; i++) {
        bad += w[i] != BOARD_FLASH_ERASED;
    }
    HARNESS_CHECK(bad == 0u, bad, 0);
    HARNESS_CHECK(board_flash_slot_size() == 16384u, board_flash_slot_size(), 16384u);
}

static void test_flash_programming_only_clears_bits(void)
{
    uint32_t a = 0x12345678u, b = 0x12340000u, c = 0x00000001u;
    HARNESS_CHECK(board_flash_erase(0) == IT2_OK, 0, 0);
    HARNESS_CHECK(board_flash_program(0, 5, &a, 1) == IT2_OK, 0, 0);
    HARNESS_CHECK(board_flash_slot(0)[5] == a, board_flash_slot(0)[5], a);
    /* Clearing more bits of a programmed word works ... */
    HARNESS_CHECK(board_flash_program(0, 5, &b, 1) == IT2_OK, 0, 0);
    HARNESS_CHECK(board_flash_slot(0)[5] == b, board_flash_slot(0)[5], b);
    /* ... setting one back does not: the cell keeps old AND new. */
    HARNESS_CHECK(board_flash_program(0, 5, &c, 1) == IT2_E_IO, 0, 0);
    HARNESS_CHECK(board_flash_slot(0)[5] == (b & c), board_flash_slot(0)[5], b & c);
    HARNESS_CHECK(board_flash_slot(0)[4] == BOARD_FLASH_ERASED, board_flash_slot(0)[4], 0);
    HARNESS_CHECK(board_flash_slot(0)[6] == BOARD_FLASH_ERASED, board_flash_slot(0)[6], 0);
}

static void test_flash_refuses_a_write_past_the_slot(void)
{
    uint32_t w[2] = { 0, 0 };
    size_t n = board_flash_slot_size() / 4u;
    HARNESS_CHECK(board_flash_program(0, n - 1, w, 2) == IT2_E_INVAL, 0, 0);
    HARNESS_CHECK(board_flash_program(2, 0, w, 1) == IT2_E_INVAL, 0, 0);
    HARNESS_CHECK(board_flash_erase(2) == IT2_E_INVAL, 0, 0);
}

static struct it2_app app;
static uint8_t blob[IT2_BLOB_SIZE(sizeof(struct it2fnn_params))];
static struct it2fnn_params saved;

static void make_app_of(enum it2_algo algo, uint32_t seed)
{
    struct it2_model model;
    struct it2_agent agent;
    struct it2_agent_cfg acfg;
    struct it2_app_cfg cfg;
    it2_models_create(algo, seed, &model);
    it2_agent_cfg_default(&acfg);
    it2_agent_init(&agent, &model, &acfg, seed);
    it2_app_cfg_default(&cfg);
    it2_app_init(&app, &agent, &cfg);
}

static void make_app(uint32_t seed)
{
    make_app_of(IT2_ALGO_IT2FNN_Q, seed);
}

static void test_parameters_saved_to_flash_load_back_bit_for_bit(void)
{
    board_flash_erase(0);
    board_flash_erase(1);
    make_app(3u);
    memcpy(&saved, app.agent.model.params, sizeof saved);
    HARNESS_CHECK(it2_app_save(&app, blob, sizeof blob) == IT2_OK, 0, 0);
    make_app(4u); /* other weights */
    HARNESS_CHECK(memcmp(&saved, app.agent.model.params, sizeof saved) != 0, 0, 0);
    int err = it2_app_load(&app, blob, sizeof blob);
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(memcmp(&saved, app.agent.model.params, sizeof saved) == 0, 0, 0);
}

/* The image carries StreamQ too, in IT2FNN-Q's storage: its parameters
 * (smaller than IT2FNN-Q's) take the same way through the flash. */
static void test_stream_q_parameters_saved_to_flash_load_back_bit_for_bit(void)
{
    board_flash_erase(0);
    board_flash_erase(1);
    make_app_of(IT2_ALGO_STREAM_Q, 3u);
    unsigned n = app.agent.model.params_size;
    HARNESS_CHECK(n <= sizeof saved, n, sizeof saved);
    memcpy(&saved, app.agent.model.params, n);
    HARNESS_CHECK(it2_app_save(&app, blob, sizeof blob) == IT2_OK, 0, 0);
    make_app_of(IT2_ALGO_STREAM_Q, 4u);
    HARNESS_CHECK(memcmp(&saved, app.agent.model.params, n) != 0, 0, 0);
    int err = it2_app_load(&app, blob, sizeof blob);
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(memcmp(&saved, app.agent.model.params, n) == 0, 0, 0);
}

static void test_a_damaged_newest_copy_loads_the_one_before(void)
{
    uint32_t seq = 0, zero = 0;
    make_app(5u);
    memcpy(&saved, app.agent.model.params, sizeof saved);
    HARNESS_CHECK(it2_app_save(&app, blob, sizeof blob) == IT2_OK, 0, 0);
    make_app(6u);
    HARNESS_CHECK(it2_app_save(&app, blob, sizeof blob) == IT2_OK, 0, 0);
    int newest = mcu_params_newest(&seq);
    /* Clearing bits is what a failing cell does; the CRC must see it. */
    board_flash_program((unsigned)newest, 40, &zero, 1);
    make_app(7u);
    int err = it2_app_load(&app, blob, sizeof blob);
    HARNESS_CHECK(err == IT2_OK, err, 0);
    HARNESS_CHECK(memcmp(&saved, app.agent.model.params, sizeof saved) == 0, 0, 0);
    HARNESS_CHECK(mcu_params_newest(&seq) != newest, newest, 0);
}

static void test_clock_runs_forward_at_its_rate_across_many_ticks(void)
{
    uint64_t t0 = board_clock_ticks(), prev = t0, now = t0;
    uint32_t backwards = 0, hz = board_clock_hz();
    while (now - t0 < (uint64_t)hz / 100u) { /* 10 ms: ten SysTick periods */
        now = board_clock_ticks();
        backwards += now < prev;
        prev = now;
    }
    HARNESS_CHECK(backwards == 0u, backwards, 0);
    HARNESS_CHECK(hz == 25000000u, hz, 25000000u);
    uint64_t u0 = hal_time_us();
    while (hal_time_us() - u0 < 3000u) {
    }
    uint64_t du = hal_time_us() - u0;
    HARNESS_CHECK(du >= 3000u && du < 5000u, du, 3000);
}

/* A frame of known size, touched to its deepest word. */
static __attribute__((noinline)) uint32_t deep(volatile uint8_t *sink)
{
    volatile uint8_t buf[1536];
    for (size_t i = 0; i < sizeof buf; i++) {
        buf[i] = (uint8_t)i;
    }
    *sink = buf[7];
    return buf[1535];
}

static void test_stack_painting_sees_a_deep_frame(void)
{
    volatile uint8_t sink;
    size_t before = mcu_stack_used();
    deep(&sink);
    size_t after = mcu_stack_used();
    HARNESS_CHECK(after >= before && after >= 1536u, after, before);
    HARNESS_CHECK(after < mcu_stack_size(), after, mcu_stack_size());
}

struct board_case {
    const char *name;
    void (*run)(void);
};

/* The LAN9118's transmit side and its PHY loopback, for this test only
 * (the image never transmits on it): what it sends comes back into its
 * receive FIFO as from the wire. */
#define ETH_TX_DATA MPS2_REG(ETH_BASE + 0x20u)
#define ETH_MAC_MII_ACC 6u
#define ETH_MAC_MII_DATA 7u

static void eth_mac_write(uint32_t reg, uint32_t v)
{
    ETH_MAC_CSR_DATA = v;
    ETH_MAC_CSR_CMD = ETH_MAC_CSR_BUSY | reg;
}

static void eth_send(uint16_t type, const uint8_t *payload, size_t n)
{
    static uint8_t pkt[160];
    size_t len = 16u + n;
    memset(pkt, 0xFF, 6);
    memset(pkt + 6, 0x02, 6);
    pkt[12] = (uint8_t)(type >> 8);
    pkt[13] = (uint8_t)type;
    pkt[14] = (uint8_t)n;
    pkt[15] = (uint8_t)(n >> 8);
    memcpy(pkt + 16, payload, n);
    ETH_TX_DATA = 0x3000u | (uint32_t)len; /* first and last segment, its size */
    ETH_TX_DATA = (uint32_t)len;           /* the packet's length */
    for (size_t i = 0; i < len; i += 4u) {
        uint32_t w = 0;
        for (size_t k = 0; k < 4u && i + k < len; k++) {
            w |= (uint32_t)pkt[i + k] << (8u * k);
        }
        ETH_TX_DATA = w;
    }
}

/* Packets of ours of 7 bytes (a partial last word; the packet padded to
 * 60 bytes on the way), 0 and 100, with one of another ethertype between
 * them: the receive side hands on exactly the bytes of ours, in order,
 * then nothing. */
static void test_ethernet_packets_come_out_as_uart_bytes_in_order(void)
{
    uint8_t a[7], b[100];
    for (size_t i = 0; i < sizeof a; i++) {
        a[i] = (uint8_t)(0xA0u + i);
    }
    for (size_t i = 0; i < sizeof b; i++) {
        b[i] = (uint8_t)(i * 7u + 1u);
    }
    eth_mac_write(ETH_MAC_MII_DATA, 0x4000u); /* PHY basic control: loopback */
    eth_mac_write(ETH_MAC_MII_ACC, (1u << 11) | (0u << 6) | 2u | 1u);
    eth_send(MPS2_ETH_TYPE, a, sizeof a);
    eth_send(0x0800u, b, sizeof b);
    eth_send(MPS2_ETH_TYPE, b, 0);
    eth_send(MPS2_ETH_TYPE, b, sizeof b);
    size_t got = 0, bad = 0, first_bad = 0;
    int c;
    while ((c = board_uart_getc()) >= 0 && got < 200u) {
        uint8_t want = got < sizeof a ? a[got] : b[got - sizeof a];
        if ((uint8_t)c != want && bad++ == 0) {
            first_bad = got;
        }
        got++;
    }
    HARNESS_CHECK(got == sizeof a + sizeof b, got, sizeof a + sizeof b);
    HARNESS_CHECK(bad == 0u, bad, first_bad);
    eth_mac_write(ETH_MAC_MII_DATA, 0x3000u);
    eth_mac_write(ETH_MAC_MII_ACC, (1u << 11) | (0u << 6) | 2u | 1u);
}

/* The image carries IT2FNN-Q and StreamQ alone: the setup of a run of any
 * baseline (the CONFIG mcu_app refuses, to wait for another) fails as for
 * a network this build lacks, each with the same error; those two run. */
static void test_a_run_of_a_baseline_is_refused_as_not_carried(void)
{
    static const enum it2_algo lacked[] = { IT2_ALGO_FNN_Q, IT2_ALGO_BP_Q, IT2_ALGO_FNN_Q81 };
    struct it2_run_cfg cfg;
    for (size_t i = 0; i < sizeof lacked / sizeof lacked[0]; i++) {
        it2_run_cfg_default(&cfg);
        cfg.algo = (uint8_t)lacked[i];
        int err = it2_app_setup(&app, &cfg);
        HARNESS_CHECK(err == IT2_E_INVAL, lacked[i], err);
    }
    it2_run_cfg_default(&cfg);
    HARNESS_CHECK(it2_app_setup(&app, &cfg) == IT2_OK, 0, 0);
    cfg.algo = (uint8_t)IT2_ALGO_STREAM_Q;
    HARNESS_CHECK(it2_app_setup(&app, &cfg) == IT2_OK, 0, 0);
    HARNESS_CHECK(app.agent.model.algo == IT2_ALGO_STREAM_Q, app.agent.model.algo, 0);
}

static const struct board_case cases[] = {
    { "startup_copies_data_zeroes_bss_and_enables_the_fpu",
      test_startup_copies_data_zeroes_bss_and_enables_the_fpu },
    { "flash_erase_sets_every_word_of_the_slot_to_ones",
      test_flash_erase_sets_every_word_of_the_slot_to_ones },
    { "flash_programming_only_clears_bits", test_flash_programming_only_clears_bits },
    { "flash_refuses_a_write_past_the_slot", test_flash_refuses_a_write_past_the_slot },
    { "parameters_saved_to_flash_load_back_bit_for_bit",
      test_parameters_saved_to_flash_load_back_bit_for_bit },
    { "stream_q_parameters_saved_to_flash_load_back_bit_for_bit",
      test_stream_q_parameters_saved_to_flash_load_back_bit_for_bit },
    { "a_damaged_newest_copy_loads_the_one_before",
      test_a_damaged_newest_copy_loads_the_one_before },
    { "clock_runs_forward_at_its_rate_across_many_ticks",
      test_clock_runs_forward_at_its_rate_across_many_ticks },
    { "stack_painting_sees_a_deep_frame", test_stack_painting_sees_a_deep_frame },
    { "ethernet_packets_come_out_as_uart_bytes_in_order",
      test_ethernet_packets_come_out_as_uart_bytes_in_order },
    { "a_run_of_a_baseline_is_refused_as_not_carried",
      test_a_run_of_a_baseline_is_refused_as_not_carried },
};

int main(void)
{
    board_init();
    harness_begin(sizeof cases / sizeof cases[0]);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        harness_start(cases[i].name);
        cases[i].run();
        harness_finish(cases[i].name);
    }
    harness_end();
}
