/* libFuzzer target: the MCU's UART protocol (hal/mcu/mcu_proto.c and the
 * codecs generated from hal/mcu/proto/uart.msg): the frame parser
 * mcu_rx_push on an arbitrary byte stream, and the payload decoders of
 * every message on arbitrary payloads.
 *
 * Input: the whole input is the byte stream; its bytes after the first
 * are also each decoder's payload.
 *
 * Properties (mcu_proto.h):
 *   - mcu_rx_push returns only 1, 0 or IT2_E_CORRUPT; a frame it hands
 *     back has len <= MCU_PROTO_RX_MAX, and the stream's last 8 + len
 *     bytes are exactly that frame as mcu_tx_frame sends it (sync, type,
 *     len, payload, CRC);
 *   - whatever the stream left it in, 110 bytes of 0x00 and then a good
 *     frame are received: 0 on every byte of the frame but its last;
 *   - a decoder refuses a payload of the wrong length (CORRUPT; CONFIG
 *     also INVAL for a field out of range, PARAMS CORRUPT for a piece
 *     past its blob's end) leaving its output untouched; what it accepts
 *     encodes back to the same bytes. */
#include "fuzz.h"
#include "it2_err.h"
#include "mcu_proto.h"

#define STREAM_MAX 4096u

static uint8_t tx[MCU_PROTO_MAX_PAYLOAD + 8u];
static size_t tx_n;

static void tx_put(uint8_t b)
{
    if (tx_n < sizeof tx) {
        tx[tx_n++] = b;
    }
}

/* The frame mcu_tx_frame sends for (type, payload, n) into tx. */
static void frame_bytes(uint8_t type, const uint8_t *payload, size_t n)
{
    tx_n = 0;
    mcu_tx_frame(tx_put, type, payload, n);
}

/* A generated codec of a message of fixed fields (tail: 1 when bytes may
 * follow them): refuses a payload of another length untouched, else
 * encodes the fields back to the payload's first bytes. */
#define CHECK_FIXED(name, type, bytes, tail)                                         \
    do {                                                                             \
        type m_, m0_;                                                                \
        static uint8_t o_[bytes];                                                    \
        memset(&m0_, 0xA5, sizeof m0_);                                              \
        m_ = m0_;                                                                    \
        int e_ = name##_decode(p, n, &m_);                                           \
        int ok_ = (tail) ? n >= (bytes) : n == (bytes);                              \
        FUZZ_CHECK(e_ == (ok_ ? IT2_OK : IT2_E_CORRUPT), #name " of %zu bytes: %d", n, \
                   e_);                                                              \
        if (e_ == IT2_OK) {                                                          \
            FUZZ_CHECK(name##_encode(&m_, o_) == (bytes), #name " encode size");     \
            FUZZ_CHECK(memcmp(o_, p, bytes) == 0, #name " does not round-trip");     \
        } else {                                                                     \
            FUZZ_CHECK(memcmp(&m_, &m0_, sizeof m_) == 0, #name " written on error"); \
        }                                                                            \
    } while (0)

static void check_decoders(const uint8_t *p, size_t n)
{
    static uint8_t out[256];
    struct hal_frame f, f0;
    struct hal_command c, c0;
    struct mcu_config g, g0;
    int err;

    memset(&f0, 0xA5, sizeof f0);
    f = f0;
    err = mcu_frame_decode(p, n, &f);
    if (n != MCU_FRAME_BYTES) {
        FUZZ_CHECK(err == IT2_E_CORRUPT, "FRAME of %zu bytes: %d", n, err);
    }
    if (err == IT2_OK) {
        FUZZ_CHECK(mcu_frame_encode(&f, out) == MCU_FRAME_BYTES, "FRAME encode size");
        FUZZ_CHECK(memcmp(out, p, MCU_FRAME_BYTES) == 0, "FRAME does not round-trip");
    } else {
        FUZZ_CHECK(err == IT2_E_CORRUPT, "FRAME decode: %d", err);
        FUZZ_CHECK(memcmp(&f, &f0, sizeof f) == 0, "FRAME written on error");
    }

    memset(&c0, 0xA5, sizeof c0);
    c = c0;
    err = mcu_command_decode(p, n, &c);
    if (n != MCU_COMMAND_BYTES) {
        FUZZ_CHECK(err == IT2_E_CORRUPT, "COMMAND of %zu bytes: %d", n, err);
    }
    if (err == IT2_OK) {
        FUZZ_CHECK(mcu_command_encode(&c, out) == MCU_COMMAND_BYTES, "COMMAND encode size");
        FUZZ_CHECK(memcmp(out, p, MCU_COMMAND_BYTES) == 0, "COMMAND does not round-trip");
    } else {
        FUZZ_CHECK(err == IT2_E_CORRUPT, "COMMAND decode: %d", err);
        FUZZ_CHECK(memcmp(&c, &c0, sizeof c) == 0, "COMMAND written on error");
    }

    memset(&g0, 0xA5, sizeof g0);
    g = g0;
    err = mcu_config_decode(p, n, &g);
    if (err == IT2_OK) {
        size_t m = mcu_config_encode(&g, out, sizeof out);
        FUZZ_CHECK(m == n, "CONFIG of %zu bytes encodes to %zu", n, m);
        FUZZ_CHECK(memcmp(out, p, n) == 0, "CONFIG does not round-trip");
    } else {
        FUZZ_CHECK(err == IT2_E_CORRUPT || err == IT2_E_INVAL, "CONFIG decode: %d", err);
        FUZZ_CHECK(memcmp(&g, &g0, sizeof g) == 0, "CONFIG written on error");
    }

    CHECK_FIXED(mcu_hello, struct mcu_hello, MCU_HELLO_BYTES, 0);
    CHECK_FIXED(mcu_config_head, struct mcu_config_head, MCU_CONFIG_BYTES, 1);
    CHECK_FIXED(mcu_log_head, struct mcu_log_head, MCU_LOG_BYTES, 1);
    CHECK_FIXED(mcu_bye, struct mcu_bye, MCU_BYE_BYTES, 0);
    CHECK_FIXED(mcu_params_head, struct mcu_params_head, MCU_PARAMS_BYTES, 1);
    CHECK_FIXED(mcu_params_ack, struct mcu_params_ack, MCU_PARAMS_ACK_BYTES, 0);
    CHECK_FIXED(mcu_ready, struct mcu_ready, MCU_READY_BYTES, 0);

    if (n <= MCU_PROTO_RX_MAX) { /* what the receiver hands on */
        struct mcu_params_piece pc, pc0;
        memset(&pc0, 0xA5, sizeof pc0);
        pc = pc0;
        err = mcu_params_decode(p, n, &pc);
        if (err == IT2_OK) {
            FUZZ_CHECK(pc.n >= 1u && pc.n <= MCU_PARAMS_PIECE_MAX && pc.off <= pc.total &&
                           pc.n <= pc.total - pc.off && pc.data == p + MCU_PARAMS_BYTES,
                       "PARAMS piece off %u n %zu of %u accepted", (unsigned)pc.off, pc.n,
                       (unsigned)pc.total);
            FUZZ_CHECK(mcu_params_encode(pc.total, pc.off, pc.data, pc.n, out) == n &&
                           memcmp(out, p, n) == 0,
                       "PARAMS does not round-trip");
        } else {
            FUZZ_CHECK(err == IT2_E_CORRUPT, "PARAMS decode: %d", err);
            FUZZ_CHECK(memcmp(&pc, &pc0, sizeof pc) == 0, "PARAMS written on error");
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct mcu_rx rx;
    size_t n = size < STREAM_MAX ? size : STREAM_MAX;

    mcu_rx_init(&rx);
    for (size_t i = 0; i < n; i++) {
        int r = mcu_rx_push(&rx, data[i]);
        FUZZ_CHECK(r == 0 || r == 1 || r == IT2_E_CORRUPT, "mcu_rx_push: %d", r);
        if (r != 1) {
            continue;
        }
        FUZZ_CHECK(rx.len <= MCU_PROTO_RX_MAX, "frame of %u bytes", (unsigned)rx.len);
        frame_bytes(rx.type, rx.buf, rx.len);
        FUZZ_CHECK(tx_n == rx.len + 8u && i + 1 >= tx_n &&
                       memcmp(tx, data + i + 1 - tx_n, tx_n) == 0,
                   "frame type %u len %u at byte %zu is not the stream's last bytes",
                   (unsigned)rx.type, (unsigned)rx.len, i);
        check_decoders(rx.buf, rx.len);
    }

    /* Resynchronisation: a good frame after the junk is received. */
    {
        uint8_t payload[MCU_PROTO_RX_MAX];
        size_t len = n > 0 ? data[0] % (MCU_PROTO_RX_MAX + 1u) : 0;
        for (size_t i = 0; i < len; i++) {
            payload[i] = i + 1 < n ? data[i + 1] : (uint8_t)i;
        }
        for (int i = 0; i < 110; i++) {
            (void)mcu_rx_push(&rx, 0x00);
        }
        frame_bytes(n > 1 ? data[1] : MCU_MSG_FRAME, payload, len);
        for (size_t i = 0; i < tx_n; i++) {
            int r = mcu_rx_push(&rx, tx[i]);
            FUZZ_CHECK(r == (i + 1 == tx_n ? 1 : 0), "good frame after junk: byte %zu gave %d",
                       i, r);
        }
        FUZZ_CHECK(rx.len == len && memcmp(rx.buf, payload, len) == 0,
                   "good frame after junk received wrong");
    }

    if (n > 1) {
        check_decoders(data + 1, n - 1);
    }
    return 0;
}

/* Seeds: streams of good frames of every type (FRAME, COMMAND, the
 * default CONFIG, HELLO, LOG, BYE), one with a flipped bit, one cut
 * short, one behind junk and a false sync, one too long; and payloads
 * alone (a FRAME's, a COMMAND's, the CONFIG's) behind a type byte. */
static uint8_t seed[STREAM_MAX];
static size_t seed_n;

static void seed_frame(uint8_t type, const uint8_t *p, size_t n)
{
    frame_bytes(type, p, n);
    memcpy(seed + seed_n, tx, tx_n);
    seed_n += tx_n;
}

int LLVMFuzzerInitialize(int *argc, char ***argv);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *dir = getenv("FUZZ_WRITE_SEEDS");
    uint8_t fb[MCU_FRAME_BYTES], cb[MCU_COMMAND_BYTES], gb[128];
    struct hal_frame f;
    struct hal_command c;
    struct mcu_config g;
    size_t gn;

    (void)argc;
    (void)argv;
    if (dir == NULL) {
        return 0;
    }
    memset(&f, 0, sizeof f);
    f.utime = 100000;
    f.seq = 7;
    f.step = 3;
    for (size_t i = 0; i < HAL_BEAMS; i++) {
        f.ranges_m[i] = 0.5f + 0.1f * (float)i;
    }
    f.range_max_m = 2.0f;
    f.goal_dist_m = 4.5f;
    f.goal_angle_rad = -0.7f;
    f.collision = 1;
    mcu_frame_encode(&f, fb);
    memset(&c, 0, sizeof c);
    c.utime = 100000;
    c.seq = 7;
    c.left_mps = 0.2f;
    c.right_mps = 0.25f;
    c.action = 2;
    c.reward = -0.5f;
    mcu_command_encode(&c, cb);
    it2_run_cfg_default(&g.run);
    g.flags = MCU_CFG_LOAD;
    gn = mcu_config_encode(&g, gb, sizeof gb);

    seed_n = 0;
    seed_frame(MCU_MSG_FRAME, fb, sizeof fb);
    seed_frame(MCU_MSG_COMMAND, cb, sizeof cb);
    seed_frame(MCU_MSG_CONFIG, gb, gn);
    fuzz_write_seed(dir, "frame-command-config", seed, seed_n);

    seed_n = 0;
    {
        uint8_t hello[MCU_HELLO_BYTES] = { 2, 0, 0, 0, 100, 0, 0, 0 };
        uint8_t bye[MCU_BYE_BYTES] = { 0 };
        seed_frame(MCU_MSG_HELLO, hello, sizeof hello);
        seed_frame(MCU_MSG_LOG, (const uint8_t *)"\x01\0\0\0bad sensor frame", 20);
        seed_frame(MCU_MSG_BYE, bye, sizeof bye);
    }
    fuzz_write_seed(dir, "hello-log-bye", seed, seed_n);

    seed_n = 0;
    seed_frame(MCU_MSG_FRAME, fb, sizeof fb);
    seed[40] ^= 0x10u;
    seed_frame(MCU_MSG_COMMAND, cb, sizeof cb);
    fuzz_write_seed(dir, "flipped-bit", seed, seed_n);

    seed_n = 0;
    seed[seed_n++] = 0x13;
    seed[seed_n++] = MCU_SYNC0;
    seed[seed_n++] = MCU_SYNC0;
    seed[seed_n++] = 0x77;
    seed_frame(MCU_MSG_FRAME, fb, sizeof fb);
    seed_n -= 5;
    seed_frame(MCU_MSG_COMMAND, cb, sizeof cb);
    fuzz_write_seed(dir, "junk-cut-short", seed, seed_n);

    seed_n = 0;
    seed[seed_n++] = MCU_SYNC0;
    seed[seed_n++] = MCU_SYNC1;
    seed[seed_n++] = MCU_MSG_FRAME;
    seed[seed_n++] = MCU_PROTO_RX_MAX + 1u;
    seed_frame(MCU_MSG_CONFIG, gb, gn);
    fuzz_write_seed(dir, "too-long", seed, seed_n);

    seed[0] = MCU_MSG_FRAME;
    memcpy(seed + 1, fb, sizeof fb);
    fuzz_write_seed(dir, "payload-frame", seed, 1 + sizeof fb);
    seed[0] = MCU_MSG_COMMAND;
    memcpy(seed + 1, cb, sizeof cb);
    fuzz_write_seed(dir, "payload-command", seed, 1 + sizeof cb);
    seed[0] = MCU_MSG_CONFIG;
    memcpy(seed + 1, gb, gn);
    fuzz_write_seed(dir, "payload-config", seed, 1 + gn);
    exit(0);
}
