/* The UART protocol between the firmware and the PIL bridge: small
 * binary frames with a CRC, so a byte lost or flipped on the line costs
 * one dropped frame (counted), never a wrong command.
 *
 * The messages, their fields and the framing constants are defined once,
 * in hal/mcu/proto/uart.msg: mcu_uart.h (generated from it into the
 * build's gen/uart/) has the message ids, the structs and the payload
 * codecs, the bridge's Python codec reads the same file. Here: the framing
 * (receiver and sender), and the payloads that need more than their
 * fields' bytes (CONFIG's options, PARAMS' checks).
 */
#ifndef MCU_PROTO_H
#define MCU_PROTO_H

#include <stddef.h>
#include <stdint.h>

#include "hal.h"
#include "app/it2_setup.h"

#include "mcu_uart.h"

/* PARAMS: a piece fits the receive buffer with its head. */
#define MCU_PARAMS_PIECE_MAX MCU_PARAMS_DATA_MAX

struct mcu_config {
    uint8_t flags;              /* MCU_CFG_* */
    struct it2_run_cfg run;     /* the run, as the host's command line has it */
};

/* Receiver state: feed it bytes, it hands back whole checked frames. */
struct mcu_rx {
    uint8_t state;      /* where in the frame the next byte goes */
    uint8_t type;       /* type of the frame being received */
    uint8_t len;        /* its payload length */
    uint8_t pos;        /* payload + crc bytes received so far */
    uint8_t junk;       /* 1 while skipping bytes that start no frame */
    uint8_t buf[MCU_PROTO_RX_MAX + 4]; /* payload, then the crc */
};

/* Forget any partial frame. */
void mcu_rx_init(struct mcu_rx *rx);

/* Take one received byte. Returns 1 when it completes a good frame (then
 * rx->type, rx->len and rx->buf hold it until the next call), 0 while a
 * frame is incomplete, and IT2_E_CORRUPT when a frame was dropped (bad
 * CRC, a length over MCU_PROTO_RX_MAX, or the first of a run of bytes
 * that start no frame: a damaged sync); the receiver then looks for the
 * next sync. */
int mcu_rx_push(struct mcu_rx *rx, uint8_t byte);

/* Where the encoder sends bytes (the UART, or a buffer in tests). */
typedef void (*mcu_putc_fn)(uint8_t byte);

/* Send one frame of n <= MCU_PROTO_MAX_PAYLOAD payload bytes (n is cut
 * to that). */
void mcu_tx_frame(mcu_putc_fn putc, uint8_t type, const uint8_t *payload,
                  size_t n);

/* CONFIG: its flags, then it2_options_wire_size() bytes of the run. The
 * decoder returns IT2_OK, IT2_E_CORRUPT for a payload of another length
 * or IT2_E_INVAL for a field out of its range (out untouched); the
 * encoder the payload's size, 0 when it does not fit cap. */
int mcu_config_decode(const uint8_t *p, size_t n, struct mcu_config *c);
size_t mcu_config_encode(const struct mcu_config *c, uint8_t *out, size_t cap);

/* PARAMS: one piece of a blob, pointing into the payload it came in. */
struct mcu_params_piece {
    uint32_t total;      /* the whole blob's size */
    uint32_t off;        /* where this piece goes */
    const uint8_t *data; /* its bytes */
    size_t n;            /* 1 .. MCU_PARAMS_PIECE_MAX, off + n <= total */
};
/* Decode: IT2_OK, or IT2_E_CORRUPT for a payload of another shape (no
 * bytes, or a piece that ends past total; out untouched). Encode (the
 * bridge's side, for tests): n is cut to MCU_PARAMS_PIECE_MAX; returns
 * the payload's size. */
int mcu_params_decode(const uint8_t *p, size_t n, struct mcu_params_piece *out);
size_t mcu_params_encode(uint32_t total, uint32_t off, const uint8_t *data, size_t n,
                         uint8_t out[MCU_PROTO_RX_MAX]);

/* Little-endian words, for what the HAL reads outside the messages. */
void mcu_put32(uint8_t *p, uint32_t v);
uint32_t mcu_get32(const uint8_t *p);

#endif /* MCU_PROTO_H */
