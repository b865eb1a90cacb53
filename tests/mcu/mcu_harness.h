/* CMocka-like reporting for test images run in QEMU: the lines
 * scripts/run-tests counts, written through semihosting; the exit status
 * is the number of failed tests. No printf: numbers are formatted here. */
#ifndef MCU_HARNESS_H
#define MCU_HARNESS_H

#include <stdint.h>

/* "[==========] Running n test(s)." */
void harness_begin(unsigned n);

/* "[ RUN      ] name", then after the test "[       OK ] name" or
 * "[  FAILED  ] name". */
void harness_start(const char *name);
void harness_result(const char *name, int ok);

/* Any line of text (a failure's details); a newline is added. */
void harness_line(const char *s);

/* Text pieces of one line, then harness_eol. */
void harness_put(const char *s);
void harness_put_u32(uint32_t v);
void harness_put_i32(int32_t v);
void harness_put_hex(uint32_t v);
void harness_eol(void);

/* A check that records the first failure of the running test, its
 * condition's text and two values, and lets the test go on (a test image
 * has no longjmp-based runner). harness_finish reports it. */
#define HARNESS_CHECK(cond, a, b)                                          \
    do {                                                                   \
        if (!(cond)) {                                                     \
            harness_check_failed(#cond, (uint32_t)(a), (uint32_t)(b));     \
        }                                                                  \
    } while (0)
void harness_check_failed(const char *what, uint32_t a, uint32_t b);

/* "  check failed: COND (A, B)" for the first failed HARNESS_CHECK since
 * harness_start, if any, then harness_result on whether one failed. */
void harness_finish(const char *name);

/* The summary lines, then exit with the number of failures. */
void harness_end(void) __attribute__((noreturn));

/* The counts so far, for an image that resets in the middle of its tests
 * (kept in .noinit) and goes on after the reset. */
#define HARNESS_MAX_FAILED 32
struct harness_saved {
    unsigned run_n, failed_n;
    const char *failed[HARNESS_MAX_FAILED];
};
void harness_save(struct harness_saved *s);
void harness_restore(const struct harness_saved *s);

#endif /* MCU_HARNESS_H */
