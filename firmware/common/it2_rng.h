/* A small seeded PRNG (xoshiro128** with splitmix32 seeding): the same
 * seed gives the same sequence on every target. No libc rand(). */
#ifndef IT2_RNG_H
#define IT2_RNG_H

#include <stdint.h>

struct it2_rng {
    uint32_t s[4]; /* state; never all zero */
};

/* Seed the generator; every 32-bit seed, 0 included, gives a valid state. */
void it2_rng_seed(struct it2_rng *rng, uint32_t seed);

/* Next 32 uniformly distributed bits. */
uint32_t it2_rng_next(struct it2_rng *rng);

/* Uniform float in [0, 1), 24 random bits. */
float it2_rng_uniform(struct it2_rng *rng);

/* Uniform float in [lo, hi). */
float it2_rng_range(struct it2_rng *rng, float lo, float hi);

/* Uniform integer in [0, n), n >= 1, without modulo bias. */
uint32_t it2_rng_below(struct it2_rng *rng, uint32_t n);

#endif /* IT2_RNG_H */
