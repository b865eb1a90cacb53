#include "mcu_harness.h"

#include "semihost.h"

#define MAX_FAILED HARNESS_MAX_FAILED

static char line[160];
static unsigned line_n;
static unsigned run_n, failed_n;
static const char *failed[MAX_FAILED];
static const char *check_what; /* the running test's first failed check */
static uint32_t check_a, check_b;

void harness_put(const char *s)
{
    while (*s && line_n + 1 < sizeof line) {
        line[line_n++] = *s++;
    }
}

void harness_eol(void)
{
    line[line_n++] = '\n';
    line[line_n] = '\0';
    semihost_write0(line);
    line_n = 0;
}

void harness_line(const char *s)
{
    harness_put(s);
    harness_eol();
}

void harness_put_u32(uint32_t v)
{
    char d[11];
    int i = 10;
    d[i] = '\0';
    do {
        d[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    harness_put(d + i);
}

void harness_put_i32(int32_t v)
{
    if (v < 0) {
        harness_put("-");
        harness_put_u32(0u - (uint32_t)v);
    } else {
        harness_put_u32((uint32_t)v);
    }
}

void harness_put_hex(uint32_t v)
{
    char d[11] = "0x";
    for (int i = 0; i < 8; i++) {
        d[2 + i] = "0123456789abcdef"[(v >> (28 - 4 * i)) & 0xFu];
    }
    d[10] = '\0';
    harness_put(d);
}

void harness_begin(unsigned n)
{
    harness_put("[==========] Running ");
    harness_put_u32(n);
    harness_put(" test(s).");
    harness_eol();
}

void harness_start(const char *name)
{
    check_what = 0;
    harness_put("[ RUN      ] ");
    harness_line(name);
}

void harness_result(const char *name, int ok)
{
    run_n++;
    harness_put(ok ? "[       OK ] " : "[  FAILED  ] ");
    harness_line(name);
    if (!ok && failed_n < MAX_FAILED) {
        failed[failed_n] = name;
    }
    failed_n += !ok;
}

void harness_check_failed(const char *what, uint32_t a, uint32_t b)
{
    if (!check_what) {
        check_what = what;
        check_a = a;
        check_b = b;
    }
}

void harness_finish(const char *name)
{
    if (check_what) {
        harness_put("  check failed: ");
        harness_put(check_what);
        harness_put(" (");
        harness_put_hex(check_a);
        harness_put(", ");
        harness_put_hex(check_b);
        harness_put(")");
        harness_eol();
    }
    harness_result(name, check_what == 0);
}

void harness_end(void)
{
    harness_put("[==========] ");
    harness_put_u32(run_n);
    harness_put(" test(s) run.");
    harness_eol();
    harness_put("[  PASSED  ] ");
    harness_put_u32(run_n - failed_n);
    harness_put(" test(s).");
    harness_eol();
    if (failed_n) {
        harness_put("[  FAILED  ] ");
        harness_put_u32(failed_n);
        harness_put(" test(s), listed below:");
        harness_eol();
        for (unsigned i = 0; i < failed_n && i < MAX_FAILED; i++) {
            harness_put("[  FAILED  ] ");
            harness_line(failed[i]);
        }
    }
    semihost_exit((int)failed_n);
}

void harness_save(struct harness_saved *s)
{
    s->run_n = run_n;
    s->failed_n = failed_n;
    for (unsigned i = 0; i < MAX_FAILED; i++) {
        s->failed[i] = failed[i];
    }
}

void harness_restore(const struct harness_saved *s)
{
    run_n = s->run_n;
    failed_n = s->failed_n;
    for (unsigned i = 0; i < MAX_FAILED; i++) {
        failed[i] = s->failed[i];
    }
}
