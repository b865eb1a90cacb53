// The range sensor: kBeams beams fanned over -90..+90 deg from the heading,
// cast from the robot's centre and reported from its surface (a sonar
// ring on the body) or, as an option, from the centre (a lidar on top).
#pragma once

#include <array>

#include "hal.h"  // the robot's constants, shared with the firmware and tools
#include "rng.hpp"
#include "robot.hpp"
#include "world.hpp"

namespace it2sim {

// What the sensor gets wrong, by choice (--noise, --dropout).
struct SensorErrors {
    double noise = 0.0;    // fraction F in [0, 1)
    double dropout = 0.0;  // probability P in [0, 1]
};

class RangeSensor {
public:
    static constexpr int kBeams = HAL_BEAMS;
    static constexpr double kRange = HAL_RANGE_MAX_M;  // D, metres

    // Noise: each range is multiplied by 1 + u with u uniform in [-F, F).
    // Dropout: then, with probability P, the beam reads exactly kRange.
    // Each from a stream of its own, derived from seed.
    RangeSensor(const World& world, const SensorErrors& errors, uint64_t seed,
                bool from_centre = false);

    // Beam i at -90 + i * 180 / (kBeams - 1) deg from the heading (0 =
    // rightmost), in radians.
    static double beam_angle(int i);

    // Distance along each beam: hit distance from the centre, minus
    // Robot::kRadius unless from_centre, clipped to [0, kRange]; then the
    // noise, clipped >= 0; then the dropout.
    std::array<float, kBeams> read(const Robot& robot);

    // Start the noise and dropout streams afresh, as constructed with seed.
    void reseed(uint64_t seed);

    // Periodic evaluation episodes (--eval-every) draw their noise and
    // dropout from streams of their own, started afresh for each
    // (probe_stream): training reads the same with or without them, and
    // an evaluation's draws do not depend on how many came before.
    // end_probe() goes back to the training's streams where they stopped.
    void begin_probe(int after_episode);
    void end_probe();

private:
    const World& world_;
    SensorErrors errors_;
    double origin_;  // metres subtracted from the hit distance
    uint64_t seed_;
    Rng noise_rng_;    // training episodes and the final evaluation
    Rng dropout_rng_;
    Rng probe_noise_rng_;  // the current periodic evaluation
    Rng probe_dropout_rng_;
    bool probing_ = false;
};

}  // namespace it2sim
