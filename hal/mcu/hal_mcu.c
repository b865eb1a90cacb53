/* The MCU binding of hal.h: frames over the board's UART (mcu_proto.h)
 * in lockstep with the bridge (it2 mcu bridge), parameters in the board's flash
 * slots (mcu_params.h), time from the board clock.
 *
 * As on the host, a frame repeated by the peer (same seq) is answered
 * from the command already sent and never reaches the firmware twice.
 *
 * Before CONFIG the bridge may upload a parameter blob (PARAMS pieces):
 * it goes into a flash slot through the same streamed writer a store
 * uses, and the slot is committed only when the blob's own CRC checks,
 * so a damaged upload never becomes a copy that loads. Once an upload
 * has begun, the load that follows takes that blob or nothing: an older
 * copy in the other slot is not what the bridge asked to run. */
#include "hal.h"
#include "hal_mcu.h"

#include <string.h>

#include "board.h"
#include "common/it2_crc32.h"
#include "it2_err.h"
#include "mcu_params.h"
#include "mcu_proto.h"
#include "mcu_stack.h"
#include "params/it2_blob.h"

#define HELLO_PERIOD_MS 1000u

static struct mcu_rx rx;
static struct mcu_bye stats;
static int32_t last_seq;                      /* seq of the last frame delivered */
static uint8_t cached_cmd[MCU_COMMAND_BYTES]; /* encoded answer to last_seq */
static uint8_t cached_valid;
static uint64_t frame_ticks;                  /* when the last frame was delivered */
/* The stop command as it goes on the line, encoded once by hal_init:
 * the same bytes every time, so sending them builds nothing on the
 * stack and reads nothing that changes. The watchdog's NMI sends them
 * (hal_motors_stop) from wherever the core is stuck, on what is left of
 * the stack. */
static uint8_t stop_line[4u + MCU_COMMAND_BYTES + 4u]; /* head, payload, CRC */
static uint8_t stop_n;

/* The upload since hal_init: begun (a piece at off 0 came), the blob's
 * size, the bytes taken, the CRC of those before its trailer, the
 * trailer, and the error that ended it (0: none). */
static struct {
    uint8_t begun;
    uint8_t trailer[IT2_BLOB_TRAILER];
    int32_t err;
    uint32_t total, off, crc;
} up;

static uint64_t ms_to_ticks(uint32_t ms)
{
    return (uint64_t)ms * (board_clock_hz() / 1000u);
}

/* mcu_tx_frame's bytes of one COMMAND: exactly sizeof stop_line. */
static void stop_put(uint8_t byte)
{
    stop_line[stop_n++] = byte;
}

/* A command that answers no frame (seq -1): the bridge forwards it so
 * viewers and logs see the robot told to stand still. Out of line: its
 * frame is gone before the first control step. */
static __attribute__((noinline)) void stop_encode(void)
{
    struct hal_command stop;
    uint8_t buf[MCU_COMMAND_BYTES];

    memset(&stop, 0, sizeof stop);
    stop.seq = -1;
    stop.action = -1;
    mcu_command_encode(&stop, buf);
    stop_n = 0u;
    mcu_tx_frame(stop_put, MCU_MSG_COMMAND, buf, sizeof buf);
}

int hal_init(void)
{
    stop_encode();
    board_init();
    mcu_params_init();
    mcu_rx_init(&rx);
    memset(&stats, 0, sizeof stats);
    last_seq = -1;
    cached_valid = 0;
    memset(&up, 0, sizeof up);
    return IT2_OK;
}

void hal_deinit(void)
{
    hal_motors_stop();
}

uint64_t hal_time_us(void)
{
    uint64_t t = board_clock_ticks();
    uint32_t hz = board_clock_hz();
    return t / hz * 1000000u + t % hz * 1000000u / hz;
}

/* Next whole message into rx: 1, IT2_E_CORRUPT for a dropped one, or
 * IT2_E_TIMEOUT once the clock passes deadline (ticks). Waiting is not
 * hanging: the watchdog is kicked all along. */
static int rx_wait(uint64_t deadline)
{
    for (;;) {
        board_watchdog_kick();
        int c = board_uart_getc();
        if (c >= 0) {
            int r = mcu_rx_push(&rx, (uint8_t)c);
            if (r < 0) {
                stats.corrupt++;
            }
            if (r != 0) {
                return r;
            }
        } else if (board_clock_ticks() >= deadline) {
            return IT2_E_TIMEOUT;
        }
    }
}

/* 1 when frame (decoded from rx) is new and goes to the firmware. */
static int frame_is_new(const struct hal_frame *frame)
{
    if (frame->seq == last_seq) {
        stats.repeats++;
        if (cached_valid) {
            mcu_tx_frame(board_uart_putc, MCU_MSG_COMMAND, cached_cmd,
                         sizeof cached_cmd);
        }
        return 0;
    }
    if (frame->seq < last_seq && !frame->done) {
        stats.stale++;
        return 0;
    }
    return 1;
}

int hal_frame_read(struct hal_frame *frame, uint32_t timeout_ms)
{
    uint64_t deadline = board_clock_ticks() + ms_to_ticks(timeout_ms);
    for (;;) {
        int r = rx_wait(deadline);
        if (r == IT2_E_TIMEOUT) {
            hal_motors_stop();
        }
        if (r < 0) {
            return r;
        }
        if (rx.type != MCU_MSG_FRAME) {
            stats.ignored++;
            continue;
        }
        if (mcu_frame_decode(rx.buf, rx.len, frame) < 0) {
            stats.corrupt++;
            return IT2_E_CORRUPT;
        }
        if (frame_is_new(frame)) {
            last_seq = frame->seq;
            cached_valid = 0;
            stats.frames++;
            frame_ticks = board_clock_ticks();
            return IT2_OK;
        }
    }
}

static void send_command(const struct hal_command *cmd, uint8_t out[MCU_COMMAND_BYTES])
{
    mcu_command_encode(cmd, out);
    mcu_tx_frame(board_uart_putc, MCU_MSG_COMMAND, out, MCU_COMMAND_BYTES);
}

int hal_command_write(const struct hal_command *cmd)
{
    uint32_t ticks = (uint32_t)(board_clock_ticks() - frame_ticks);
    if (cmd->seq == last_seq && ticks > stats.step_ticks_max) {
        stats.step_ticks_max = ticks;
    }
    send_command(cmd, cached_cmd);
    cached_valid = cmd->seq == last_seq;
    return IT2_OK;
}

/* The stop encoded by hal_init (nothing before it). One copy, for the
 * images' flash. */
__attribute__((noinline)) void hal_motors_stop(void)
{
    for (size_t i = 0; i < stop_n; i++) {
        board_uart_putc(stop_line[i]);
    }
}

int hal_params_store(const void *blob, size_t n)
{
    return mcu_params_store(blob, n);
}

int hal_params_load(void *buf, size_t cap, size_t *n)
{
    return mcu_params_load(buf, cap, n);
}

int hal_params_write(size_t total, size_t off, const void *piece, size_t n)
{
    return mcu_params_write(total, off, piece, n);
}

int hal_params_read(unsigned copy, size_t off, void *piece, size_t n, size_t *total)
{
    if (up.begun) {
        if (up.err < 0) {
            return up.err;
        }
        if (up.off != up.total || copy > 0u) {
            return IT2_E_NODATA; /* not whole, or not the one uploaded */
        }
    }
    return mcu_params_read(copy, off, piece, n, total);
}

void hal_log(const char *msg, int32_t value)
{
    const struct mcu_log_head head = { value };
    uint8_t p[MCU_LOG_BYTES + MCU_LOG_TEXT_MAX];
    size_t n = mcu_log_head_encode(&head, p);

    for (size_t i = 0; msg[i] != '\0' && n < sizeof p; i++) {
        p[n++] = (uint8_t)msg[i];
    }
    mcu_tx_frame(board_uart_putc, MCU_MSG_LOG, p, n);
}

void hal_mcu_ready(int32_t result, int32_t params)
{
    const struct mcu_ready m = { result, params };
    uint8_t p[MCU_READY_BYTES];
    mcu_tx_frame(board_uart_putc, MCU_MSG_READY, p, mcu_ready_encode(&m, p));
}

/* A piece at the offset expected: its bytes before the trailer go into
 * the CRC, the trailer's are kept; the last piece is written (and the
 * slot committed) only if the CRC matches the trailer. */
static int32_t upload_piece(const struct mcu_params_piece *pc)
{
    uint32_t body = up.total - IT2_BLOB_TRAILER; /* what the blob's CRC covers */
    uint32_t end = pc->off + (uint32_t)pc->n;
    size_t k = pc->off >= body ? 0u : end <= body ? pc->n : body - pc->off;

    up.crc = it2_crc32(up.crc, pc->data, k);
    for (size_t i = k; i < pc->n; i++) {
        up.trailer[pc->off + i - body] = pc->data[i];
    }
    if (end == up.total && mcu_get32(up.trailer) != up.crc) {
        return IT2_E_CORRUPT; /* the slot stays uncommitted: no copy of it loads */
    }
    int err = mcu_params_write(up.total, pc->off, pc->data, pc->n);
    if (err == IT2_OK) {
        up.off = end;
    }
    return err;
}

/* The PARAMS in rx. A piece at off 0 begins an upload; one elsewhere
 * than expected (a repeat whose answer was lost, or one after the upload
 * ended) changes nothing: the answer says where to go on from. */
static void take_params(void)
{
    struct mcu_params_piece pc;
    if (mcu_params_decode(rx.buf, rx.len, &pc) < 0) {
        stats.corrupt++;
        return; /* unanswered: the bridge sends it again */
    }
    if (pc.off == 0u) {
        memset(&up, 0, sizeof up);
        up.begun = 1u;
        up.total = pc.total;
        if (pc.total < IT2_BLOB_SIZE(0u)) {
            up.err = IT2_E_CORRUPT;
        }
    }
    if (up.begun && up.err == IT2_OK && pc.off == up.off && pc.total == up.total) {
        up.err = upload_piece(&pc);
    }
    const struct mcu_params_ack ack = { up.err, up.off };
    uint8_t p[MCU_PARAMS_ACK_BYTES];
    mcu_tx_frame(board_uart_putc, MCU_MSG_PARAMS_ACK, p, mcu_params_ack_encode(&ack, p));
}

/* The CONFIG in rx, checked: IT2_OK, IT2_E_INVAL (a field out of its
 * range) or IT2_E_CORRUPT (another length: counted). */
static int take_config(struct mcu_config *cfg)
{
    int err = mcu_config_decode(rx.buf, rx.len, cfg);
    if (err == IT2_E_CORRUPT) {
        stats.corrupt++;
    }
    return err;
}

int hal_mcu_config_read(struct mcu_config *cfg, uint32_t timeout_ms)
{
    uint64_t end = timeout_ms ? board_clock_ticks() + ms_to_ticks(timeout_ms)
                              : UINT64_MAX;
    for (;;) {
        static const struct mcu_hello hello = { MCU_PROTO_VERSION, MCU_PROTO_RX_MAX };
        uint64_t next = board_clock_ticks() + ms_to_ticks(HELLO_PERIOD_MS);
        uint8_t p[MCU_HELLO_BYTES];
        int r;

        mcu_tx_frame(board_uart_putc, MCU_MSG_HELLO, p, mcu_hello_encode(&hello, p));
        while ((r = rx_wait(next < end ? next : end)) != IT2_E_TIMEOUT) {
            if (r == 1 && rx.type == MCU_MSG_CONFIG) {
                r = take_config(cfg);
                if (r != IT2_E_CORRUPT) {
                    return r;
                }
            } else if (r == 1 && rx.type == MCU_MSG_PARAMS) {
                take_params();
            } else if (r == 1) {
                stats.ignored++;
            }
        }
        if (board_clock_ticks() >= end) {
            return IT2_E_TIMEOUT;
        }
    }
}

void hal_mcu_stats(struct mcu_bye *bye)
{
    bye->frames = stats.frames;
    bye->repeats = stats.repeats;
    bye->stale = stats.stale;
    bye->corrupt = stats.corrupt;
    bye->ignored = stats.ignored;
    bye->stack_bytes = (uint32_t)mcu_stack_used();
    bye->step_ticks_max = stats.step_ticks_max;
    bye->clock_hz = board_clock_hz();
}

void hal_mcu_bye(const struct mcu_bye *bye)
{
    uint8_t p[MCU_BYE_BYTES];
    mcu_tx_frame(board_uart_putc, MCU_MSG_BYE, p, mcu_bye_encode(bye, p));
}
