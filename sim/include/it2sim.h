/* it2sim as a library: the simulator of docs/simulator.md without its LCM
 * link, for a controller or a learner in the same process.
 *
 * One handle is one map, one robot and its noise streams. It serves two
 * ways of driving, which a handle does not mix:
 *
 *   the run       it2sim's own schedule (--episodes training episodes,
 *                 --eval-every probes, the greedy run, the done frame),
 *                 answered frame by frame by a controller: hal/inproc binds
 *                 the firmware to it, and the it2sim program to LCM;
 *   the episode   reset and step at the caller's pace (Gymnasium's API):
 *                 hal/env builds the learning environment on it.
 *
 * Frames are hal.h's struct hal_frame, byte for byte what it2sim sends
 * over LCM for the same options and seed. Not thread-safe; handles are
 * independent of each other. Every call returns 0 or -1 (misuse: a step
 * after the end, a null handle). */
#ifndef IT2SIM_H
#define IT2SIM_H

#include <stddef.h>
#include <stdint.h>

#include "hal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct it2sim_handle it2sim_handle;

/* Where the robot is at a frame: robot_pose_t's fields. */
struct it2sim_pose {
    int64_t utime;       /* the frame's */
    int32_t seq;
    int32_t episode;
    int32_t step;
    float x_m;           /* world frame, metres */
    float y_m;
    float theta_rad;     /* heading, CCW from +x, (-pi, pi] */
    float v_mps;         /* the move into this frame; 0 at step 0 */
    float omega_radps;
};

/* An episode's start or end: episode_event_t's fields and kinds. */
#define IT2SIM_EVENT_START 0
#define IT2SIM_EVENT_GOAL 1
#define IT2SIM_EVENT_COLLISION 2
#define IT2SIM_EVENT_TIMEOUT 3
#define IT2SIM_EVENT_ABORTED 4

struct it2sim_event {
    int64_t utime;
    int32_t seq;         /* event number in the run, from 0 */
    int8_t kind;         /* IT2SIM_EVENT_* */
    int8_t eval;         /* the frames' eval of the episode */
    int32_t episode;
    int32_t steps;       /* 0 at the start */
    float reward;        /* the controller's rewards summed; 0 at the start */
    float sim_time_s;
};

/* Called for every event of a run, before the frame after it is served. */
typedef void (*it2sim_event_fn)(const struct it2sim_event *event, void *user);

/* A new handle from it2sim's own options, as on its command line but
 * without the program's name: {"--map", "maps/default.json", "--noise",
 * "0.05", ...} (`it2sim --help`). The modes (--check, --print-config,
 * --list-options, --help) are refused. NULL on a bad option or map, with
 * the one line it2sim would print in err (cap bytes, NUL-terminated). */
it2sim_handle *it2sim_create(int argc, const char *const argv[], char *err, size_t cap);

void it2sim_destroy(it2sim_handle *sim);

/* The resolved settings, as `it2sim --print-config` prints them (one line
 * of JSON); valid until the handle is destroyed. */
const char *it2sim_config_json(const it2sim_handle *sim);

/* ---- The run ---- */

/* Receive every event of the run (NULL: none). Before the first frame. */
void it2sim_run_events(it2sim_handle *sim, it2sim_event_fn fn, void *user);

/* The frame awaiting an answer; the first call starts the run. The last
 * frame has done = 1 and takes no answer. */
int it2sim_run_frame(it2sim_handle *sim, struct hal_frame *frame, struct it2sim_pose *pose);

/* Answer the frame awaiting one (cmd->seq must be its seq). Wheel speeds
 * that are not finite or beyond 10 m/s are taken as a stop and a reward
 * that is not finite as 0, each counted, as it2sim does. */
int it2sim_run_answer(it2sim_handle *sim, const struct hal_command *cmd);

/* The controller fell silent: the episode under way ends "aborted", and
 * the done frame is next. */
int it2sim_run_abort(it2sim_handle *sim);

/* Write the run's record (it2sim --out's JSON) to path, or with path NULL
 * to the --out the handle was created with (nothing, and 0, without one);
 * -1 with errno set when it cannot be written. A run not over is written
 * as incomplete. */
int it2sim_run_write(const it2sim_handle *sim, const char *path);

/* ---- The episode ---- */

/* A new episode from the map's start: the noise, dropout and actuator
 * streams start afresh from seed, as a run with --seed seed starts them.
 * frame gets its first frame (step 0). */
int it2sim_reset(it2sim_handle *sim, uint64_t seed, struct hal_frame *frame);

/* Hold the wheel speeds (m/s, finite, |v| <= 10) for one control period.
 * frame gets the next frame; its collision, goal_reached or timeout
 * (--max-steps) ends the episode, and -1 answers a step after that. */
int it2sim_step(it2sim_handle *sim, float left_mps, float right_mps, struct hal_frame *frame);

/* The pose at the episode's newest frame. */
int it2sim_get_pose(const it2sim_handle *sim, struct it2sim_pose *pose);

#ifdef __cplusplus
}
#endif

#endif /* IT2SIM_H */
