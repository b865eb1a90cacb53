// The wheels as driven: the commanded speeds, each times an error factor
// (--actuator-noise), as a motor under load or a slipping tyre would give.
#pragma once

#include <cstdint>

#include "rng.hpp"

namespace it2sim {

struct Wheels {
    double left_mps = 0.0;
    double right_mps = 0.0;
};

class Actuators {
public:
    // noise: fraction F in [0, 1); each wheel's speed is multiplied by 1 + u
    // with u uniform in [-F, F), from a stream of its own derived from seed.
    Actuators(double noise, uint64_t seed);

    // The speeds the wheels turn at for one move: two draws, left then
    // right; with F = 0 none, and the commanded speeds unchanged.
    Wheels drive(double left_mps, double right_mps);

    // Start the stream afresh, as constructed with seed.
    void reseed(uint64_t seed);

    // As RangeSensor's: periodic evaluations draw from a stream of their
    // own, started afresh for each.
    void begin_probe(int after_episode);
    void end_probe();

private:
    double noise_;
    uint64_t seed_;
    Rng rng_;        // training episodes and the final evaluation
    Rng probe_rng_;  // the current periodic evaluation
    bool probing_ = false;
};

}  // namespace it2sim
