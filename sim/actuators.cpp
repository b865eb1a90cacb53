#include "actuators.hpp"

namespace it2sim {

namespace {
constexpr uint64_t kActuatorStream = 0x776865656c73ULL;  // "wheels"
}

Actuators::Actuators(double noise, uint64_t seed)
    : noise_(noise), seed_(seed), rng_(seed, kActuatorStream),
      probe_rng_(seed, probe_stream(kActuatorStream, 0))
{
}

void Actuators::reseed(uint64_t seed)
{
    seed_ = seed;
    rng_ = Rng(seed, kActuatorStream);
    probing_ = false;
}

void Actuators::begin_probe(int after_episode)
{
    probe_rng_ = Rng(seed_, probe_stream(kActuatorStream, after_episode));
    probing_ = true;
}

void Actuators::end_probe()
{
    probing_ = false;
}

Wheels Actuators::drive(double left_mps, double right_mps)
{
    Wheels w{left_mps, right_mps};
    if (noise_ > 0.0) {
        Rng& rng = probing_ ? probe_rng_ : rng_;
        w.left_mps *= 1.0 + rng.uniform(-noise_, noise_);
        w.right_mps *= 1.0 + rng.uniform(-noise_, noise_);
    }
    return w;
}

}  // namespace it2sim
