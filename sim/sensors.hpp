// The range sensor: kBeams beams fanned over -90..+90 deg from the heading,
// cast from the robot's centre and reported from its surface.
#pragma once

#include <array>

#include "rng.hpp"
#include "robot.hpp"
#include "world.hpp"

namespace it2sim {

class RangeSensor {
public:
    static constexpr int kBeams = 15;
    static constexpr double kRange = 5.0;  // D, metres

    // noise: fraction F in [0, 1); each range is multiplied by 1 + u with u
    // uniform in [-F, F) from a stream of its own, derived from seed.
    RangeSensor(const World& world, double noise, uint64_t seed);

    // Beam i at -90 + i * 180 / (kBeams - 1) deg from the heading (0 =
    // rightmost), in radians.
    static double beam_angle(int i);

    // Surface distance along each beam: hit distance from the centre minus
    // Robot::kRadius, clipped to [0, kRange]; then the noise, clipped >= 0.
    std::array<float, kBeams> read(const Robot& robot);

private:
    const World& world_;
    double noise_;
    Rng rng_;
};

}  // namespace it2sim
