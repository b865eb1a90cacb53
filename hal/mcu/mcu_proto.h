/* The UART protocol between the firmware and tools/pil-bridge: small
 * binary frames with a CRC, so a byte lost or flipped on the line costs
 * one dropped frame (counted), never a wrong command.
 *
 * Frame on the wire:
 *   0xA5 0x5A      sync
 *   type           enum mcu_msg
 *   len            payload bytes, 0..MCU_PROTO_MAX_PAYLOAD
 *   payload        len bytes, little-endian fields (below)
 *   crc            uint32 LE, CRC-32 (it2_crc32) of type, len and payload
 *
 * Payloads (all little-endian, floats as IEEE-754 binary32 bits):
 *   HELLO   (MCU)    u32 version, u32 rx_max (largest payload it accepts)
 *   PARAMS  (bridge) u32 total, u32 off, then bytes [off, off + n) of a
 *                    parameter blob of total bytes (firmware/params/
 *                    it2_blob.h), 1 <= n <= MCU_PARAMS_PIECE_MAX, before
 *                    CONFIG; each is answered with PARAMS_ACK
 *   PARAMS_ACK (MCU) i32 result (0, or the error that ended the upload),
 *                    u32 bytes taken: where the next piece must start
 *   CONFIG  (bridge) u8 flags (MCU_CFG_*), then the run's settings in
 *                    the wire form of the options table
 *                    (firmware/app/it2_options.h: every field once, in
 *                    table order), which `it2nav config --wire` prints
 *   FRAME   (bridge) i64 utime, i32 seq, i32 episode, i32 step,
 *                    f32 ranges_m[15], f32 range_max_m, f32 goal_dist_m,
 *                    f32 goal_angle_rad, u8 eval, collision, goal_reached,
 *                    timeout, done                          (97 bytes)
 *   COMMAND (MCU)    i64 utime, i32 seq, f32 left_mps, f32 right_mps,
 *                    i32 action, f32 q[5], f32 reward, i32 errors (52 bytes)
 *   LOG     (MCU)    i32 value, then the message's bytes (no terminator)
 *   READY   (MCU)    i32 result, i32 params: the answer to a CONFIG it
 *                    acts on. result 0: the run starts; else it is refused
 *                    (the motors stopped, BYE follows). params: the
 *                    parameters' load result (0 also when none was asked)
 *   BYE     (MCU)    i32 result, then MCU_BYE_WORDS u32 counters
 *                    (struct mcu_bye, in order)
 *
 * tools/pil-bridge implements the same layout; MCU_PROTO_VERSION changes
 * with any change here.
 */
#ifndef MCU_PROTO_H
#define MCU_PROTO_H

#include <stddef.h>
#include <stdint.h>

#include "hal.h"
#include "app/it2_setup.h"

#define MCU_PROTO_VERSION 5u
#define MCU_SYNC0 0xA5u
#define MCU_SYNC1 0x5Au

/* Largest payload either side sends. LOG messages are cut to fit. */
#define MCU_PROTO_MAX_PAYLOAD 120u

/* Largest payload the firmware accepts (its receive buffer): a FRAME. */
#define MCU_PROTO_RX_MAX 100u

#define MCU_FRAME_BYTES 97u
#define MCU_COMMAND_BYTES 52u
#define MCU_HELLO_BYTES 8u
#define MCU_PAIR_BYTES 8u     /* PARAMS_ACK, READY: two 32-bit words */

/* PARAMS: total and off, then the piece, so a piece fits the receive
 * buffer with its head. */
#define MCU_PARAMS_HEAD 8u
#define MCU_PARAMS_PIECE_MAX (MCU_PROTO_RX_MAX - MCU_PARAMS_HEAD)

enum mcu_msg {
    MCU_MSG_HELLO = 0x01,
    MCU_MSG_CONFIG = 0x02,
    MCU_MSG_FRAME = 0x03,
    MCU_MSG_COMMAND = 0x04,
    MCU_MSG_LOG = 0x05,
    MCU_MSG_BYE = 0x06,
    MCU_MSG_PARAMS = 0x07,
    MCU_MSG_PARAMS_ACK = 0x08,
    MCU_MSG_READY = 0x09,
};

/* CONFIG flags: what the image does with its flash. */
#define MCU_CFG_LOAD 0x01u     /* start from the parameters stored in flash
                                  (those just uploaded, if any): a run that
                                  cannot load them is refused */
#define MCU_CFG_SAVE 0x02u     /* store the parameters in flash at the end */

struct mcu_config {
    uint8_t flags;              /* MCU_CFG_* */
    struct it2_run_cfg run;     /* the run, as the host's command line has it */
};

/* What the firmware reports when the run ends, in this order. */
struct mcu_bye {
    uint32_t frames;       /* new frames delivered to the control loop */
    uint32_t repeats;      /* repeated frames answered from the cache */
    uint32_t stale;        /* frames older than the last one, ignored */
    uint32_t corrupt;      /* frames dropped: bad CRC, length or sync */
    uint32_t ignored;      /* well-formed frames of no use in this state */
    uint32_t stack_bytes;  /* stack high-water mark (painted stack) */
    uint32_t updates;      /* learning steps the agent took */
    uint32_t refused;      /* learning steps the model refused */
    uint32_t step_ticks_max; /* longest control step, board clock ticks */
    uint32_t clock_hz;     /* board clock rate of those ticks */
    int32_t params;        /* result of loading/storing parameters, 0 = none */
};
#define MCU_BYE_WORDS 11u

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

/* Payload codecs. Decoders return IT2_OK, or IT2_E_CORRUPT for a payload
 * of the wrong length (out untouched); encoders return the bytes written. */
int mcu_frame_decode(const uint8_t *p, size_t n, struct hal_frame *f);
size_t mcu_frame_encode(const struct hal_frame *f, uint8_t out[MCU_FRAME_BYTES]);
int mcu_command_decode(const uint8_t *p, size_t n, struct hal_command *c);
size_t mcu_command_encode(const struct hal_command *c,
                          uint8_t out[MCU_COMMAND_BYTES]);
/* CONFIG: 1 + it2_options_wire_size() bytes. The decoder also checks
 * every field's range (IT2_E_INVAL; out untouched). */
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

/* Little-endian field access, shared by the codecs and the HAL. */
void mcu_put32(uint8_t *p, uint32_t v);
uint32_t mcu_get32(const uint8_t *p);

#endif /* MCU_PROTO_H */
