/* Sample UART messages of hal/mcu's protocol (mcu_proto.h), as the
 * firmware's own code puts them on the wire, for tests/mcu/test_proto.py
 * to check it2 mcu bridge against byte for byte.
 *
 * HELLO, PARAMS_ACK, READY, COMMAND, the stop command, LOG and BYE are
 * sent by the binding (hal/mcu/hal_mcu.c) over the fake board's UART;
 * FRAME, PARAMS and CONFIG, which only the bridge sends, are encoded with
 * the codecs (mcu_frame_encode, mcu_params_encode, mcu_config_encode) and
 * mcu_tx_frame into a buffer. One line per message:
 *
 *   NAME HEX field=value ...
 *
 * HEX the whole frame (sync, type, len, payload, CRC); every field of the
 * message (hal/mcu/proto/uart.msg) by its name: integers in decimal,
 * floats in C99 %a hex (exact), arrays and bytes comma-separated. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal.h"
#include "hal_mcu.h"
#include "it2_err.h"
#include "mcu_fake_board.h"
#include "mcu_proto.h"

static uint8_t buf[256];
static size_t buf_n;

static void buf_putc(uint8_t b)
{
    if (buf_n < sizeof buf) {
        buf[buf_n++] = b;
    }
}

/* The first whole frame of bytes[0..n), as hex; returns its length or 0. */
static size_t print_wire(const char *name, const uint8_t *bytes, size_t n)
{
    size_t len;
    if (n < 8 || bytes[0] != MCU_SYNC0 || bytes[1] != MCU_SYNC1 ||
        (len = 4u + bytes[3] + 4u) > n) {
        fprintf(stderr, "proto_vectors: %s: no whole frame in %zu bytes\n", name, n);
        return 0;
    }
    printf("%s ", name);
    for (size_t i = 0; i < len; i++) {
        printf("%02x", bytes[i]);
    }
    return len;
}

static void print_floats(const char *field, const float *v, size_t n)
{
    printf(" %s=", field);
    for (size_t i = 0; i < n; i++) {
        printf("%s%a", i ? "," : "", (double)v[i]);
    }
}

/* What the fake board's UART sent since the last call, as one message
 * after `skip` bytes (the messages before it). */
static int print_sent_after(const char *name, size_t skip)
{
    size_t n;
    const uint8_t *tx = mcu_fake_tx(&n);
    size_t len = n > skip ? print_wire(name, tx + skip, n - skip) : 0u;
    mcu_fake_tx_clear();
    if (len == 0 || len != n - skip) {
        fprintf(stderr, "proto_vectors: %s: the binding sent %zu bytes, not one frame\n", name, n);
        return 1;
    }
    return 0;
}

static int print_sent(const char *name)
{
    return print_sent_after(name, 0u);
}

static void print_bytes(const char *field, const uint8_t *v, size_t n)
{
    printf(" %s=", field);
    for (size_t i = 0; i < n; i++) {
        printf("%s%u", i ? "," : "", (unsigned)v[i]);
    }
}

/* A piece of an upload as the bridge sends it, and the binding's answer
 * to it (after its HELLO): a 1784-byte blob's piece at 92, out of place
 * in a fresh binding, so it is answered "0 taken" and changes nothing. */
static int params(void)
{
    uint8_t piece[MCU_PARAMS_PIECE_MAX], p[MCU_PROTO_RX_MAX];
    struct mcu_config cfg;
    for (size_t i = 0; i < sizeof piece; i++) {
        piece[i] = (uint8_t)(i * 37u + 5u);
    }
    buf_n = 0;
    mcu_tx_frame(buf_putc, MCU_MSG_PARAMS, p,
                 mcu_params_encode(1784u, 92u, piece, sizeof piece, p));
    size_t len = print_wire("PARAMS", buf, buf_n);
    if (len != buf_n) {
        return 1;
    }
    printf(" total=1784 off=92");
    print_bytes("data", piece, sizeof piece);
    printf("\n");

    mcu_fake_tx_clear();
    mcu_fake_rx(buf, buf_n);
    if (hal_mcu_config_read(&cfg, 1u) != IT2_E_TIMEOUT ||
        print_sent_after("PARAMS_ACK", 4u + MCU_HELLO_BYTES + 4u)) {
        return 1;
    }
    printf(" result=0 taken=0\n");

    hal_mcu_ready(IT2_E_CORRUPT, IT2_E_NODATA);
    if (print_sent("READY")) {
        return 1;
    }
    printf(" result=%d params=%d\n", IT2_E_CORRUPT, IT2_E_NODATA);
    return 0;
}

static int hello(void)
{
    struct mcu_config cfg;
    int r = hal_mcu_config_read(&cfg, 1u); /* nobody answers: one HELLO, then the timeout */
    if (r != IT2_E_TIMEOUT) {
        fprintf(stderr, "proto_vectors: HELLO: config read returned %d\n", r);
        return 1;
    }
    if (print_sent("HELLO")) {
        return 1;
    }
    printf(" version=%u rx_max=%u\n", (unsigned)MCU_PROTO_VERSION, (unsigned)MCU_PROTO_RX_MAX);
    return 0;
}

static int frame(const char *name, const struct hal_frame *f)
{
    uint8_t p[MCU_FRAME_BYTES];
    buf_n = 0;
    mcu_tx_frame(buf_putc, MCU_MSG_FRAME, p, mcu_frame_encode(f, p));
    if (print_wire(name, buf, buf_n) != buf_n) {
        return 1;
    }
    printf(" utime=%" PRId64 " seq=%" PRId32 " episode=%" PRId32 " step=%" PRId32,
           f->utime, f->seq, f->episode, f->step);
    print_floats("ranges_m", f->ranges_m, HAL_BEAMS);
    printf(" range_max_m=%a goal_dist_m=%a goal_angle_rad=%a", (double)f->range_max_m,
           (double)f->goal_dist_m, (double)f->goal_angle_rad);
    printf(" eval=%u collision=%u goal_reached=%u timeout=%u done=%u\n", f->eval, f->collision,
           f->goal_reached, f->timeout, f->done);
    return 0;
}

static void print_command(const struct hal_command *c)
{
    printf(" utime=%" PRId64 " seq=%" PRId32 " left_mps=%a right_mps=%a action=%" PRId32,
           c->utime, c->seq, (double)c->left_mps, (double)c->right_mps, c->action);
    print_floats("q", c->q, HAL_ACTIONS);
    printf(" reward=%a errors=%" PRId32 "\n", (double)c->reward, c->errors);
}

static int command(void)
{
    struct hal_command c;
    memset(&c, 0, sizeof c);
    c.utime = 0x123456789abLL;
    c.seq = 70001;
    c.left_mps = 1.25f;
    c.right_mps = -0.3f;
    c.action = 3;
    for (int i = 0; i < HAL_ACTIONS; i++) {
        c.q[i] = -0.5f + 0.37f * (float)i;
    }
    c.q[0] = -0.0f;
    c.q[HAL_ACTIONS - 1] = INFINITY;
    c.reward = -0.3f;
    c.errors = 7;
    hal_command_write(&c);
    if (print_sent("COMMAND")) {
        return 1;
    }
    print_command(&c);

    hal_motors_stop(); /* what it sends: seq -1, action -1, all else 0 */
    memset(&c, 0, sizeof c);
    c.seq = -1;
    c.action = -1;
    if (print_sent("STOP")) {
        return 1;
    }
    print_command(&c);
    return 0;
}

static int bye(void)
{
    const struct mcu_bye b = {
        .result = -3, .frames = 882u, .repeats = 3u, .stale = 1u, .corrupt = 6u, .ignored = 2u,
        .stack_bytes = 760u, .updates = 879u, .refused = 0u, .step_ticks_max = 123456789u,
        .clock_hz = 25000000u, .params = -5,
    };
    hal_mcu_bye(&b);
    if (print_sent("BYE")) {
        return 1;
    }
    printf(" result=%" PRId32 " frames=%" PRIu32 " repeats=%" PRIu32 " stale=%" PRIu32
           " corrupt=%" PRIu32 " ignored=%" PRIu32 " stack_bytes=%" PRIu32
           " updates=%" PRIu32 " refused=%" PRIu32 " step_ticks_max=%" PRIu32
           " clock_hz=%" PRIu32 " params=%" PRId32 "\n",
           b.result, b.frames, b.repeats, b.stale, b.corrupt, b.ignored, b.stack_bytes, b.updates,
           b.refused, b.step_ticks_max, b.clock_hz, b.params);
    return 0;
}

/* A LOG as the binding sends it, and a CONFIG (the default run, both
 * flags) as the bridge does. */
static int log_and_config(void)
{
    static const char text[] = "bad sensor frame";
    struct mcu_config cfg;
    uint8_t p[MCU_PROTO_RX_MAX];
    size_t n;

    hal_log(text, IT2_E_INVAL);
    if (print_sent("LOG")) {
        return 1;
    }
    printf(" value=%d", IT2_E_INVAL);
    print_bytes("text", (const uint8_t *)text, sizeof text - 1u);
    printf("\n");

    memset(&cfg, 0, sizeof cfg);
    cfg.flags = MCU_CFG_LOAD | MCU_CFG_SAVE;
    it2_run_cfg_default(&cfg.run);
    n = mcu_config_encode(&cfg, p, sizeof p);
    buf_n = 0;
    mcu_tx_frame(buf_putc, MCU_MSG_CONFIG, p, n);
    if (n == 0 || print_wire("CONFIG", buf, buf_n) != buf_n) {
        return 1;
    }
    printf(" flags=%u", (unsigned)cfg.flags);
    print_bytes("run", p + MCU_CONFIG_BYTES, n - MCU_CONFIG_BYTES);
    printf("\n");
    return 0;
}

int main(void)
{
    struct hal_frame f;
    int bad = 0;

    mcu_fake_reset();
    hal_init();
    bad |= hello();

    memset(&f, 0, sizeof f); /* a training frame */
    f.utime = 0x123456789LL;
    f.seq = 41;
    f.episode = 2;
    f.step = 17;
    for (int i = 0; i < HAL_BEAMS; i++) {
        f.ranges_m[i] = 0.1f * (float)i + 0.3f;
    }
    f.ranges_m[0] = 1e-45f;  /* subnormal */
    f.ranges_m[HAL_BEAMS - 1] = 5.0f;
    f.range_max_m = 5.0f;
    f.goal_dist_m = 7.25f;
    f.goal_angle_rad = -1.5f;
    f.timeout = 1;
    bad |= frame("FRAME", &f);

    memset(&f, 0, sizeof f); /* every field apart, so none can swap unseen */
    f.utime = -2;
    f.seq = -7;
    f.episode = 100000;
    f.step = 65536;
    for (int i = 0; i < HAL_BEAMS; i++) {
        f.ranges_m[i] = 4.5f - 0.25f * (float)i;
    }
    f.range_max_m = 4.5f;
    f.goal_dist_m = 0.125f;
    f.goal_angle_rad = 3.14159265f;
    f.eval = 1;
    f.collision = 2;
    f.goal_reached = 3;
    f.timeout = 4;
    f.done = 5;
    bad |= frame("FRAME_FIELDS", &f);

    bad |= params();
    bad |= command();
    bad |= log_and_config();
    bad |= bye();
    return bad;
}
