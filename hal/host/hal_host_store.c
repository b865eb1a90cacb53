/* The parts of hal.h every host binding shares (hal/host over LCM,
 * hal/inproc in one process): parameters in a file, log lines on stderr,
 * the monotonic clock. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hal.h"
#include "hal_host.h"
#include "it2_err.h"

static const char *store_path;
static const char *store_prefix = "it2nav";

void hal_host_store_configure(const char *params_path, const char *log_prefix)
{
    store_path = params_path;
    store_prefix = log_prefix ? log_prefix : "it2nav";
}

void hal_log(const char *msg, int32_t value)
{
    fprintf(stderr, "%s: %s (%ld)\n", store_prefix, msg, (long)value);
    fflush(stderr);
}

uint64_t hal_time_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

/* Write to a temporary file and rename, so a crash leaves the old blob. */
int hal_params_store(const void *blob, size_t n)
{
    if (!store_path) {
        return IT2_E_INVAL;
    }
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", store_path) >= (int)sizeof tmp) {
        return IT2_E_INVAL;
    }
    FILE *fp = fopen(tmp, "wb");
    if (!fp) {
        fprintf(stderr, "%s: %s: %s\n", store_prefix, tmp, strerror(errno));
        return IT2_E_IO;
    }
    int ok = fwrite(blob, 1, n, fp) == n;
    ok = (fclose(fp) == 0) && ok;
    if (!ok || rename(tmp, store_path) != 0) {
        fprintf(stderr, "%s: %s: cannot write parameters\n", store_prefix,
                store_path);
        remove(tmp);
        return IT2_E_IO;
    }
    return IT2_OK;
}

int hal_params_load(void *buf, size_t cap, size_t *n)
{
    if (!store_path) {
        return IT2_E_NODATA;
    }
    FILE *fp = fopen(store_path, "rb");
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
