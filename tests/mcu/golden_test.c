/* MCU side of the golden vectors: recompute every group of
 * golden_cases.c on the Cortex-M4F and compare each word with what the
 * host produced (golden_gen). One test per group; a failure names the
 * first word that differs, with both bit patterns. */
#include <string.h>

#include "golden_cases.h"
#include "mcu_harness.h"

int main(void);

extern const struct golden_expect golden_expected[];
extern const size_t golden_n_expected;

struct comparer {
    struct golden_sink sink;
    const struct golden_expect *e;
    size_t i;          /* words seen */
    size_t bad;        /* words that differ */
    size_t first;      /* index of the first one */
    uint32_t want, got;
};

static void compare(struct golden_sink *sink, uint32_t w)
{
    struct comparer *c = (struct comparer *)sink;
    uint32_t want = c->i < c->e->n ? c->e->words[c->i] : ~w;
    if (w != want) {
        if (c->bad++ == 0) {
            c->first = c->i;
            c->want = want;
            c->got = w;
        }
    }
    c->i++;
}

static const struct golden_group *find_group(const char *name)
{
    for (size_t g = 0; g < golden_n_groups; g++) {
        if (!strcmp(golden_groups[g].name, name)) {
            return &golden_groups[g];
        }
    }
    return NULL;
}

static void run_one(const struct golden_expect *e)
{
    const struct golden_group *g = find_group(e->name);
    struct comparer c;
    memset(&c, 0, sizeof c);
    c.sink.word = compare;
    c.e = e;
    harness_start(e->name);
    if (!g) {
        harness_line("no such group in this image: regenerate the golden data");
        harness_result(e->name, 0);
        return;
    }
    g->run(&c.sink);
    int ok = c.bad == 0 && c.i == e->n;
    if (c.bad) {
        harness_put("  ");
        harness_put_u32((uint32_t)c.bad);
        harness_put(" of ");
        harness_put_u32((uint32_t)e->n);
        harness_put(" words differ; first at word ");
        harness_put_u32((uint32_t)c.first);
        harness_put(": host ");
        harness_put_hex(c.want);
        harness_put(", mcu ");
        harness_put_hex(c.got);
        harness_eol();
    }
    if (c.i != e->n) {
        harness_put("  the MCU produced ");
        harness_put_u32((uint32_t)c.i);
        harness_put(" words, the host ");
        harness_put_u32((uint32_t)e->n);
        harness_eol();
    }
    if (ok) {
        harness_put("  ");
        harness_put_u32((uint32_t)e->n);
        harness_put(" words equal");
        harness_eol();
    }
    harness_result(e->name, ok);
}

int main(void)
{
    harness_begin((unsigned)golden_n_expected + 1u);
    for (size_t i = 0; i < golden_n_expected; i++) {
        run_one(&golden_expected[i]);
    }
    /* A group this image has but the data lacks: the data is stale. */
    harness_start("every_group_has_golden_data");
    int all = golden_n_expected == golden_n_groups;
    harness_result("every_group_has_golden_data", all);
    harness_end();
}
