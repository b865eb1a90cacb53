/* it2nav hardware abstraction layer: the one boundary between the firmware
 * and the world. The firmware includes nothing else from outside itself.
 *
 * Bound at link time, never by #ifdef in the firmware:
 *   hal/host  LCM to the simulator, in lockstep (host controller)
 *   hal/fake  scripted frames and recorded commands (unit tests)
 *   hal/mcu   UART frames to a bridge, flash storage (Cortex-M4F)
 *
 * Every call returns 0 (IT2_OK) or a negative code from it2_err.h.
 * None is re-entrant; the firmware calls them from one loop.
 */
#ifndef HAL_H
#define HAL_H

#include <stddef.h>
#include <stdint.h>

/* ---- The robot and its world: the one definition ----
 * The firmware reads these here, the simulator (sim/) includes this header,
 * and Python reads this block (tools/common/robot.py), so none keeps a copy.
 * Plain decimal literals, one `#define HAL_<NAME> <value>` per line: C++ and
 * Python take them as doubles, the firmware converts them to float once
 * (it2_config.h). tests/consts checks every consumer against this block. */
#define HAL_BEAMS 15               /* range beams per frame, 0 = rightmost */
#define HAL_BEAMS_PER_SECTOR 5     /* right, front, left sectors of the state */
#define HAL_BEAM_FAN_DEG 180.0     /* beams spread evenly over -90..+90 deg */
#define HAL_RANGE_MAX_M 5.0        /* sensor range D, metres (frames carry it) */
#define HAL_ROBOT_RADIUS_M 0.2     /* the robot is a disc */
#define HAL_WHEEL_BASE_M 0.4       /* differential drive track */
#define HAL_DT_S 0.1               /* control period: one frame per step */
#define HAL_GOAL_RADIUS_M 0.3      /* the goal is reached within this of it */
#define HAL_ACTIONS 5              /* actions; Q values carried by a command */
/* ---- end of the robot block ---- */

/* One control step's observation. */
struct hal_frame {
    int64_t utime;                /* simulated time, microseconds */
    int32_t seq;                  /* frame number; +1 per new frame */
    int32_t episode;              /* episode index, from 0 */
    int32_t step;                 /* step in the episode, 0 at its start */
    float ranges_m[HAL_BEAMS];    /* metres from the robot centre, 0..range_max_m
                                     (it2sim --range-origin surface: from the body) */
    float range_max_m;            /* sensor range D, metres */
    float goal_dist_m;            /* metres from the robot centre to the goal */
    float goal_angle_rad;         /* goal bearing from the heading, (-pi, pi], left + */
    uint8_t eval;                 /* 1: the greedy evaluation after training, 2: a
                                     periodic one; no exploration, no learning */
    uint8_t collision;            /* the last move touched an obstacle (terminal) */
    uint8_t goal_reached;         /* the last move reached the goal (terminal) */
    uint8_t timeout;              /* the episode hit its step limit */
    uint8_t done;                 /* the run is over; answer nothing */
};

/* The answer to one frame. */
struct hal_command {
    int64_t utime;                /* utime of the frame answered */
    int32_t seq;                  /* seq of the frame answered */
    float left_mps;               /* wheel speeds, m/s */
    float right_mps;
    int32_t action;               /* action index 0..HAL_ACTIONS-1, -1 when stopped */
    float q[HAL_ACTIONS];         /* Q of every action at the observed state */
    float reward;                 /* reward of the transition into this frame */
    int32_t errors;               /* learning updates refused so far */
};

/* Bring the binding up (transport, clock, storage). */
int hal_init(void);

/* Release what hal_init took. Stops the motors first. */
void hal_deinit(void);

/* Wait for the next frame, at most timeout_ms milliseconds.
 * A frame repeated by the peer (same seq) is answered by the binding with the
 * command already sent and never returned twice.
 * IT2_E_TIMEOUT: no frame in time (peer lost; the binding has stopped the
 * motors). IT2_E_CORRUPT: a malformed message was dropped and counted; the
 * caller may simply call again. */
int hal_frame_read(struct hal_frame *frame, uint32_t timeout_ms);

/* Send the answer to the frame with cmd->seq. */
int hal_command_write(const struct hal_command *cmd);

/* Safe state: both wheels to zero now, whatever else has failed. */
void hal_motors_stop(void);

/* Monotonic time in microseconds from an arbitrary origin. */
uint64_t hal_time_us(void);

/* Persist n bytes of parameters (a versioned, CRC-checked blob). */
int hal_params_store(const void *blob, size_t n);

/* Load the last stored blob into buf (capacity cap); *n gets its size.
 * IT2_E_NODATA when nothing was stored. The caller checks the blob. */
int hal_params_load(void *buf, size_t cap, size_t *n);

/* The same storage in pieces, so that neither side holds a whole blob
 * (the MCU writes it to flash from the model's own arrays, and checks it
 * where it is stored). The firmware saves and loads through these two
 * (params/it2_blob.h); the whole-blob pair above is what a binding may
 * build them on.
 *
 * hal_params_write: bytes [off, off + n) of a blob of total bytes. The
 * pieces come in order: the one at off 0 starts a store, the one that
 * ends at total commits it. Until then, and for ever if the store is cut
 * short (an error, a reset, a power cut), the blob stored before stays
 * the one loaded. A binding that keeps two copies writes over the older
 * one, but never over the copy read last by hal_params_read (the one the
 * firmware loaded, when the newest was refused). IT2_E_INVAL: a
 * piece out of order or past total; IT2_E_NOMEM: total does not fit;
 * IT2_E_IO: the storage failed (the blob before stays). */
int hal_params_write(size_t total, size_t off, const void *piece, size_t n);

/* hal_params_read: bytes [off, off + n) of stored copy `copy` into piece,
 * its size to *total. Copy 0 is the newest whole copy, 1 the one before
 * it where the binding keeps two (the MCU's flash slots). The read at off
 * 0 picks the copy; the pieces read after it come from that copy.
 * IT2_E_NODATA: no such copy; IT2_E_INVAL: past its end, or another copy
 * than the one picked. The caller checks the blob. */
int hal_params_read(unsigned copy, size_t off, void *piece, size_t n, size_t *total);

/* Log one line: a fixed message and a number (an error code, a count). */
void hal_log(const char *msg, int32_t value);

#endif /* HAL_H */
