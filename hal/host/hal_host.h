/* Host binding of hal.h: LCM to the simulator, in lockstep; parameters in
 * a file; log lines on stderr. Configure before hal_init. */
#ifndef HAL_HOST_H
#define HAL_HOST_H

#include <stdint.h>

/* LCM channels, shared with sim/ and tools/. */
#define HAL_HOST_CH_SENSORS "IT2_SENSORS"
#define HAL_HOST_CH_MOTORS "IT2_MOTORS"

struct hal_host_cfg {
    const char *lcm_url;      /* e.g. "udpm://239.255.76.67:7667?ttl=0"; NULL = LCM's default */
    const char *params_path;  /* file for hal_params_store/load; NULL = none */
    const char *log_prefix;   /* start of every log line, e.g. "it2nav" */
};

/* Keep cfg (its strings must outlive the binding). */
void hal_host_configure(const struct hal_host_cfg *cfg);

/* The file behind hal_params_store/load (NULL: none) and the start of
 * hal_log's lines: hal_host_store.c, shared with hal/inproc, which calls
 * this itself; hal_host_configure calls it for hal/host. */
void hal_host_store_configure(const char *params_path, const char *log_prefix);

/* What the binding did with the messages it heard on IT2_SENSORS. The
 * dropped kinds (corrupt, bad_crc, wrong_run, bad_seq) are reported in
 * one line by hal_deinit when any is not 0; the others are the protocol
 * working (docs/simulator.md, "Drop rules"). */
struct hal_host_stats {
    uint32_t frames;        /* new frames delivered to the firmware */
    uint32_t repeats;       /* repeated frames answered from the cache */
    uint32_t stale;         /* late: older than the last (in bad_seq too), or a call already claimed */
    uint32_t claims;        /* claims sent (one per call for a controller heard) */
    uint32_t corrupt;       /* not a sensor_frame_t: wrong size, does not decode */
    uint32_t bad_crc;       /* decodes, but its crc does not match its bytes */
    uint32_t wrong_run;     /* another run's, or of our run but for another controller */
    uint32_t bad_seq;       /* our run's, but neither the next seq nor a repeat of the last */
};

void hal_host_stats(struct hal_host_stats *out);

/* This controller's own id (motor_command_t.ctl_id): random, never 0. */
int64_t hal_host_ctl_id(void);

/* The run id the binding is locked onto; 0 before it is paired with a run. */
int64_t hal_host_run_id(void);

#endif /* HAL_HOST_H */
