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

struct hal_host_stats {
    uint32_t frames;        /* new frames delivered */
    uint32_t repeats;       /* repeated frames answered from the cache */
    uint32_t stale;         /* frames older than the last one, ignored */
    uint32_t corrupt;       /* messages that failed to decode, dropped */
};

void hal_host_stats(struct hal_host_stats *out);

#endif /* HAL_HOST_H */
