/* The cost of message authentication (`make bench`'s auth rows,
 * docs/reliability.md, "Security"): hal/host's hal_host_seal on a message
 * of a sensor frame's encoded size, with the run's key (the tag,
 * HMAC-SHA-256 through OpenSSL, and the CRC) and without one (--insecure:
 * the CRC alone). Checking a tag costs one more HMAC, the same as making
 * one; a control step makes or checks five (a frame and a pose signed, a
 * command checked by it2sim; a frame checked and a command signed by
 * it2nav).
 *   bench_tag [--reps R] [--json FILE]
 * Each repetition is the fastest of BENCH_SUBRUNS runs of 2000 messages. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "hal_host.h"

#define T_MSGS 2000
#define T_FRAME_BYTES 133 /* sensor_frame_t's encoded size */

static unsigned char t_msg[T_FRAME_BYTES];

/* ns per message of hal_host_seal under key (NULL: none). */
static double t_seal_ns(const unsigned char *key)
{
    if (hal_host_set_key(key) < 0) {
        fprintf(stderr, "bench_tag: cannot set up HMAC-SHA-256\n");
        exit(1);
    }
    double best = 0.0;
    for (int sub = 0; sub < BENCH_SUBRUNS; sub++) {
        double t0 = bench_now_ns();
        for (int i = 0; i < T_MSGS; i++) {
            t_msg[12] = (unsigned char)i; /* the seq's low byte: a new message each time */
            hal_host_seal(t_msg, T_FRAME_BYTES);
        }
        double ns = (bench_now_ns() - t0) / T_MSGS;
        best = sub == 0 || ns < best ? ns : best;
    }
    bench_sink(t_msg[T_FRAME_BYTES - 1]);
    return best;
}

int main(int argc, char **argv)
{
    const char *json = NULL;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--reps")) {
            bench_set_reps(atoi(argv[i + 1]));
        } else if (!strcmp(argv[i], "--json")) {
            json = argv[i + 1];
        }
    }
    unsigned char key[HAL_HOST_KEY_BYTES];
    for (int i = 0; i < HAL_HOST_KEY_BYTES; i++) {
        key[i] = (unsigned char)(i * 29 + 7);
    }
    for (int i = 0; i < T_FRAME_BYTES; i++) {
        t_msg[i] = (unsigned char)(i * 13);
    }
    FILE *f = json ? fopen(json, "w") : NULL;
    if (json && !f) {
        perror(json);
        return 1;
    }
    bench_json_open(f);
    static double keyed[BENCH_REPS_MAX], plain[BENCH_REPS_MAX];
    int reps = bench_reps();
    for (int r = 0; r < reps; r++) {
        keyed[r] = t_seal_ns(key);
        plain[r] = t_seal_ns(NULL);
    }
    struct bench_stats sk, sp;
    bench_stats_of(keyed, reps, &sk);
    bench_stats_of(plain, reps, &sp);
    char extra[64];
    snprintf(extra, sizeof extra, ", \"bytes\": %d", T_FRAME_BYTES);
    bench_json_row("auth", "seal_tag_and_crc", 0, "ns", &sk, extra);
    bench_json_row("auth", "seal_crc_only", 0, "ns", &sp, extra);
    bench_json_close(); /* closes f */
    printf("message authentication, one %d-byte frame (median [min, max] of %d reps):\n",
           T_FRAME_BYTES, reps);
    printf("  tag (HMAC-SHA-256) and CRC   %7.0f ns [%5.0f, %5.0f]\n", sk.med, sk.min, sk.max);
    printf("  CRC alone (--insecure)       %7.0f ns [%5.0f, %5.0f]\n", sp.med, sp.min, sp.max);
    return 0;
}
