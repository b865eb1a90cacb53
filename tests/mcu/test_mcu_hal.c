/* hal/mcu on the host over a fake board: the UART protocol, the two-slot
 * parameter storage (and what a power cut, a flipped bit or a blob of
 * another layout leave of it, through the firmware's own save and load
 * of a learning IT2FNN-Q) and the lockstep rules of the binding. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/it2_crc32.h"
#include "hal.h"
#include "hal_mcu.h"
#include "it2_err.h"
#include "mcu_app.h"
#include "mcu_fake_board.h"
#include "mcu_params.h"
#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_options.h"
#include "app/it2_setup.h"
#include "mcu_proto.h"
#include "params/it2_blob.h"

/* ---- helpers ---- */

static uint8_t wire[1024];
static size_t wire_n;

static void wire_putc(uint8_t b)
{
    wire[wire_n++] = b;
}

static void sample_frame(struct hal_frame *f, int32_t seq)
{
    memset(f, 0, sizeof *f);
    f->utime = 100000 * (int64_t)seq + 0x123456789ll;
    f->seq = seq;
    f->episode = 2;
    f->step = seq;
    for (int i = 0; i < HAL_BEAMS; i++) {
        f->ranges_m[i] = 0.1f * (float)i + 0.3f;
    }
    f->range_max_m = 5.0f;
    f->goal_dist_m = 7.25f;
    f->goal_angle_rad = -1.5f;
    f->eval = 1;
    f->timeout = 1;
}

/* Queue frame f on the fake UART, as the bridge would send it. */
static void rx_frame(const struct hal_frame *f)
{
    uint8_t p[MCU_FRAME_BYTES];
    mcu_frame_encode(f, p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_FRAME, p, sizeof p);
    mcu_fake_rx(wire, wire_n);
}

/* The i-th frame the firmware sent (type into *type), or -1. */
static int tx_message(size_t i, uint8_t *type, uint8_t *payload, size_t *len)
{
    size_t n, seen = 0;
    const uint8_t *tx = mcu_fake_tx(&n);
    struct mcu_rx rx;
    mcu_rx_init(&rx);
    for (size_t k = 0; k < n; k++) {
        if (mcu_rx_push(&rx, tx[k]) == 1 && seen++ == i) {
            *type = rx.type;
            *len = rx.len;
            memcpy(payload, rx.buf, rx.len);
            return 0;
        }
    }
    return -1;
}

static size_t tx_count(void)
{
    uint8_t t, p[256];
    size_t len, i = 0;
    while (tx_message(i, &t, p, &len) == 0) {
        i++;
    }
    return i;
}

static int setup(void **state)
{
    (void)state;
    mcu_fake_reset();
    hal_init();
    return 0;
}

/* ---- protocol ---- */

static void test_frame_survives_encoding_and_receipt_bit_for_bit(void **state)
{
    struct hal_frame f, g;
    struct mcu_rx rx;
    uint8_t p[MCU_FRAME_BYTES];
    uint32_t nan_bits = 0x7fc01234u;
    int r = 0;
    (void)state;

    sample_frame(&f, 7);
    memcpy(&f.ranges_m[3], &nan_bits, sizeof nan_bits);
    f.done = 1;
    mcu_frame_encode(&f, p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_FRAME, p, sizeof p);
    assert_int_equal(wire_n, 2 + 2 + MCU_FRAME_BYTES + 4);
    mcu_rx_init(&rx);
    for (size_t i = 0; i < wire_n; i++) {
        r = mcu_rx_push(&rx, wire[i]);
        assert_int_equal(r, i + 1 == wire_n ? 1 : 0);
    }
    assert_int_equal(rx.type, MCU_MSG_FRAME);
    memset(&g, 0x55, sizeof g);
    assert_int_equal(mcu_frame_decode(rx.buf, rx.len, &g), IT2_OK);
    assert_int_equal(g.utime, f.utime);
    assert_int_equal(g.seq, 7);
    assert_int_equal(g.episode, 2);
    assert_memory_equal(g.ranges_m, f.ranges_m, sizeof f.ranges_m);
    assert_memory_equal(&g.range_max_m, &f.range_max_m, 3 * sizeof(float));
    assert_int_equal(g.eval, 1);
    assert_int_equal(g.timeout, 1);
    assert_int_equal(g.done, 1);
    assert_int_equal(g.collision, 0);
}

/* A CONFIG of the defaults with these settings changed. */
static struct mcu_config config_with(uint8_t algo, uint32_t seed, uint32_t timeout_ms,
                                     float epsilon)
{
    struct mcu_config k;
    k.flags = MCU_CFG_SAVE;
    it2_run_cfg_default(&k.run);
    k.run.algo = algo;
    k.run.seed = seed;
    k.run.app.frame_timeout_ms = timeout_ms;
    k.run.agent.epsilon = epsilon;
    k.run.agent.sarsa = 1;
    return k;
}

static void test_command_and_config_round_trip(void **state)
{
    struct hal_command c = { -5, 42, 0.5f, -0.25f, 3, { 1, 2, 3, 4, 5 }, -0.3f, 9 }, d;
    struct mcu_config k = config_with(IT2_ALGO_IT2FNN_Q, 0xdeadbeefu, 5000u, 0.25f), m;
    uint8_t p[MCU_PROTO_RX_MAX];
    (void)state;

    assert_int_equal(mcu_command_encode(&c, p), MCU_COMMAND_BYTES);
    assert_int_equal(mcu_command_decode(p, MCU_COMMAND_BYTES, &d), IT2_OK);
    assert_int_equal(d.utime, -5);
    assert_int_equal(d.seq, 42);
    assert_int_equal(d.action, 3);
    assert_int_equal(d.errors, 9);
    assert_memory_equal(&d.left_mps, &c.left_mps, 2 * sizeof(float));
    assert_memory_equal(d.q, c.q, sizeof c.q);
    size_t n = mcu_config_encode(&k, p, sizeof p);
    assert_int_equal(n, 1u + it2_options_wire_size());
    assert_int_equal(mcu_config_decode(p, n, &m), IT2_OK);
    assert_int_equal(m.flags, MCU_CFG_SAVE);
    assert_int_equal(m.run.seed, 0xdeadbeefu);
    assert_int_equal(m.run.app.frame_timeout_ms, 5000u);
    assert_int_equal(m.run.agent.sarsa, 1);
    assert_true(m.run.agent.epsilon == 0.25f);
}

static void test_a_config_fits_the_firmwares_receive_buffer(void **state)
{
    (void)state;
    assert_true(1u + it2_options_wire_size() <= MCU_PROTO_RX_MAX);
}

static void test_payload_of_the_wrong_length_does_not_decode(void **state)
{
    uint8_t p[MCU_FRAME_BYTES + 1] = { 0 };
    struct hal_frame f;
    struct hal_command c;
    struct mcu_config k;
    (void)state;

    assert_int_equal(mcu_frame_decode(p, MCU_FRAME_BYTES - 1, &f), IT2_E_CORRUPT);
    assert_int_equal(mcu_frame_decode(p, MCU_FRAME_BYTES + 1, &f), IT2_E_CORRUPT);
    assert_int_equal(mcu_command_decode(p, MCU_COMMAND_BYTES - 1, &c), IT2_E_CORRUPT);
    assert_int_equal(mcu_config_decode(p, 2u + it2_options_wire_size(), &k), IT2_E_CORRUPT);
    assert_int_equal(mcu_config_decode(p, 0u, &k), IT2_E_CORRUPT);
}

/* A frame with any one bit flipped never comes out whole; the receiver
 * finds the next good frame within one longest payload's worth of bytes
 * (a damaged length byte may swallow what follows it). */
static void test_any_flipped_bit_drops_the_frame_and_a_later_one_gets_through(void **state)
{
    uint8_t p[14] = { 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 };
    uint8_t good[64];
    size_t n_good;
    (void)state;

    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_CONFIG, p, sizeof p);
    memcpy(good, wire, wire_n);
    n_good = wire_n;
    for (size_t bit = 0; bit < 8 * n_good; bit++) {
        struct mcu_rx rx;
        int whole = 0, dropped = 0;
        uint8_t bad[64];
        memcpy(bad, good, n_good);
        bad[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        mcu_rx_init(&rx);
        for (size_t i = 0; i < n_good; i++) {
            int r = mcu_rx_push(&rx, bad[i]);
            whole += r == 1;
            dropped += r < 0;
        }
        assert_int_equal(whole, 0);
        for (size_t k = 0; k * n_good < MCU_PROTO_RX_MAX + 4 + 2 * n_good && !whole; k++) {
            for (size_t i = 0; i < n_good; i++) {
                int r = mcu_rx_push(&rx, good[i]);
                whole += r == 1;
                dropped += r < 0;
            }
        }
        assert_int_equal(whole, 1);
        assert_true(dropped >= 1); /* the damaged frame was counted */
        assert_int_equal(rx.type, MCU_MSG_CONFIG);
        assert_memory_equal(rx.buf, p, sizeof p);
    }
}

static void test_bytes_before_the_sync_are_skipped_and_reported_once(void **state)
{
    const uint8_t junk[] = { 0x00, 0xA5, 0x00, 0x5A, 0xA5, 0xA5 };
    uint8_t p[3] = { 7, 8, 9 };
    struct mcu_rx rx;
    int whole = 0, dropped = 0;
    (void)state;

    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_LOG, p, sizeof p);
    mcu_rx_init(&rx);
    for (size_t i = 0; i < sizeof junk; i++) {
        int r = mcu_rx_push(&rx, junk[i]);
        assert_true(r == 0 || r == IT2_E_CORRUPT);
        dropped += r < 0;
    }
    assert_int_equal(dropped, 1);
    for (size_t i = 0; i < wire_n; i++) {
        whole += mcu_rx_push(&rx, wire[i]) == 1;
    }
    assert_int_equal(whole, 1);
    assert_int_equal(rx.type, MCU_MSG_LOG);
    assert_int_equal(rx.len, 3);
}

static void test_a_length_beyond_the_receive_buffer_is_refused_at_once(void **state)
{
    struct mcu_rx rx;
    (void)state;

    mcu_rx_init(&rx);
    assert_int_equal(mcu_rx_push(&rx, MCU_SYNC0), 0);
    assert_int_equal(mcu_rx_push(&rx, MCU_SYNC1), 0);
    assert_int_equal(mcu_rx_push(&rx, MCU_MSG_FRAME), 0);
    assert_int_equal(mcu_rx_push(&rx, MCU_PROTO_RX_MAX + 1), IT2_E_CORRUPT);
}

static void test_sending_cuts_a_long_payload_to_the_maximum(void **state)
{
    uint8_t p[MCU_PROTO_MAX_PAYLOAD + 10];
    (void)state;

    memset(p, 1, sizeof p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_LOG, p, sizeof p);
    assert_int_equal(wire[3], MCU_PROTO_MAX_PAYLOAD);
    assert_int_equal(wire_n, 4 + MCU_PROTO_MAX_PAYLOAD + 4);
}

/* ---- parameter storage ---- */

static uint8_t blob_a[1000], blob_b[1500], got[4096];

static void fill(uint8_t *b, size_t n, uint8_t seed)
{
    for (size_t i = 0; i < n; i++) {
        b[i] = (uint8_t)(seed + 7 * i);
    }
}

static void test_params_load_of_never_stored_flash_is_nodata(void **state)
{
    size_t n = 0;
    (void)state;
    assert_int_equal(mcu_params_load(got, sizeof got, &n), IT2_E_NODATA);
}

static void test_params_store_then_load_gives_the_same_bytes(void **state)
{
    size_t n = 0;
    (void)state;
    fill(blob_a, 999, 3);
    assert_int_equal(mcu_params_store(blob_a, 999), IT2_OK);
    assert_int_equal(mcu_params_load(got, sizeof got, &n), IT2_OK);
    assert_int_equal(n, 999);
    assert_memory_equal(got, blob_a, 999);
}

static void test_params_newest_store_wins_and_slots_alternate(void **state)
{
    size_t n = 0;
    uint32_t seq = 0;
    (void)state;
    fill(blob_a, sizeof blob_a, 1);
    fill(blob_b, sizeof blob_b, 2);
    for (int i = 0; i < 5; i++) {
        const uint8_t *b = i % 2 ? blob_b : blob_a;
        size_t len = i % 2 ? sizeof blob_b : sizeof blob_a;
        assert_int_equal(mcu_params_store(b, len), IT2_OK);
        assert_int_equal(mcu_params_newest(&seq), i % 2);
        assert_int_equal(seq, (uint32_t)i + 1u);
        assert_int_equal(mcu_params_load(got, sizeof got, &n), IT2_OK);
        assert_int_equal(n, len);
        assert_memory_equal(got, b, len);
    }
}

static void test_params_damaged_newest_copy_falls_back_to_the_older(void **state)
{
    size_t n = 0;
    (void)state;
    fill(blob_a, sizeof blob_a, 1);
    fill(blob_b, sizeof blob_b, 2);
    assert_int_equal(mcu_params_store(blob_a, sizeof blob_a), IT2_OK);
    assert_int_equal(mcu_params_store(blob_b, sizeof blob_b), IT2_OK);
    mcu_fake_slot(1)[MCU_SLOT_HEADER / 4 + 100] &= ~0x10u; /* a bit lost in the data */
    assert_int_equal(mcu_params_load(got, sizeof got, &n), IT2_OK);
    assert_int_equal(n, sizeof blob_a);
    assert_memory_equal(got, blob_a, sizeof blob_a);
}

/* A reset: the binding forgets a store under way and which slot it
 * depended on; the flash keeps what it has. */
static void reboot(void)
{
    hal_init();
}

static void test_params_power_cut_at_any_byte_leaves_a_good_copy(void **state)
{
    (void)state;
    fill(blob_a, sizeof blob_a, 1);
    fill(blob_b, sizeof blob_a, 9);
    assert_int_equal(mcu_params_store(blob_a, sizeof blob_a), IT2_OK);
    size_t w0 = mcu_fake_flash_written();
    assert_int_equal(mcu_params_store(blob_b, sizeof blob_a), IT2_OK);
    size_t bytes = mcu_fake_flash_written() - w0;
    /* the erase, the data, then sequence, length, CRC and the magic */
    assert_int_equal(bytes, MCU_FAKE_SLOT_WORDS * 4 + sizeof blob_a + MCU_SLOT_HEADER);
    for (size_t cut = 0; cut <= bytes; cut++) {
        size_t n = 0;
        mcu_fake_reset();
        reboot();
        assert_int_equal(mcu_params_store(blob_a, sizeof blob_a), IT2_OK);
        reboot();
        mcu_fake_power_cut_after(cut);
        int err = mcu_params_store(blob_b, sizeof blob_a);
        mcu_fake_power_cut_after(MCU_FAKE_NEVER);
        reboot();
        assert_int_equal(mcu_params_load(got, sizeof got, &n), IT2_OK);
        assert_int_equal(n, sizeof blob_a);
        /* the store counts from the last byte of its magic on, not before */
        assert_int_equal(err, cut < bytes ? IT2_E_IO : IT2_OK);
        assert_memory_equal(got, cut < bytes ? blob_a : blob_b, sizeof blob_a);
    }
}

static void test_params_larger_than_a_slot_are_refused(void **state)
{
    static uint8_t big[MCU_FAKE_SLOT_WORDS * 4];
    size_t n = 0;
    (void)state;
    assert_int_equal(mcu_params_store(big, sizeof big - MCU_SLOT_HEADER + 1), IT2_E_NOMEM);
    assert_int_equal(mcu_params_load(got, sizeof got, &n), IT2_E_NODATA);
    assert_int_equal(mcu_params_store(big, sizeof big - MCU_SLOT_HEADER), IT2_OK);
}

/* Write slot s by hand, in the layout mcu_params.h documents. */
static void forge_slot(unsigned s, uint32_t seq, const uint8_t *data, size_t n)
{
    uint32_t *w = mcu_fake_slot(s);
    uint32_t head[2] = { seq, (uint32_t)n };
    memset(w, 0xff, MCU_FAKE_SLOT_WORDS * 4);
    memcpy(w + MCU_SLOT_HEADER / 4, data, n);
    w[1] = seq;
    w[2] = (uint32_t)n;
    w[3] = it2_crc32(it2_crc32(0u, head, sizeof head), data, n);
    w[0] = MCU_SLOT_MAGIC;
}

static void test_params_sequence_numbers_compare_across_wrap(void **state)
{
    size_t n = 0;
    uint32_t seq = 1;
    (void)state;
    fill(blob_a, sizeof blob_a, 1);
    fill(blob_b, sizeof blob_b, 2);
    forge_slot(0, 0xFFFFFFFFu, blob_a, sizeof blob_a);
    assert_int_equal(mcu_params_newest(&seq), 0);
    assert_int_equal(seq, 0xFFFFFFFFu);
    assert_int_equal(mcu_params_store(blob_b, sizeof blob_b), IT2_OK);
    assert_int_equal(mcu_params_newest(&seq), 1);
    assert_int_equal(seq, 0u);
    assert_int_equal(mcu_params_load(got, sizeof got, &n), IT2_OK);
    assert_int_equal(n, sizeof blob_b);
    assert_memory_equal(got, blob_b, sizeof blob_b);
}

static void test_params_load_into_a_small_buffer_is_refused_untouched(void **state)
{
    size_t n = 77;
    (void)state;
    fill(blob_a, sizeof blob_a, 1);
    assert_int_equal(mcu_params_store(blob_a, sizeof blob_a), IT2_OK);
    memset(got, 0x33, sizeof got);
    assert_int_equal(mcu_params_load(got, sizeof blob_a - 1, &n), IT2_E_NOMEM);
    assert_int_equal(n, 77);
    assert_int_equal(got[0], 0x33);
}

/* ---- power loss, damage and foreign blobs, through the firmware ----
 * The real network (IT2FNN-Q from the run's seed), learning from made-up
 * frames, saved and loaded by it2_app_save/it2_app_load over this
 * binding and the fake flash. "Reboot" is what a reset or a power cut
 * leaves: the flash as it is, the binding's state gone, the network back
 * to its seed's weights until a load. */

static struct it2_app app;
static uint8_t scratch[64];
static uint8_t flash_then[MCU_FAKE_FLASH_BYTES];
static uint8_t params_a[4096], params_b[4096], params_c[4096];
static uint32_t learn_t;
static int32_t learn_episode;

static void boot(void)
{
    struct it2_run_cfg c;
    reboot();
    it2_run_cfg_default(&c);
    assert_int_equal(it2_app_setup(&app, &c), IT2_OK);
    assert_true(app.agent.model.params_size <= sizeof params_a);
}

static void keep(uint8_t *dst)
{
    memcpy(dst, app.agent.model.params, app.agent.model.params_size);
}

static void put(const uint8_t *src)
{
    memcpy(app.agent.model.params, src, app.agent.model.params_size);
}

static int holds(const uint8_t *p)
{
    return memcmp(app.agent.model.params, p, app.agent.model.params_size) == 0;
}

/* n control steps of a training episode of its own, on frames that
 * change from call to call, so every call moves the parameters. */
static void learn(int n)
{
    uint32_t updates = app.agent.updates;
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
    }
    assert_true(app.agent.updates > updates);
}

static int save(void)
{
    return it2_app_save(&app, scratch, sizeof scratch);
}

static int load(void)
{
    return it2_app_load(&app, scratch, sizeof scratch);
}

/* After a load, learning goes on from what was loaded, and its next
 * save is the one the board boots from. */
static void learning_resumes(void)
{
    keep(params_c);
    learn(3);
    assert_false(holds(params_c));
    keep(params_c);
    assert_int_equal(save(), IT2_OK);
    boot();
    assert_int_equal(load(), IT2_OK);
    assert_true(holds(params_c));
}

/* Bytes written to the flash by one save. */
static size_t save_bytes(void)
{
    size_t w0 = mcu_fake_flash_written();
    assert_int_equal(save(), IT2_OK);
    return mcu_fake_flash_written() - w0;
}

/* Copy A saved and loaded back at boot, the run learned B since, and the
 * power goes `cut` bytes into saving B: the board boots with A, or with
 * B from the store's very last byte on; learning resumes from it. Every
 * byte of the store: the erase of the older slot, the data, the slot
 * header, the magic. */
static void test_power_cut_at_any_byte_of_a_save_boots_with_the_last_good_copy(void **state)
{
    (void)state;
    boot();
    learn(20);
    keep(params_a);
    assert_int_equal(save(), IT2_OK);
    mcu_fake_flash_copy(flash_then);
    learn(20);
    keep(params_b);
    size_t bytes = save_bytes();
    assert_int_equal(bytes, MCU_FAKE_SLOT_WORDS * 4 + MCU_SLOT_HEADER +
                            IT2_BLOB_SIZE(app.agent.model.params_size));
    for (size_t cut = 0; cut <= bytes; cut++) {
        mcu_fake_flash_restore(flash_then);
        boot();
        assert_int_equal(load(), IT2_OK);
        assert_true(holds(params_a));
        put(params_b);
        mcu_fake_power_cut_after(cut);
        int err = save();
        mcu_fake_power_cut_after(MCU_FAKE_NEVER);
        assert_int_equal(err, cut < bytes ? IT2_E_IO : IT2_OK);
        boot();
        assert_false(holds(params_a));
        assert_int_equal(load(), IT2_OK);
        assert_true(holds(cut < bytes ? params_a : params_b));
        learning_resumes();
    }
}

/* The first save ever, cut anywhere: nothing loads, the network keeps
 * its seed's weights (nothing saved, nothing lost), and learning goes on. */
static void test_power_cut_in_the_first_save_boots_with_nothing_to_load(void **state)
{
    (void)state;
    boot();
    keep(params_a); /* the seed's weights */
    learn(10);
    size_t bytes = save_bytes();
    for (size_t cut = 0; cut < bytes; cut += 7) {
        mcu_fake_reset();
        boot();
        learn(10);
        mcu_fake_power_cut_after(cut);
        assert_int_equal(save(), IT2_E_IO);
        mcu_fake_power_cut_after(MCU_FAKE_NEVER);
        boot();
        assert_int_equal(load(), IT2_E_NODATA);
        assert_true(holds(params_a));
        learning_resumes();
    }
}

/* Every bit of the newest copy (slot header, blob header, payload,
 * trailer) flipped in turn: the board boots with the copy before it, and
 * (tried once a byte) the next save goes over the damaged slot, never
 * over that copy. And
 * every bit of the older copy: the newest still loads. */
static void test_a_flipped_bit_in_a_stored_copy_boots_with_the_other(void **state)
{
    uint32_t seq = 0;
    (void)state;
    boot();
    learn(10);
    keep(params_a);
    assert_int_equal(save(), IT2_OK);
    int slot_a = mcu_params_newest(&seq);
    learn(10);
    keep(params_b);
    assert_int_equal(save(), IT2_OK);
    int slot_b = mcu_params_newest(&seq);
    assert_int_equal(slot_b, 1 - slot_a);
    mcu_fake_flash_copy(flash_then);
    size_t bits = 8 * (MCU_SLOT_HEADER + IT2_BLOB_SIZE(app.agent.model.params_size));
    for (size_t bit = 0; bit < bits; bit++) {
        mcu_fake_flash_restore(flash_then);
        ((uint8_t *)mcu_fake_slot((unsigned)slot_b))[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        boot();
        assert_int_equal(load(), IT2_OK);
        assert_true(holds(params_a));
        if (bit % 8 == 0) { /* once a byte: the save after it */
            learning_resumes();
            assert_int_equal(mcu_params_newest(&seq), slot_b);
        }
    }
    for (size_t bit = 0; bit < bits; bit++) {
        mcu_fake_flash_restore(flash_then);
        ((uint8_t *)mcu_fake_slot((unsigned)slot_a))[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        boot();
        assert_int_equal(load(), IT2_OK);
        assert_true(holds(params_b));
    }
}

/* The newest slot whole, but its blob of another layout version (or
 * another kind of network): written by other firmware, say. The board
 * boots with the copy before it; the next save goes over the foreign
 * one, so a power cut anywhere in it still leaves ours. */
static void test_a_blob_of_another_layout_boots_with_the_copy_before_it(void **state)
{
    static uint8_t foreign[IT2_BLOB_SIZE(4096)];
    uint32_t seq = 0;
    (void)state;
    boot();
    learn(10);
    keep(params_a);
    assert_int_equal(save(), IT2_OK);
    int ours = mcu_params_newest(&seq);
    for (int kind = 0; kind < 2; kind++) {
        int n = it2_blob_write(app.agent.model.algo, app.agent.model.params,
                               app.agent.model.params_size, foreign, sizeof foreign);
        assert_true(n > 0);
        if (kind == 0) {
            foreign[4] = 2; /* layout version 2 */
        } else {
            foreign[6] = IT2_ALGO_BP_Q; /* another network */
        }
        uint32_t crc = it2_crc32(0u, foreign, (size_t)n - IT2_BLOB_TRAILER);
        memcpy(foreign + n - IT2_BLOB_TRAILER, &crc, sizeof crc);
        mcu_fake_reset();
        boot();
        put(params_a);
        assert_int_equal(save(), IT2_OK);
        assert_int_equal(mcu_params_store(foreign, (size_t)n), IT2_OK);
        assert_int_equal(mcu_params_newest(&seq), 1 - ours);
        mcu_fake_flash_copy(flash_then);
        boot();
        assert_int_equal(load(), IT2_OK);
        assert_true(holds(params_a));
        learn(5);
        keep(params_b);
        size_t bytes = save_bytes();
        assert_int_equal(mcu_params_newest(&seq), 1 - ours); /* over the foreign slot */
        for (size_t cut = 0; cut <= bytes; cut += 5) {
            mcu_fake_flash_restore(flash_then);
            boot();
            assert_int_equal(load(), IT2_OK);
            put(params_b);
            mcu_fake_power_cut_after(cut);
            save();
            mcu_fake_power_cut_after(MCU_FAKE_NEVER);
            boot();
            assert_int_equal(load(), IT2_OK);
            assert_true(holds(cut < bytes ? params_a : params_b));
        }
    }
}

static void test_only_foreign_blobs_stored_load_nothing_and_leave_the_network(void **state)
{
    static uint8_t foreign[IT2_BLOB_SIZE(4096)];
    (void)state;
    boot();
    int n = it2_blob_write(app.agent.model.algo, app.agent.model.params,
                           app.agent.model.params_size, foreign, sizeof foreign);
    foreign[4] = 2;
    uint32_t crc = it2_crc32(0u, foreign, (size_t)n - IT2_BLOB_TRAILER);
    memcpy(foreign + n - IT2_BLOB_TRAILER, &crc, sizeof crc);
    assert_int_equal(mcu_params_store(foreign, (size_t)n), IT2_OK);
    assert_int_equal(mcu_params_store(foreign, (size_t)n), IT2_OK);
    keep(params_a);
    boot();
    learn(3);
    keep(params_b);
    assert_int_equal(load(), IT2_E_VERSION);
    assert_true(holds(params_b));
}

/* ---- the binding ---- */

static void answer(int32_t seq)
{
    struct hal_command c;
    memset(&c, 0, sizeof c);
    c.seq = seq;
    c.action = 2;
    c.q[0] = (float)seq;
    assert_int_equal(hal_command_write(&c), IT2_OK);
}

static void test_hal_delivers_a_frame_and_sends_its_command(void **state)
{
    struct hal_frame f, g;
    struct hal_command c;
    uint8_t type, p[256];
    size_t len;
    (void)state;

    sample_frame(&f, 0);
    rx_frame(&f);
    assert_int_equal(hal_frame_read(&g, 1000), IT2_OK);
    assert_int_equal(g.seq, 0);
    assert_memory_equal(g.ranges_m, f.ranges_m, sizeof f.ranges_m);
    answer(0);
    assert_int_equal(tx_message(0, &type, p, &len), 0);
    assert_int_equal(type, MCU_MSG_COMMAND);
    assert_int_equal(mcu_command_decode(p, len, &c), IT2_OK);
    assert_int_equal(c.seq, 0);
    assert_int_equal(c.action, 2);
}

static void test_hal_answers_a_repeated_frame_from_cache_and_never_delivers_it(void **state)
{
    struct hal_frame f, g;
    struct hal_command c;
    struct mcu_bye bye;
    uint8_t type, p[256];
    size_t len;
    (void)state;

    sample_frame(&f, 4);
    rx_frame(&f);
    assert_int_equal(hal_frame_read(&g, 1000), IT2_OK);
    answer(4);
    rx_frame(&f);  /* the bridge lost the answer and repeats */
    sample_frame(&f, 5);
    rx_frame(&f);
    assert_int_equal(hal_frame_read(&g, 1000), IT2_OK);
    assert_int_equal(g.seq, 5);
    assert_int_equal(tx_count(), 2);
    assert_int_equal(tx_message(1, &type, p, &len), 0);
    assert_int_equal(mcu_command_decode(p, len, &c), IT2_OK);
    assert_int_equal(c.seq, 4);
    assert_true(c.q[0] == 4.0f);
    hal_mcu_stats(&bye);
    assert_int_equal(bye.frames, 2);
    assert_int_equal(bye.repeats, 1);
}

static void test_hal_ignores_a_stale_frame_unless_it_says_done(void **state)
{
    struct hal_frame f, g;
    struct mcu_bye bye;
    (void)state;

    sample_frame(&f, 9);
    rx_frame(&f);
    assert_int_equal(hal_frame_read(&g, 1000), IT2_OK);
    answer(9);
    sample_frame(&f, 3);
    rx_frame(&f);
    f.done = 1;
    rx_frame(&f);
    assert_int_equal(hal_frame_read(&g, 1000), IT2_OK);
    assert_int_equal(g.seq, 3);
    assert_int_equal(g.done, 1);
    hal_mcu_stats(&bye);
    assert_int_equal(bye.stale, 1);
}

static void test_hal_reports_a_damaged_frame_as_corrupt_and_reads_on(void **state)
{
    struct hal_frame f, g;
    struct mcu_bye bye;
    (void)state;

    sample_frame(&f, 1);
    uint8_t p[MCU_FRAME_BYTES];
    mcu_frame_encode(&f, p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_FRAME, p, sizeof p);
    wire[20] ^= 0x40u;
    mcu_fake_rx(wire, wire_n);
    rx_frame(&f);
    assert_int_equal(hal_frame_read(&g, 1000), IT2_E_CORRUPT);
    assert_int_equal(hal_frame_read(&g, 1000), IT2_OK);
    assert_int_equal(g.seq, 1);
    hal_mcu_stats(&bye);
    assert_int_equal(bye.corrupt, 1);
}

static void test_hal_timeout_stops_the_motors(void **state)
{
    struct hal_frame g;
    struct hal_command c;
    uint8_t type, p[256];
    size_t len;
    (void)state;

    assert_int_equal(hal_frame_read(&g, 50), IT2_E_TIMEOUT);
    assert_int_equal(tx_count(), 1);
    assert_int_equal(tx_message(0, &type, p, &len), 0);
    assert_int_equal(type, MCU_MSG_COMMAND);
    assert_int_equal(mcu_command_decode(p, len, &c), IT2_OK);
    assert_int_equal(c.seq, -1);
    assert_int_equal(c.action, -1);
    assert_true(c.left_mps == 0.0f && c.right_mps == 0.0f);
}

static void rx_config(uint8_t algo, uint32_t timeout_ms, float epsilon)
{
    struct mcu_config k = config_with(algo, 17u, timeout_ms, epsilon);
    uint8_t p[MCU_PROTO_RX_MAX];
    size_t n = mcu_config_encode(&k, p, sizeof p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_CONFIG, p, n);
    mcu_fake_rx(wire, wire_n);
}

static void test_hal_config_read_says_hello_and_takes_only_what_it_can_run(void **state)
{
    struct mcu_config k;
    uint8_t type, p[256];
    size_t len;
    (void)state;

    rx_config(9, 5000, 0.15f);
    rx_config(IT2_ALGO_IT2FNN_Q, 0, 0.15f);
    rx_config(IT2_ALGO_IT2FNN_Q, 5000, 1.5f);
    rx_config(IT2_ALGO_IT2FNN_Q, 2500, 0.5f);
    assert_int_equal(hal_mcu_config_read(&k, 100), IT2_E_INVAL);
    assert_int_equal(hal_mcu_config_read(&k, 100), IT2_E_INVAL);
    assert_int_equal(hal_mcu_config_read(&k, 100), IT2_E_INVAL);
    assert_int_equal(hal_mcu_config_read(&k, 100), IT2_OK);
    assert_int_equal(k.run.seed, 17u);
    assert_int_equal(k.run.app.frame_timeout_ms, 2500u);
    assert_true(k.run.agent.epsilon == 0.5f);
    assert_int_equal(tx_message(0, &type, p, &len), 0);
    assert_int_equal(type, MCU_MSG_HELLO);
    assert_int_equal(mcu_get32(p), MCU_PROTO_VERSION);
    assert_int_equal(hal_mcu_config_read(&k, 3000), IT2_E_TIMEOUT);
    assert_true(tx_count() >= 3 + 3); /* one HELLO a second while waiting */
}

static void test_hal_log_sends_the_value_and_the_message(void **state)
{
    uint8_t type, p[256];
    size_t len;
    (void)state;

    hal_log("motors stopped", -62);
    assert_int_equal(tx_message(0, &type, p, &len), 0);
    assert_int_equal(type, MCU_MSG_LOG);
    assert_int_equal((int32_t)mcu_get32(p), -62);
    assert_int_equal(len, 4 + strlen("motors stopped"));
    assert_memory_equal(p + 4, "motors stopped", len - 4);
}

/* ---- the image (mcu_app_main) over the fake board ----
 * CONFIG and frames as the bridge sends them, the board's clock at 1 MHz
 * advancing 1 ms per read; what the image sends is read back from the
 * fake UART. */

static int32_t run_seq;

static void rx_run_config(uint8_t flags, uint32_t timeout_ms)
{
    struct mcu_config k;
    uint8_t p[MCU_PROTO_RX_MAX];
    k.flags = flags;
    it2_run_cfg_default(&k.run);
    k.run.seed = 17u;
    k.run.app.frame_timeout_ms = timeout_ms;
    size_t n = mcu_config_encode(&k, p, sizeof p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_CONFIG, p, n);
    mcu_fake_rx(wire, wire_n);
}

/* The next frame of the run: episode e, step s, obstacles around. */
static struct hal_frame run_frame(int32_t e, int32_t s, int eval, int last)
{
    struct hal_frame f;
    memset(&f, 0, sizeof f);
    f.seq = run_seq++;
    f.utime = 100000 * (int64_t)f.seq;
    f.episode = e;
    f.step = s;
    for (int b = 0; b < HAL_BEAMS; b++) {
        f.ranges_m[b] = 0.4f + (float)(((uint32_t)f.seq * 7u + (uint32_t)b * 13u) % 40u) * 0.1f;
    }
    f.range_max_m = 5.0f;
    f.goal_dist_m = 6.0f - 0.02f * (float)s;
    f.goal_angle_rad = 0.1f * (float)(f.seq % 20) - 1.0f;
    f.eval = (uint8_t)eval;
    f.timeout = (uint8_t)last;
    return f;
}

static void rx_frame_at(uint64_t ticks, const struct hal_frame *f)
{
    uint8_t p[MCU_FRAME_BYTES];
    mcu_frame_encode(f, p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_FRAME, p, sizeof p);
    mcu_fake_rx_at(ticks, wire, wire_n);
}

/* An episode of n frames, the last one at its step limit. */
static void rx_episode(int32_t e, int n, int eval)
{
    for (int s = 0; s < n; s++) {
        struct hal_frame f = run_frame(e, s, eval, s == n - 1);
        rx_frame(&f);
    }
}

static void rx_done(void)
{
    struct hal_frame f = run_frame(99, 0, 1, 0);
    f.done = 1;
    rx_frame(&f);
}

/* What the image sent, in order: message types, commands (stops apart),
 * the logs and the BYE. */
struct tx_seen {
    uint8_t types[512];
    uint8_t stop[512]; /* 1: a stop command (seq -1) */
    size_t n;
    unsigned hellos, commands, stops, logs, acks, readies;
    int32_t ack[64][2];  /* each PARAMS_ACK: result, bytes taken */
    int32_t ready[2];    /* the last READY: result, params */
    char log[4][96];
    int32_t log_value[4];
    int bye_seen;
    struct mcu_bye bye;  /* the BYE, decoded */
};

static void tx_see(struct tx_seen *t)
{
    uint8_t type, p[256];
    size_t len;
    memset(t, 0, sizeof *t);
    for (size_t i = 0; tx_message(i, &type, p, &len) == 0; i++) {
        struct hal_command c;
        struct mcu_log_head log;
        struct mcu_params_ack ack;
        struct mcu_ready ready;
        size_t k = t->n < sizeof t->types ? t->n++ : sizeof t->types - 1;
        t->types[k] = type;
        t->stop[k] = 0;
        if (type == MCU_MSG_HELLO) {
            t->hellos++;
        } else if (type == MCU_MSG_COMMAND && mcu_command_decode(p, len, &c) == IT2_OK) {
            c.seq >= 0 ? t->commands++ : t->stops++;
            t->stop[k] = c.seq < 0;
        } else if (type == MCU_MSG_LOG && mcu_log_head_decode(p, len, &log) == IT2_OK) {
            if (t->logs < 4) {
                size_t k = len - MCU_LOG_BYTES;
                memcpy(t->log[t->logs], p + MCU_LOG_BYTES, k < 95 ? k : 95);
                t->log_value[t->logs] = log.value;
            }
            t->logs++;
        } else if (type == MCU_MSG_PARAMS_ACK && mcu_params_ack_decode(p, len, &ack) == IT2_OK) {
            if (t->acks < 64) {
                t->ack[t->acks][0] = ack.result;
                t->ack[t->acks][1] = (int32_t)ack.taken;
            }
            t->acks++;
        } else if (type == MCU_MSG_READY && mcu_ready_decode(p, len, &ready) == IT2_OK) {
            t->readies++;
            t->ready[0] = ready.result;
            t->ready[1] = ready.params;
        } else if (type == MCU_MSG_BYE && mcu_bye_decode(p, len, &t->bye) == IT2_OK) {
            t->bye_seen = 1;
        }
    }
}

static int setup_image(void **state)
{
    setup(state);
    memset(mcu_app_resume(), 0, sizeof *mcu_app_resume()); /* RAM at power on */
    run_seq = 0;
    return 0;
}

static void test_image_runs_a_config_to_done_with_the_watchdog_kicked(void **state)
{
    struct tx_seen t;
    (void)state;
    rx_run_config(0, 5000);
    rx_episode(0, 10, 0);
    rx_episode(1, 5, 1);
    rx_done();
    assert_int_equal(mcu_app_main(), 0);
    assert_int_equal(mcu_fake_watchdog_ms(), MCU_WATCHDOG_MS);
    assert_true(mcu_fake_watchdog_kicks() >= 15);
    tx_see(&t);
    assert_int_equal(t.types[0], MCU_MSG_HELLO);
    assert_int_equal(t.readies, 1);
    assert_int_equal(t.ready[0], IT2_OK);
    assert_int_equal(t.commands, 15);
    assert_int_equal(t.logs, 0);
    assert_true(t.bye_seen);
    assert_int_equal(t.bye.result, 0);
    assert_int_equal(t.bye.frames, 16); /* and the done one */
    assert_true(t.bye.updates > 0);
}

/* The bridge goes silent for 3 s in the middle of an episode (frame
 * timeout 200 ms): the motors are stopped at every timeout, the watchdog
 * kicked all the while, one line says so, and when frames come back the
 * run goes on to its end instead of having ended at the first timeout. */
static void test_lost_peer_stops_the_motors_and_the_run_goes_on_when_frames_return(void **state)
{
    struct tx_seen t;
    (void)state;
    rx_run_config(0, 200);
    for (int s = 0; s < 5; s++) {
        struct hal_frame f = run_frame(0, s, 0, 0);
        rx_frame(&f);
    }
    for (int s = 5; s < 10; s++) {
        struct hal_frame f = run_frame(0, s, 0, s == 9);
        rx_frame_at(3000000u, &f);
    }
    rx_done();
    assert_int_equal(mcu_app_main(), 0);
    tx_see(&t);
    assert_int_equal(t.commands, 10);
    /* between the 5th answer and the 6th: a stop every 200 ms of the gap */
    unsigned answers = 0, gap_stops = 0;
    for (size_t i = 0; i < t.n; i++) {
        if (t.types[i] == MCU_MSG_COMMAND && !t.stop[i]) {
            answers++;
        }
        gap_stops += answers == 5 && t.stop[i];
    }
    assert_true(gap_stops >= 12 && gap_stops <= 15);
    assert_int_equal(t.logs, 2);
    assert_non_null(strstr(t.log[0], "no frame from the bridge: motors stopped"));
    assert_int_equal(t.log_value[0], IT2_E_TIMEOUT);
    assert_non_null(strstr(t.log[1], "frames again"));
    assert_int_equal(t.log_value[1], 5);
    assert_true(mcu_fake_watchdog_kicks() >= 2500); /* while it waited */
    assert_true(t.bye_seen);
    assert_int_equal(t.bye.result, 0);
    assert_int_equal(t.bye.frames, 11);
}

/* The stored copy of a run's parameters, as payload bytes. */
static const uint8_t *stored_params(size_t *n)
{
    static uint8_t blob[IT2_BLOB_SIZE(4096)];
    size_t len = 0;
    assert_int_equal(mcu_params_load(blob, sizeof blob, &len), IT2_OK);
    *n = len - IT2_BLOB_SIZE(0);
    return blob + IT2_BLOB_HEADER;
}

static const struct it2_model *image_model(void)
{
    return &mcu_app_state()->agent.model;
}

static void test_save_flag_stores_every_episode_that_learned_and_the_end(void **state)
{
    uint32_t seq = 0;
    size_t n = 0;
    (void)state;
    rx_run_config(MCU_CFG_SAVE, 5000);
    rx_episode(0, 10, 0);
    rx_episode(1, 10, 0);
    rx_episode(2, 5, 1); /* greedy: learns nothing, stored nothing */
    rx_done();
    assert_int_equal(mcu_app_main(), 0);
    assert_true(mcu_params_newest(&seq) >= 0);
    assert_int_equal(seq, 3); /* two episodes, then the end of the run */
    const uint8_t *p = stored_params(&n);
    assert_int_equal(n, image_model()->params_size);
    assert_memory_equal(p, image_model()->params, n);
}

/* A run with MCU_CFG_SAVE reset (by the watchdog) in its second
 * episode, after the first was stored: the image comes back with no
 * CONFIG, stops the motors first, loads the stored copy and answers the
 * frames that follow. They are greedy, so the copy it stores at the end
 * is what it loaded: the first episode's, bit for bit. */
/* A run with MCU_CFG_SAVE: episode 0 (10 steps, stored), `before` frames
 * of episode 1, the reset (once all of that is read), then episode 2 of
 * `after` steps (greedy if `eval`) and the end, queued for the image that
 * comes back. Returns once the first image is reset. */
static void run_until_a_reset_in_episode_1(int before, int after, int eval)
{
    jmp_buf reset;
    rx_run_config(MCU_CFG_SAVE, 5000);
    rx_episode(0, 10, 0);
    for (int s = 0; s < before; s++) {
        struct hal_frame f = run_frame(1, s, 0, 0);
        rx_frame(&f);
    }
    mcu_fake_reset_after_rx(mcu_fake_rx_queued(), &reset);
    rx_episode(2, after, eval);
    rx_done();
    if (setjmp(reset) == 0) {
        mcu_app_main();
        fail_msg("the run ended before the reset");
    }
}

static void test_a_reset_in_a_run_resumes_it_from_the_last_stored_copy(void **state)
{
    struct tx_seen t;
    size_t n = 0;
    uint32_t seq = 0;
    static uint8_t first[4096];
    (void)state;
    run_until_a_reset_in_episode_1(4, 6, 1);
    assert_true(mcu_params_newest(&seq) >= 0);
    assert_int_equal(seq, 1);
    const uint8_t *p = stored_params(&n);
    memcpy(first, p, n);
    assert_int_equal(mcu_app_resume()->saved, 1);
    mcu_fake_tx_clear();
    mcu_fake_set_reset_cause(BOARD_RESET_WATCHDOG);
    assert_int_equal(mcu_app_main(), 0);
    tx_see(&t);
    assert_int_equal(t.hellos, 0);
    assert_int_equal(t.types[0], MCU_MSG_COMMAND);
    assert_true(t.stops >= 1);
    assert_int_equal(t.logs, 1);
    assert_non_null(strstr(t.log[0], "reset by the watchdog: run resumed"));
    assert_int_equal(t.log_value[0], IT2_OK);
    assert_int_equal(t.commands, 6);
    assert_int_equal(t.bye.result, 0);
    assert_int_equal(t.bye.params, 0);
    assert_int_equal(mcu_params_newest(&seq) >= 0, 1);
    assert_int_equal(seq, 2);
    p = stored_params(&n);
    assert_memory_equal(p, first, n);
    assert_memory_equal(image_model()->params, first, n);
}

/* A run reset in its second episode (after the first was stored) goes on
 * learning from the stored copy: the frames after the reset teach it, and
 * its next episode is stored in turn. */
static void test_a_resumed_run_goes_on_learning_and_storing(void **state)
{
    struct tx_seen t;
    uint32_t seq = 0;
    (void)state;
    run_until_a_reset_in_episode_1(3, 10, 0);
    mcu_fake_tx_clear();
    mcu_fake_set_reset_cause(BOARD_RESET_OTHER);
    assert_int_equal(mcu_app_main(), 0);
    tx_see(&t);
    assert_non_null(strstr(t.log[0], "reset: run resumed"));
    assert_int_equal(t.log_value[0], IT2_OK);
    assert_int_equal(t.commands, 10);
    assert_true(t.bye.updates > 0);
    assert_true(mcu_params_newest(&seq) >= 0);
    assert_int_equal(seq, 3); /* episode 0, episode 2, the end */
}

/* After a power loss RAM holds nothing to trust, whatever it reads: the
 * image waits for a CONFIG as at the first start. */
static void test_after_a_power_loss_the_image_waits_for_a_config(void **state)
{
    jmp_buf reset;
    struct tx_seen t;
    (void)state;
    rx_run_config(MCU_CFG_SAVE, 5000);
    rx_episode(0, 10, 0);
    mcu_fake_reset_after_rx(mcu_fake_rx_queued(), &reset);
    rx_run_config(0, 5000);
    rx_episode(0, 3, 0);
    rx_done();
    if (setjmp(reset) == 0) {
        mcu_app_main();
        fail_msg("the run ended before the power went");
    }
    mcu_fake_tx_clear();
    mcu_fake_set_reset_cause(BOARD_RESET_POWER);
    assert_int_equal(mcu_app_main(), 0);
    tx_see(&t);
    assert_int_equal(t.types[0], MCU_MSG_HELLO);
    assert_int_equal(t.logs, 0);
    assert_int_equal(t.commands, 3);
}

/* A reset that comes back every time (a fault the run runs into again)
 * is resumed MCU_RESUME_MAX times with no store between, then the image
 * waits for a CONFIG instead of looping for ever. */
static void test_resets_with_no_progress_stop_being_resumed(void **state)
{
    jmp_buf reset;
    struct tx_seen t;
    volatile unsigned resumed = 0;
    (void)state;
    rx_run_config(0, 5000);
    rx_episode(0, 2, 0);
    for (unsigned r = 0; r <= MCU_RESUME_MAX; r++) {
        mcu_fake_reset_after_rx(mcu_fake_rx_queued(), &reset);
        struct hal_frame f = run_frame(0, 2 + (int32_t)r, 0, 0);
        rx_frame(&f);
        if (setjmp(reset) == 0) {
            mcu_app_main();
            fail_msg("the run ended before the reset");
        }
        tx_see(&t);
        resumed += t.logs == 1 && strstr(t.log[0], "run resumed") != NULL;
        mcu_fake_tx_clear();
        mcu_fake_set_reset_cause(BOARD_RESET_WATCHDOG);
    }
    assert_int_equal(resumed, MCU_RESUME_MAX);
    rx_run_config(0, 5000);
    rx_done();
    assert_int_equal(mcu_app_main(), 0);
    tx_see(&t);
    assert_int_equal(t.types[0], MCU_MSG_HELLO);
}

/* ---- a policy trained elsewhere: PARAMS pieces, then CONFIG with
 * MCU_CFG_LOAD (what `it2 pil --params-in` sends) ---- */

static uint8_t deploy[IT2_BLOB_SIZE(4096)];
static uint8_t deploy_params[4096];

/* A blob of IT2FNN-Q's parameters as a run with another seed learned
 * them, into deploy[] (its payload also in deploy_params); its size. */
static size_t trained_blob(void)
{
    boot();
    learn(10);
    keep(deploy_params);
    int n = it2_blob_write(app.agent.model.algo, app.agent.model.params,
                           app.agent.model.params_size, deploy, sizeof deploy);
    assert_true(n > 0);
    hal_init(); /* the image starts from here */
    return (size_t)n;
}

/* The blob's CRC again after a change to it (a foreign blob, whole). */
static void reseal(uint8_t *blob, size_t n)
{
    uint32_t crc = it2_crc32(0u, blob, n - IT2_BLOB_TRAILER);
    memcpy(blob + n - IT2_BLOB_TRAILER, &crc, sizeof crc);
}

static void rx_piece(const uint8_t *blob, size_t total, size_t off, size_t n)
{
    uint8_t p[MCU_PROTO_RX_MAX];
    size_t len = mcu_params_encode((uint32_t)total, (uint32_t)off, blob + off, n, p);
    wire_n = 0;
    mcu_tx_frame(wire_putc, MCU_MSG_PARAMS, p, len);
    mcu_fake_rx(wire, wire_n);
}

/* The whole blob in pieces of `piece` bytes; how many. */
static unsigned rx_upload(const uint8_t *blob, size_t total, size_t piece)
{
    unsigned k = 0;
    for (size_t off = 0; off < total; off += piece, k++) {
        rx_piece(blob, total, off, total - off < piece ? total - off : piece);
    }
    return k;
}

/* The run the image answers frames with: greedy, so it learns nothing
 * and the parameters it ends with are the ones it started from. */
static void rx_greedy_run(uint8_t flags)
{
    rx_run_config(flags, 5000);
    rx_episode(0, 6, 1);
    rx_done();
}

/* Uploaded whole (the pieces any size: 81 bytes puts the blob's CRC
 * across the last two), each piece answered with where the next one
 * goes, committed to a slot, loaded: the run answers its frames with
 * exactly those parameters. */
static void test_an_uploaded_blob_is_what_the_run_runs(void **state)
{
    static const size_t pieces[] = { MCU_PARAMS_PIECE_MAX, 81, 40 };
    struct tx_seen t;
    uint32_t seq = 0;
    (void)state;
    for (size_t i = 0; i < sizeof pieces / sizeof pieces[0]; i++) {
        setup_image(state);
        size_t n = trained_blob();
        unsigned k = rx_upload(deploy, n, pieces[i]);
        rx_greedy_run(MCU_CFG_LOAD);
        assert_int_equal(mcu_app_main(), 0);
        tx_see(&t);
        assert_int_equal(t.acks, k);
        for (unsigned a = 0; a < k && a < 64; a++) {
            assert_int_equal(t.ack[a][0], IT2_OK);
            assert_int_equal(t.ack[a][1], a + 1 == k ? n : (a + 1) * pieces[i]);
        }
        assert_int_equal(t.readies, 1);
        assert_int_equal(t.ready[0], IT2_OK);
        assert_int_equal(t.ready[1], IT2_OK);
        assert_int_equal(t.logs, 0);
        assert_int_equal(t.commands, 6);
        assert_int_equal(t.bye.result, 0);
        assert_int_equal(t.bye.params, 0);
        assert_memory_equal(image_model()->params, deploy_params, image_model()->params_size);
        assert_true(mcu_params_newest(&seq) >= 0);
        assert_int_equal(seq, 1);
    }
}

/* Wherever a byte of the blob is flipped (header, payload, CRC), its CRC
 * fails as the last piece comes: that piece is not written, so the slot
 * is never committed, and the run is refused (no older copy instead):
 * one line, the motors stopped, READY and BYE with the error, not a
 * single command. */
static void test_a_damaged_upload_is_refused_and_nothing_runs(void **state)
{
    struct tx_seen t;
    uint32_t seq = 0;
    (void)state;
    size_t n = trained_blob();
    const size_t at[] = { 0, 6, IT2_BLOB_HEADER + 100, n - IT2_BLOB_TRAILER - 1, n - 1 };
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        setup_image(state);
        n = trained_blob();
        put(deploy_params);
        assert_int_equal(save(), IT2_OK); /* an older good copy is there */
        hal_init();
        deploy[at[i]] ^= 0x10u;
        unsigned k = rx_upload(deploy, n, MCU_PARAMS_PIECE_MAX);
        rx_greedy_run(MCU_CFG_LOAD);
        assert_int_equal(mcu_app_main(), 1);
        tx_see(&t);
        assert_int_equal(t.acks, k);
        assert_int_equal(t.ack[k - 1][0], IT2_E_CORRUPT);
        assert_int_equal(t.readies, 1);
        assert_int_equal(t.ready[0], IT2_E_CORRUPT);
        assert_int_equal(t.ready[1], IT2_E_CORRUPT);
        assert_int_equal(t.logs, 1);
        assert_non_null(strstr(t.log[0], "parameters not loaded: run refused, motors stopped"));
        assert_int_equal(t.log_value[0], IT2_E_CORRUPT);
        assert_int_equal(t.commands, 0);
        assert_true(t.stops >= 1);
        assert_true(t.bye_seen);
        assert_int_equal(t.bye.result, IT2_E_CORRUPT);
        assert_int_equal(t.bye.params, IT2_E_CORRUPT);
        assert_true(mcu_params_newest(&seq) >= 0);
        assert_int_equal(seq, 1); /* only the copy before */
    }
}

/* A whole blob of another network (its CRC right) is stored, but does
 * not load; the older copy of ours is not loaded in its place. */
static void test_an_uploaded_blob_of_another_network_is_refused_not_replaced(void **state)
{
    struct tx_seen t;
    (void)state;
    size_t n = trained_blob();
    put(deploy_params);
    assert_int_equal(save(), IT2_OK);
    hal_init();
    deploy[6] = IT2_ALGO_BP_Q;
    reseal(deploy, n);
    rx_upload(deploy, n, MCU_PARAMS_PIECE_MAX);
    rx_greedy_run(MCU_CFG_LOAD);
    assert_int_equal(mcu_app_main(), 1);
    tx_see(&t);
    assert_int_equal(t.ready[0], IT2_E_VERSION);
    assert_int_equal(t.bye.params, IT2_E_VERSION);
    assert_int_equal(t.commands, 0);
}

/* A piece repeated (its answer lost), one ahead of its place, one with
 * another total or a bad CRC: none changes the upload; each good one is
 * answered with where to go on from, the bad frame not at all. */
static void test_upload_pieces_out_of_place_change_nothing(void **state)
{
    const size_t m = MCU_PARAMS_PIECE_MAX;
    struct tx_seen t;
    (void)state;
    size_t n = trained_blob();
    rx_piece(deploy, n, 0, m);
    rx_piece(deploy, n, m, m);
    rx_piece(deploy, n, m, m);         /* again */
    rx_piece(deploy, n, 3 * m, m);     /* ahead */
    rx_piece(deploy, n + 4, 2 * m, m); /* another total */
    wire_n = 0;
    uint8_t p[MCU_PROTO_RX_MAX];
    mcu_tx_frame(wire_putc, MCU_MSG_PARAMS, p,
                 mcu_params_encode((uint32_t)n, (uint32_t)(2 * m), deploy + 2 * m, m, p));
    wire[10] ^= 1u;
    mcu_fake_rx(wire, wire_n);         /* damaged on the line */
    for (size_t off = 2 * m; off < n; off += m) {
        rx_piece(deploy, n, off, n - off < m ? n - off : m);
    }
    rx_greedy_run(MCU_CFG_LOAD);
    assert_int_equal(mcu_app_main(), 0);
    tx_see(&t);
    const int32_t taken[] = { (int32_t)m, 2 * (int32_t)m, 2 * (int32_t)m, 2 * (int32_t)m,
                              2 * (int32_t)m, 3 * (int32_t)m };
    for (size_t a = 0; a < sizeof taken / sizeof taken[0]; a++) {
        assert_int_equal(t.ack[a][0], IT2_OK);
        assert_int_equal(t.ack[a][1], taken[a]);
    }
    assert_int_equal(t.ack[t.acks - 1][1], n);
    assert_int_equal(t.bye.corrupt, 1);
    assert_int_equal(t.ready[0], IT2_OK);
    assert_memory_equal(image_model()->params, deploy_params, image_model()->params_size);
}

/* MCU_CFG_LOAD with nothing stored: refused, not run on the seed's weights. */
static void test_the_load_flag_with_nothing_stored_refuses_the_run(void **state)
{
    struct tx_seen t;
    (void)state;
    rx_greedy_run(MCU_CFG_LOAD);
    assert_int_equal(mcu_app_main(), 1);
    tx_see(&t);
    assert_int_equal(t.ready[0], IT2_E_NODATA);
    assert_int_equal(t.commands, 0);
    assert_int_equal(t.bye.result, IT2_E_NODATA);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_frame_survives_encoding_and_receipt_bit_for_bit, setup),
        cmocka_unit_test_setup(test_command_and_config_round_trip, setup),
        cmocka_unit_test_setup(test_a_config_fits_the_firmwares_receive_buffer, setup),
        cmocka_unit_test_setup(test_payload_of_the_wrong_length_does_not_decode, setup),
        cmocka_unit_test_setup(test_any_flipped_bit_drops_the_frame_and_a_later_one_gets_through, setup),
        cmocka_unit_test_setup(test_bytes_before_the_sync_are_skipped_and_reported_once, setup),
        cmocka_unit_test_setup(test_a_length_beyond_the_receive_buffer_is_refused_at_once, setup),
        cmocka_unit_test_setup(test_sending_cuts_a_long_payload_to_the_maximum, setup),
        cmocka_unit_test_setup(test_params_load_of_never_stored_flash_is_nodata, setup),
        cmocka_unit_test_setup(test_params_store_then_load_gives_the_same_bytes, setup),
        cmocka_unit_test_setup(test_params_newest_store_wins_and_slots_alternate, setup),
        cmocka_unit_test_setup(test_params_damaged_newest_copy_falls_back_to_the_older, setup),
        cmocka_unit_test_setup(test_params_power_cut_at_any_byte_leaves_a_good_copy, setup),
        cmocka_unit_test_setup(test_power_cut_at_any_byte_of_a_save_boots_with_the_last_good_copy, setup),
        cmocka_unit_test_setup(test_power_cut_in_the_first_save_boots_with_nothing_to_load, setup),
        cmocka_unit_test_setup(test_a_flipped_bit_in_a_stored_copy_boots_with_the_other, setup),
        cmocka_unit_test_setup(test_a_blob_of_another_layout_boots_with_the_copy_before_it, setup),
        cmocka_unit_test_setup(test_only_foreign_blobs_stored_load_nothing_and_leave_the_network, setup),
        cmocka_unit_test_setup(test_params_larger_than_a_slot_are_refused, setup),
        cmocka_unit_test_setup(test_params_sequence_numbers_compare_across_wrap, setup),
        cmocka_unit_test_setup(test_params_load_into_a_small_buffer_is_refused_untouched, setup),
        cmocka_unit_test_setup(test_image_runs_a_config_to_done_with_the_watchdog_kicked, setup_image),
        cmocka_unit_test_setup(test_lost_peer_stops_the_motors_and_the_run_goes_on_when_frames_return, setup_image),
        cmocka_unit_test_setup(test_save_flag_stores_every_episode_that_learned_and_the_end, setup_image),
        cmocka_unit_test_setup(test_a_reset_in_a_run_resumes_it_from_the_last_stored_copy, setup_image),
        cmocka_unit_test_setup(test_a_resumed_run_goes_on_learning_and_storing, setup_image),
        cmocka_unit_test_setup(test_after_a_power_loss_the_image_waits_for_a_config, setup_image),
        cmocka_unit_test_setup(test_resets_with_no_progress_stop_being_resumed, setup_image),
        cmocka_unit_test_setup(test_an_uploaded_blob_is_what_the_run_runs, setup_image),
        cmocka_unit_test_setup(test_a_damaged_upload_is_refused_and_nothing_runs, setup_image),
        cmocka_unit_test_setup(test_an_uploaded_blob_of_another_network_is_refused_not_replaced, setup_image),
        cmocka_unit_test_setup(test_upload_pieces_out_of_place_change_nothing, setup_image),
        cmocka_unit_test_setup(test_the_load_flag_with_nothing_stored_refuses_the_run, setup_image),
        cmocka_unit_test_setup(test_hal_delivers_a_frame_and_sends_its_command, setup),
        cmocka_unit_test_setup(test_hal_answers_a_repeated_frame_from_cache_and_never_delivers_it, setup),
        cmocka_unit_test_setup(test_hal_ignores_a_stale_frame_unless_it_says_done, setup),
        cmocka_unit_test_setup(test_hal_reports_a_damaged_frame_as_corrupt_and_reads_on, setup),
        cmocka_unit_test_setup(test_hal_timeout_stops_the_motors, setup),
        cmocka_unit_test_setup(test_hal_config_read_says_hello_and_takes_only_what_it_can_run, setup),
        cmocka_unit_test_setup(test_hal_log_sends_the_value_and_the_message, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
