/* The controller side of the lockstep: every sensor frame gets exactly one
 * answer. UDP may drop either message, so the simulator repeats a frame
 * it got no answer to; a repeat is answered here from the cached command
 * and never reaches the firmware, which must not learn twice. */
#define _POSIX_C_SOURCE 200809L
#include "hal.h"
#include "hal_host.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "it2_err.h"
#include "it2nav_motor_command_t.h"
#include "it2nav_sensor_frame_t.h"

static struct hal_host_cfg host_cfg = { NULL, NULL, "it2nav" };
static lcm_t *host_lcm;
static lcm_subscription_t *host_sub;
static struct hal_host_stats host_stats;

static struct hal_frame pending;     /* newest frame not yet delivered */
static int pending_valid;
static int pending_corrupt;          /* a message was dropped since the last read */
static int32_t last_seq = -1;        /* seq of the last frame delivered */
static uint8_t cached_cmd[256];      /* encoded answer to last_seq */
static int cached_len;

void hal_host_configure(const struct hal_host_cfg *cfg)
{
    host_cfg = *cfg;
    if (!host_cfg.log_prefix) {
        host_cfg.log_prefix = "it2nav";
    }
}

void hal_host_stats(struct hal_host_stats *out)
{
    *out = host_stats;
}

void hal_log(const char *msg, int32_t value)
{
    fprintf(stderr, "%s: %s (%ld)\n", host_cfg.log_prefix, msg, (long)value);
    fflush(stderr);
}

uint64_t hal_time_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static void hal_from_lcm(const it2nav_sensor_frame_t *m, struct hal_frame *f)
{
    f->utime = m->utime;
    f->seq = m->seq;
    f->episode = m->episode;
    f->step = m->step;
    memcpy(f->ranges_m, m->ranges_m, sizeof f->ranges_m);
    f->range_max_m = m->range_max_m;
    f->goal_dist_m = m->goal_dist_m;
    f->goal_angle_rad = m->goal_angle_rad;
    f->eval = (uint8_t)m->eval;
    f->collision = (uint8_t)m->collision;
    f->goal_reached = (uint8_t)m->goal_reached;
    f->timeout = (uint8_t)m->timeout;
    f->done = (uint8_t)m->done;
}

static void on_frame(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    (void)user;
    it2nav_sensor_frame_t m;
    if (it2nav_sensor_frame_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m) < 0) {
        if (host_stats.corrupt++ == 0) {
            fprintf(stderr, "%s: %s: dropped a message that does not decode as "
                    "sensor_frame_t (%u bytes); further ones are counted\n",
                    host_cfg.log_prefix, HAL_HOST_CH_SENSORS, (unsigned)rbuf->data_size);
        }
        pending_corrupt = 1;
        return;
    }
    if (m.seq == last_seq) {
        host_stats.repeats++;
        if (cached_len > 0) {
            lcm_publish(host_lcm, HAL_HOST_CH_MOTORS, cached_cmd, (unsigned)cached_len);
        }
        return;
    }
    if (m.seq < last_seq && !m.done) {
        host_stats.stale++;
        return;
    }
    hal_from_lcm(&m, &pending);
    pending_valid = 1;
}

int hal_init(void)
{
    host_lcm = lcm_create(host_cfg.lcm_url);
    if (!host_lcm) {
        fprintf(stderr, "%s: cannot open LCM at %s (no multicast route? run `make lcm-net`)\n",
                host_cfg.log_prefix, host_cfg.lcm_url ? host_cfg.lcm_url : "the default URL");
        return IT2_E_IO;
    }
    host_sub = lcm_subscribe(host_lcm, HAL_HOST_CH_SENSORS, on_frame, NULL);
    return host_sub ? IT2_OK : IT2_E_IO;
}

void hal_deinit(void)
{
    if (host_lcm) {
        hal_motors_stop();
        lcm_destroy(host_lcm);
        host_lcm = NULL;
    }
}

int hal_frame_read(struct hal_frame *frame, uint32_t timeout_ms)
{
    uint64_t deadline = hal_time_us() + (uint64_t)timeout_ms * 1000u;
    while (!pending_valid) {
        if (pending_corrupt) {
            pending_corrupt = 0;
            return IT2_E_CORRUPT;
        }
        uint64_t now = hal_time_us();
        if (now >= deadline) {
            hal_motors_stop();
            return IT2_E_TIMEOUT;
        }
        int ms = (int)((deadline - now + 999u) / 1000u);
        if (lcm_handle_timeout(host_lcm, ms) < 0) {
            hal_motors_stop();
            return IT2_E_IO;
        }
    }
    *frame = pending;
    pending_valid = 0;
    last_seq = frame->seq;
    cached_len = 0;
    host_stats.frames++;
    return IT2_OK;
}

static int hal_publish_command(const struct hal_command *cmd, int cache)
{
    it2nav_motor_command_t m;
    memset(&m, 0, sizeof m);
    m.utime = cmd->utime;
    m.seq = cmd->seq;
    m.left_mps = cmd->left_mps;
    m.right_mps = cmd->right_mps;
    m.action = cmd->action;
    memcpy(m.q, cmd->q, sizeof m.q);
    m.reward = cmd->reward;
    m.errors = cmd->errors;
    uint8_t buf[sizeof cached_cmd];
    int n = it2nav_motor_command_t_encode(buf, 0, (int)sizeof buf, &m);
    if (n < 0) {
        return IT2_E_NOMEM;
    }
    if (cache) {
        memcpy(cached_cmd, buf, (size_t)n);
        cached_len = n;
    }
    return lcm_publish(host_lcm, HAL_HOST_CH_MOTORS, buf, (unsigned)n) < 0 ? IT2_E_IO : IT2_OK;
}

int hal_command_write(const struct hal_command *cmd)
{
    return hal_publish_command(cmd, 1);
}

/* Answers no frame (seq -1): the simulator ignores it, viewers and logs
 * see the robot told to stand still. */
void hal_motors_stop(void)
{
    if (host_lcm) {
        struct hal_command stop;
        memset(&stop, 0, sizeof stop);
        stop.seq = -1;
        stop.action = -1;
        hal_publish_command(&stop, 0);
    }
}

/* Write to a temporary file and rename, so a crash leaves the old blob. */
int hal_params_store(const void *blob, size_t n)
{
    if (!host_cfg.params_path) {
        return IT2_E_INVAL;
    }
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", host_cfg.params_path) >= (int)sizeof tmp) {
        return IT2_E_INVAL;
    }
    FILE *fp = fopen(tmp, "wb");
    if (!fp) {
        fprintf(stderr, "%s: %s: %s\n", host_cfg.log_prefix, tmp, strerror(errno));
        return IT2_E_IO;
    }
    int ok = fwrite(blob, 1, n, fp) == n;
    ok = (fclose(fp) == 0) && ok;
    if (!ok || rename(tmp, host_cfg.params_path) != 0) {
        fprintf(stderr, "%s: %s: cannot write parameters\n", host_cfg.log_prefix,
                host_cfg.params_path);
        remove(tmp);
        return IT2_E_IO;
    }
    return IT2_OK;
}

int hal_params_load(void *buf, size_t cap, size_t *n)
{
    if (!host_cfg.params_path) {
        return IT2_E_NODATA;
    }
    FILE *fp = fopen(host_cfg.params_path, "rb");
    if (!fp) {
        return errno == ENOENT ? IT2_E_NODATA : IT2_E_IO;
    }
    size_t got = fread(buf, 1, cap, fp);
    int more = fgetc(fp) != EOF;
    fclose(fp);
    if (more) {
        return IT2_E_CORRUPT; /* longer than any blob of this build */
    }
    *n = got;
    return IT2_OK;
}
