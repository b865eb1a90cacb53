/* xoshiro128** (Blackman and Vigna), seeded through splitmix32 so that
 * nearby seeds give unrelated streams. */
#include "common/it2_rng.h"

static uint32_t it2_rotl(uint32_t x, unsigned k)
{
    return (x << k) | (x >> (32u - k));
}

static uint32_t it2_splitmix32(uint32_t *z)
{
    uint32_t x = (*z += 0x9e3779b9u);
    x = (x ^ (x >> 16)) * 0x85ebca6bu;
    x = (x ^ (x >> 13)) * 0xc2b2ae35u;
    return x ^ (x >> 16);
}

void it2_rng_seed(struct it2_rng *rng, uint32_t seed)
{
    uint32_t z = seed;
    for (unsigned i = 0; i < 4u; i++) {
        rng->s[i] = it2_splitmix32(&z);
    }
    if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0u) {
        rng->s[0] = 1u;
    }
}

uint32_t it2_rng_next(struct it2_rng *rng)
{
    uint32_t *s = rng->s;
    uint32_t result = it2_rotl(s[1] * 5u, 7) * 9u;
    uint32_t t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = it2_rotl(s[3], 11);
    return result;
}

float it2_rng_uniform(struct it2_rng *rng)
{
    return (float)(it2_rng_next(rng) >> 8) * (1.0f / 16777216.0f);
}

float it2_rng_range(struct it2_rng *rng, float lo, float hi)
{
    return lo + (hi - lo) * it2_rng_uniform(rng);
}

uint32_t it2_rng_below(struct it2_rng *rng, uint32_t n)
{
    /* Reject the top partial block so every residue is equally likely. */
    uint32_t limit = (uint32_t)(0u - n) % n;
    uint32_t x;
    do {
        x = it2_rng_next(rng);
    } while (x < limit);
    return x % n;
}
