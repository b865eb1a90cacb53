/* Golden vectors: groups of firmware computations whose inputs and
 * outputs are written out as 32-bit words (floats as their bit patterns).
 * The same source runs on the host, where golden_gen records the words
 * into a generated C file, and on the MCU, where golden_test recomputes
 * them and compares every word: host and MCU agree bit for bit or the
 * test names the first word that differs. */
#ifndef GOLDEN_CASES_H
#define GOLDEN_CASES_H

#include <stddef.h>
#include <stdint.h>

/* Where a group's words go, one at a time. */
struct golden_sink {
    void (*word)(struct golden_sink *sink, uint32_t w);
};

struct golden_group {
    const char *name;
    void (*run)(struct golden_sink *sink);
};

/* Every group, in a fixed order. */
extern const struct golden_group golden_groups[];
extern const size_t golden_n_groups;

/* One group's recorded words, as golden_gen writes them. */
struct golden_expect {
    const char *name;
    size_t n;
    const uint32_t *words;
};

#endif /* GOLDEN_CASES_H */
