/* The controller side of the lockstep: every sensor frame gets exactly one
 * answer. UDP may drop either message, so the simulator repeats a frame
 * it got no answer to; a repeat is answered here from the cached command
 * and never reaches the firmware, which must not learn twice.
 *
 * The bus may be shared (two runs on one URL, a viewer, a buggy tool), so
 * a message reaches the firmware only when it is a whole sensor_frame_t
 * whose crc matches, of the run this controller is paired with, addressed
 * to this controller, and the next seq. Pairing (docs/simulator.md): the
 * simulator's first frame (seq 0, ctl_id 0) calls for a controller; we
 * claim it and wait, without telling the firmware, until its frames carry
 * our ctl_id. Another controller may win the claim: then we let that run
 * go and wait for the next call, and our firmware has seen nothing.
 *
 * Those checks stop accidents, not a forger who copies ids and computes a
 * CRC; so with the run's key every message also carries a tag (HMAC-SHA-
 * 256, OpenSSL's, truncated to 8 bytes), and a frame without the key's
 * tag is dropped before any of the rules above sees it: a forged call is
 * never claimed, a forged frame never delivered. */
#define _GNU_SOURCE /* getrandom */
#include "hal.h"
#include "hal_host.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>
#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>

#include "common/it2_crc32.h"
#include "it2_err.h"
#include "it2nav_motor_command_t.h"
#include "it2nav_sensor_frame_t.h"

enum host_link {
    HOST_FREE,      /* no run: waiting for a frame that calls for a controller */
    HOST_CLAIMING,  /* host_run claimed; waiting for its frames to name us */
    HOST_PAIRED,    /* host_run's frames carry our ctl_id: they are ours */
};

static struct hal_host_cfg host_cfg = { NULL, NULL, "it2nav", NULL };
static lcm_t *host_lcm;
static lcm_subscription_t *host_sub;
static struct hal_host_stats host_stats;

static int64_t host_ctl_id;          /* ours, random, never 0 */
static enum host_link host_state = HOST_FREE;
static int64_t host_run;             /* the run claimed or paired with; 0 = none */
static int64_t host_let_go;          /* the last run that took another controller */

static struct hal_frame pending;     /* newest frame not yet delivered */
static int pending_valid;
static int32_t last_seq = -1;        /* seq of the last frame delivered */
static uint8_t cached_cmd[256];      /* encoded answer to last_seq */
static int cached_len;

/* HMAC-SHA-256 keyed once: each message re-initialises it with the same
 * key (EVP_MAC_init with no key), a quarter of the cost of a one-shot
 * HMAC() that fetches the algorithm every time. NULL: no key. */
static EVP_MAC *host_mac;
static EVP_MAC_CTX *host_mac_ctx;

void hal_host_configure(const struct hal_host_cfg *cfg)
{
    host_cfg = *cfg;
    if (!host_cfg.log_prefix) {
        host_cfg.log_prefix = "it2nav";
    }
    hal_host_store_configure(host_cfg.params_path, host_cfg.log_prefix);
}

void hal_host_stats(struct hal_host_stats *out)
{
    *out = host_stats;
}

int64_t hal_host_ctl_id(void)
{
    return host_ctl_id;
}

int64_t hal_host_run_id(void)
{
    return host_state == HOST_PAIRED ? host_run : 0;
}

/* From the OS, never from a seed: two controllers on one bus must not share
 * an id, and nothing a run computes may depend on it. */
static int64_t host_random_id(void)
{
    uint64_t v = 0;
    if (getrandom(&v, sizeof v, 0) != (ssize_t)sizeof v) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        v = ((uint64_t)ts.tv_nsec << 32) ^ (uint64_t)ts.tv_sec ^ ((uint64_t)getpid() << 20);
    }
    return v != 0 ? (int64_t)v : 1; /* 0 means "no controller" on the wire */
}

int hal_host_read_key(const char *path, uint8_t key[HAL_HOST_KEY_BYTES], const char *who)
{
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        fprintf(stderr, "error: %s: --key-file: %s: %s\n", who, path, strerror(errno));
        return IT2_E_INVAL;
    }
    struct stat st;
    int r = IT2_E_INVAL;
    uint8_t buf[HAL_HOST_KEY_BYTES + 1];
    ssize_t n;
    if (fstat(fd, &st) != 0) {
        fprintf(stderr, "error: %s: --key-file: %s: %s\n", who, path, strerror(errno));
    } else if (!S_ISREG(st.st_mode)) {
        fprintf(stderr, "error: %s: --key-file: %s: not a regular file\n", who, path);
    } else if (st.st_mode & (S_IRWXG | S_IRWXO)) {
        /* A key others can read authenticates nothing. */
        fprintf(stderr, "error: %s: --key-file: %s: readable by others (mode %03o): "
                "chmod 600 it\n", who, path, (unsigned)(st.st_mode & 0777));
    } else if ((n = read(fd, buf, sizeof buf)) != HAL_HOST_KEY_BYTES) {
        if (n < 0) {
            fprintf(stderr, "error: %s: --key-file: %s: %s\n", who, path, strerror(errno));
        } else {
            fprintf(stderr, "error: %s: --key-file: %s: not a key: %s%ld bytes, not %d\n",
                    who, path, n > HAL_HOST_KEY_BYTES ? "more than " : "",
                    n > HAL_HOST_KEY_BYTES ? (long)HAL_HOST_KEY_BYTES : (long)n,
                    HAL_HOST_KEY_BYTES);
        }
    } else {
        memcpy(key, buf, HAL_HOST_KEY_BYTES);
        r = IT2_OK;
    }
    OPENSSL_cleanse(buf, sizeof buf);
    close(fd);
    return r;
}

int hal_host_set_key(const uint8_t *key)
{
    EVP_MAC_CTX_free(host_mac_ctx);
    EVP_MAC_free(host_mac);
    host_mac_ctx = NULL;
    host_mac = NULL;
    if (!key) {
        return IT2_OK;
    }
    char digest[] = "SHA256";
    OSSL_PARAM params[] = {
        OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0),
        OSSL_PARAM_construct_end(),
    };
    host_mac = EVP_MAC_fetch(NULL, "HMAC", NULL);
    host_mac_ctx = host_mac ? EVP_MAC_CTX_new(host_mac) : NULL;
    if (!host_mac_ctx || !EVP_MAC_init(host_mac_ctx, key, HAL_HOST_KEY_BYTES, params)) {
        EVP_MAC_CTX_free(host_mac_ctx);
        EVP_MAC_free(host_mac);
        host_mac_ctx = NULL;
        host_mac = NULL;
        return IT2_E_IO;
    }
    return IT2_OK;
}

/* The tag of the n-byte message in buf: HMAC-SHA-256 of the n - 12 bytes
 * before its tag field, truncated. */
static int host_tag(const uint8_t *buf, int n, uint8_t tag[HAL_HOST_TAG_BYTES])
{
    uint8_t mac[EVP_MAX_MD_SIZE];
    size_t len = 0;
    if (!EVP_MAC_init(host_mac_ctx, NULL, 0, NULL) ||
        !EVP_MAC_update(host_mac_ctx, buf, (size_t)n - HAL_HOST_TAG_BYTES - 4u) ||
        !EVP_MAC_final(host_mac_ctx, mac, &len, sizeof mac) || len < HAL_HOST_TAG_BYTES) {
        return IT2_E_IO;
    }
    memcpy(tag, mac, HAL_HOST_TAG_BYTES);
    return IT2_OK;
}

/* The tag and the crc are the message's last fields: the tag under our
 * key (all 0 without one), then the CRC-32 of the n - 4 bytes before the
 * crc, written big-endian as LCM writes an int32. */
int hal_host_seal(uint8_t *buf, int n)
{
    if (n < 8 + HAL_HOST_TAG_BYTES + 4) {
        return IT2_E_INVAL;
    }
    uint8_t *tag = buf + n - 4 - HAL_HOST_TAG_BYTES;
    memset(tag, 0, HAL_HOST_TAG_BYTES);
    if (host_mac_ctx && host_tag(buf, n, tag) < 0) {
        return IT2_E_IO;
    }
    uint32_t crc = it2_crc32(0, buf, (size_t)n - 4u);
    buf[n - 4] = (uint8_t)(crc >> 24);
    buf[n - 3] = (uint8_t)(crc >> 16);
    buf[n - 2] = (uint8_t)(crc >> 8);
    buf[n - 1] = (uint8_t)crc;
    return IT2_OK;
}

/* 1 when the n-byte message in buf carries our key's tag (always without
 * a key: --insecure checks none). Compared in constant time. */
static int host_tag_ok(const uint8_t *buf, int n)
{
    uint8_t want[HAL_HOST_TAG_BYTES];
    if (!host_mac_ctx) {
        return 1;
    }
    return host_tag(buf, n, want) == IT2_OK &&
           CRYPTO_memcmp(want, buf + n - 4 - HAL_HOST_TAG_BYTES, sizeof want) == 0;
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

/* Encode m with our ids and its crc into buf; returns its size or < 0. */
static int host_encode(it2nav_motor_command_t *m, uint8_t *buf, int cap)
{
    m->run_id = host_run;
    m->ctl_id = host_ctl_id;
    m->crc = 0;
    int n = it2nav_motor_command_t_encode(buf, 0, cap, m);
    if (n < 4) {
        return IT2_E_NOMEM;
    }
    if (hal_host_seal(buf, n) < 0) {
        return IT2_E_IO;
    }
    return n;
}

/* Ask to drive host_run: the answer to the frame that called for a
 * controller. Not cached, not the firmware's: it moves nothing. */
static void host_claim(const it2nav_sensor_frame_t *call)
{
    it2nav_motor_command_t m;
    memset(&m, 0, sizeof m);
    m.utime = call->utime;
    m.seq = call->seq;
    m.action = -1;
    m.claim = 1;
    uint8_t buf[sizeof cached_cmd];
    int n = host_encode(&m, buf, (int)sizeof buf);
    if (n > 0) {
        lcm_publish(host_lcm, HAL_HOST_CH_MOTORS, buf, (unsigned)n);
        host_stats.claims++;
    }
}

/* Pairing: is m (whole, crc checked) a frame of our run, addressed to us?
 * Claims a run that calls for a controller when we have none; counts
 * what it turns away. */
static int host_ours(const it2nav_sensor_frame_t *m)
{
    if (host_state != HOST_FREE && m->run_id == host_run) {
        if (m->ctl_id == host_ctl_id) {
            host_state = HOST_PAIRED;
            return 1;
        }
        if (m->ctl_id == 0) {
            if (m->seq != 0) {
                host_stats.bad_seq++; /* only the call (seq 0) names no controller */
            } else if (host_state == HOST_CLAIMING) {
                host_claim(m); /* called again: our claim was lost */
            } else {
                host_stats.stale++; /* a call sent before our claim got there */
            }
            return 0;
        }
        if (host_state == HOST_CLAIMING && m->seq > 0) {
            /* The run took another controller's claim and went on with it;
             * ours has seen nothing, so it can wait for the next call. Not
             * at seq 0: a copy of the call naming someone else proves
             * nothing, while the run moves on only with the one it took. */
            host_let_go = host_run;
            host_run = 0;
            host_state = HOST_FREE;
        }
        host_stats.wrong_run++;
        return 0;
    }
    if (host_state == HOST_FREE && m->ctl_id == 0 && m->seq == 0 && !m->done &&
        m->run_id != host_let_go) {
        host_run = m->run_id;
        host_state = HOST_CLAIMING;
        host_claim(m);
        return 0;
    }
    host_stats.wrong_run++;
    return 0;
}

static void on_frame(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    (void)user;
    static int frame_size;
    if (frame_size == 0) {
        it2nav_sensor_frame_t zero;
        memset(&zero, 0, sizeof zero);
        frame_size = it2nav_sensor_frame_t_encoded_size(&zero);
    }
    it2nav_sensor_frame_t m;
    int n = (int)rbuf->data_size;
    /* Exactly the type's size: a padded copy is no frame either. */
    if (n != frame_size || it2nav_sensor_frame_t_decode(rbuf->data, 0, n, &m) != n) {
        if (host_stats.corrupt++ == 0) {
            fprintf(stderr, "%s: %s: dropped a message that does not decode as "
                    "sensor_frame_t (%u bytes); further ones are counted\n",
                    host_cfg.log_prefix, HAL_HOST_CH_SENSORS, (unsigned)rbuf->data_size);
        }
        return;
    }
    if (it2_crc32(0, rbuf->data, (size_t)n - 4u) != (uint32_t)m.crc) {
        host_stats.bad_crc++;
        return;
    }
    /* Before pairing: an unsigned call is never claimed. */
    if (!host_tag_ok(rbuf->data, n)) {
        host_stats.bad_tag++;
        return;
    }
    if (!host_ours(&m)) {
        return;
    }
    if (m.seq == last_seq) {
        host_stats.repeats++;
        if (cached_len > 0) {
            lcm_publish(host_lcm, HAL_HOST_CH_MOTORS, cached_cmd, (unsigned)cached_len);
        }
        return;
    }
    /* The simulator sends seq 0, 1, 2, ... and nothing else: anything but
     * the next one is late, or not the simulator's, and never learned from. */
    if ((int64_t)m.seq != (int64_t)last_seq + 1) {
        host_stats.bad_seq++;
        host_stats.stale += m.seq < last_seq; /* late, most likely: a resend overtaken */
        return;
    }
    hal_from_lcm(&m, &pending);
    pending_valid = 1;
}

int hal_init(void)
{
    if (host_ctl_id == 0) {
        host_ctl_id = host_random_id();
    }
    if (hal_host_set_key(host_cfg.key) < 0) {
        fprintf(stderr, "%s: cannot set up HMAC-SHA-256 (OpenSSL)\n", host_cfg.log_prefix);
        return IT2_E_IO;
    }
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
    const struct hal_host_stats *s = &host_stats;
    if (s->corrupt || s->wrong_run || s->bad_crc || s->bad_tag || s->bad_seq) {
        fprintf(stderr, "%s: dropped sensor frames: %lu undecodable, %lu wrong run id, "
                "%lu bad CRC, %lu unexpected seq, %lu bad tag\n", host_cfg.log_prefix,
                (unsigned long)s->corrupt, (unsigned long)s->wrong_run,
                (unsigned long)s->bad_crc, (unsigned long)s->bad_seq,
                (unsigned long)s->bad_tag);
        fflush(stderr);
    }
    hal_host_set_key(NULL);
}

/* Drops never end the wait early: the deadline is the simulator's, and a
 * bus full of junk must not keep a controller whose simulator is gone
 * waiting forever. */
int hal_frame_read(struct hal_frame *frame, uint32_t timeout_ms)
{
    uint64_t deadline = hal_time_us() + (uint64_t)timeout_ms * 1000u;
    while (!pending_valid) {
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
    int n = host_encode(&m, buf, (int)sizeof buf);
    if (n < 0) {
        return n;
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
