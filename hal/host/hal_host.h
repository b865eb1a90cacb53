/* Host binding of hal.h: LCM to the simulator, in lockstep; parameters in
 * a file; log lines on stderr. Configure before hal_init. */
#ifndef HAL_HOST_H
#define HAL_HOST_H

#include <stdint.h>

/* LCM channels, shared with sim/ and tools/. */
#define HAL_HOST_CH_SENSORS "IT2_SENSORS"
#define HAL_HOST_CH_MOTORS "IT2_MOTORS"

/* The run's key and every message's tag (hal/lcmtypes/sensor_frame_t.lcm):
 * the first HAL_HOST_TAG_BYTES of HMAC-SHA-256(key, data[0 : n - 12]) in
 * data[n - 12 : n - 4], then the CRC-32 of data[0 : n - 4]. */
#define HAL_HOST_KEY_BYTES 32
#define HAL_HOST_TAG_BYTES 8

struct hal_host_cfg {
    const char *lcm_url;      /* e.g. "udpm://239.255.76.67:7667?ttl=0"; NULL = LCM's default */
    const char *params_path;  /* file for hal_params_store/load; NULL = none */
    const char *log_prefix;   /* start of every log line, e.g. "it2nav" */
    /* The run's key (HAL_HOST_KEY_BYTES, copied by hal_init), or NULL:
     * unauthenticated (--insecure): all-0 tags sent, none checked. */
    const uint8_t *key;
};

/* Keep cfg (its strings must outlive the binding). */
void hal_host_configure(const struct hal_host_cfg *cfg);

/* Read the key file at path into key: refused, with one line on stderr
 * starting with who, when it cannot be opened, when group or others may
 * read or write it, or when it is not exactly HAL_HOST_KEY_BYTES long.
 * Returns IT2_OK or IT2_E_INVAL. Nothing is unlinked: the file is the
 * caller's (tools/experiment removes it after the run). */
int hal_host_read_key(const char *path, uint8_t key[HAL_HOST_KEY_BYTES], const char *who);

/* Sign with key from now on (NULL: all-0 tags, none checked): what
 * hal_init does with cfg.key. Returns IT2_OK, or IT2_E_IO when the HMAC
 * cannot be set up. */
int hal_host_set_key(const uint8_t *key);

/* The last 12 bytes of buf, an encoded message of n bytes: its tag under
 * the key set (all 0 without one), then its CRC, as every message the
 * binding sends. Returns IT2_OK or IT2_E_IO. For the cross tests
 * (tests/consts/tag_probe.c) and the bench. */
int hal_host_seal(uint8_t *buf, int n);

/* The file behind hal_params_store/load (NULL: none) and the start of
 * hal_log's lines: hal_host_store.c, shared with hal/inproc, which calls
 * this itself; hal_host_configure calls it for hal/host. */
void hal_host_store_configure(const char *params_path, const char *log_prefix);

/* What the binding did with the messages it heard on IT2_SENSORS. The
 * dropped kinds (corrupt, bad_crc, bad_tag, wrong_run, bad_seq) are reported in
 * one line by hal_deinit when any is not 0; the others are the protocol
 * working (docs/simulator.md, "Drop rules"). */
struct hal_host_stats {
    uint32_t frames;        /* new frames delivered to the firmware */
    uint32_t repeats;       /* repeated frames answered from the cache */
    uint32_t stale;         /* late: older than the last (in bad_seq too), or a call already claimed */
    uint32_t claims;        /* claims sent (one per call for a controller heard) */
    uint32_t corrupt;       /* not a sensor_frame_t: wrong size, does not decode */
    uint32_t bad_crc;       /* decodes, but its crc does not match its bytes */
    uint32_t bad_tag;       /* crc right, but its tag is not the key's (keyed runs only) */
    uint32_t wrong_run;     /* another run's, or of our run but for another controller */
    uint32_t bad_seq;       /* our run's, but neither the next seq nor a repeat of the last */
};

void hal_host_stats(struct hal_host_stats *out);

/* This controller's own id (motor_command_t.ctl_id): random, never 0. */
int64_t hal_host_ctl_id(void);

/* The run id the binding is locked onto; 0 before it is paired with a run. */
int64_t hal_host_run_id(void);

#endif /* HAL_HOST_H */
