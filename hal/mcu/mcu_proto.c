/* Frames over a byte stream (mcu_proto.h); the payloads' fields are
 * mcu_uart.c's. Pure code: no board, no globals, so the host unit tests
 * run it as the firmware does. */
#include "mcu_proto.h"

#include <string.h>

#include "app/it2_options.h"
#include "common/it2_crc32.h"
#include "it2_err.h"

enum rx_state {
    RX_SYNC0 = 0,
    RX_SYNC1,
    RX_TYPE,
    RX_LEN,
    RX_BODY,
};

void mcu_put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

uint32_t mcu_get32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static uint32_t frame_crc(uint8_t type, uint8_t len, const uint8_t *payload)
{
    uint8_t head[2] = { type, len };
    return it2_crc32(it2_crc32(0u, head, sizeof head), payload, len);
}

void mcu_rx_init(struct mcu_rx *rx)
{
    memset(rx, 0, sizeof *rx);
}

/* A byte that cannot start a frame: the first of a run of them is
 * reported, so a frame whose sync was damaged is counted as dropped. */
static int rx_junk(struct mcu_rx *rx)
{
    int first = !rx->junk;
    rx->junk = 1;
    return first ? IT2_E_CORRUPT : 0;
}

/* A stray 0xA5 inside a dropped frame may be the next frame's sync. */
static int rx_sync0(struct mcu_rx *rx, uint8_t byte)
{
    rx->state = byte == MCU_SYNC0 ? RX_SYNC1 : RX_SYNC0;
    return byte == MCU_SYNC0 ? 0 : rx_junk(rx);
}

static int rx_body(struct mcu_rx *rx, uint8_t byte)
{
    rx->buf[rx->pos++] = byte;
    if (rx->pos < (unsigned)rx->len + 4u) {
        return 0;
    }
    rx->state = RX_SYNC0;
    if (mcu_get32(rx->buf + rx->len) != frame_crc(rx->type, rx->len, rx->buf)) {
        return IT2_E_CORRUPT;
    }
    return 1;
}

int mcu_rx_push(struct mcu_rx *rx, uint8_t byte)
{
    switch (rx->state) {
    case RX_SYNC1:
        if (byte == MCU_SYNC1) {
            rx->state = RX_TYPE;
            rx->junk = 0;
            return 0;
        }
        if (byte == MCU_SYNC0) {
            return rx_junk(rx); /* the 0xA5 before it was not a sync */
        }
        rx->state = RX_SYNC0;
        return rx_junk(rx);
    case RX_TYPE:
        rx->type = byte;
        rx->state = RX_LEN;
        return 0;
    case RX_LEN:
        if (byte > MCU_PROTO_RX_MAX) {
            rx->state = RX_SYNC0;
            return IT2_E_CORRUPT;
        }
        rx->len = byte;
        rx->pos = 0;
        rx->state = RX_BODY;
        return 0;
    case RX_BODY:
        return rx_body(rx, byte);
    default:
        return rx_sync0(rx, byte);
    }
}

void mcu_tx_frame(mcu_putc_fn putc, uint8_t type, const uint8_t *payload,
                  size_t n)
{
    uint8_t len = (uint8_t)(n > MCU_PROTO_MAX_PAYLOAD ? MCU_PROTO_MAX_PAYLOAD : n);
    uint8_t crc[4];

    mcu_put32(crc, frame_crc(type, len, payload));
    putc(MCU_SYNC0);
    putc(MCU_SYNC1);
    putc(type);
    putc(len);
    for (size_t i = 0; i < len; i++) {
        putc(payload[i]);
    }
    for (size_t i = 0; i < sizeof crc; i++) {
        putc(crc[i]);
    }
}

int mcu_config_decode(const uint8_t *p, size_t n, struct mcu_config *c)
{
    struct mcu_config_head head;
    if (mcu_config_head_decode(p, n, &head) < 0) {
        return IT2_E_CORRUPT;
    }
    struct it2_run_cfg run;
    it2_run_cfg_default(&run);
    int err = it2_options_decode(p + MCU_CONFIG_BYTES, n - MCU_CONFIG_BYTES, &run);
    if (err < 0) {
        return err;
    }
    c->flags = head.flags;
    c->run = run;
    return IT2_OK;
}

size_t mcu_config_encode(const struct mcu_config *c, uint8_t *out, size_t cap)
{
    if (cap < MCU_CONFIG_BYTES) {
        return 0u;
    }
    size_t n = it2_options_encode(&c->run, out + MCU_CONFIG_BYTES, cap - MCU_CONFIG_BYTES);
    if (n == 0u) {
        return 0u;
    }
    const struct mcu_config_head head = { c->flags };
    return mcu_config_head_encode(&head, out) + n;
}

int mcu_params_decode(const uint8_t *p, size_t n, struct mcu_params_piece *out)
{
    struct mcu_params_head head;
    if (n <= MCU_PARAMS_BYTES || mcu_params_head_decode(p, n, &head) < 0) {
        return IT2_E_CORRUPT;
    }
    size_t k = n - MCU_PARAMS_BYTES;
    if (head.off > head.total || k > head.total - head.off) {
        return IT2_E_CORRUPT;
    }
    out->total = head.total;
    out->off = head.off;
    out->data = p + MCU_PARAMS_BYTES;
    out->n = k;
    return IT2_OK;
}

size_t mcu_params_encode(uint32_t total, uint32_t off, const uint8_t *data, size_t n,
                         uint8_t out[MCU_PROTO_RX_MAX])
{
    const struct mcu_params_head head = { total, off };
    size_t k = n > MCU_PARAMS_PIECE_MAX ? MCU_PARAMS_PIECE_MAX : n;
    memcpy(out + mcu_params_head_encode(&head, out), data, k);
    return MCU_PARAMS_BYTES + k;
}
