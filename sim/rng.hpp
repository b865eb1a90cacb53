// Seeded pseudo-random streams (xoshiro256**, seeded through splitmix64).
// Written out rather than taken from <random> because the standard
// distributions may differ between library versions, and --out must be
// byte-identical for the same seed.
#pragma once

#include <cstdint>

namespace it2sim {

class Rng {
public:
    // stream: a constant naming the consumer, so each gets its own sequence
    // from the same --seed.
    Rng(uint64_t seed, uint64_t stream);

    uint64_t next();
    // Uniform in [lo, hi).
    double uniform(double lo, double hi);

private:
    uint64_t s_[4];
};

// The stream constant for consumer `stream` in the periodic evaluation
// (--eval-every) run after `after_episode` training episodes: apart from
// the training's stream and from every other evaluation's.
uint64_t probe_stream(uint64_t stream, int after_episode);

}  // namespace it2sim
