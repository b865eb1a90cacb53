#include "actuators.hpp"

namespace it2sim {

namespace {
constexpr uint64_t kActuatorStream = 0x776865656c73ULL;  // "wheels"
}

Actuators::Actuators(double noise, uint64_t seed) : noise_(noise), rng_(seed, kActuatorStream)
{
}

Wheels Actuators::drive(double left_mps, double right_mps)
{
    Wheels w{left_mps, right_mps};
    if (noise_ > 0.0) {
        w.left_mps *= 1.0 + rng_.uniform(-noise_, noise_);
        w.right_mps *= 1.0 + rng_.uniform(-noise_, noise_);
    }
    return w;
}

}  // namespace it2sim
