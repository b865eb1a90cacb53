#include "sensors.hpp"

#include <algorithm>
#include <cmath>

namespace it2sim {

namespace {
constexpr uint64_t kNoiseStream = 0x6e6f697365ULL;        // "noise"
constexpr uint64_t kDropoutStream = 0x64726f706f7574ULL;  // "dropout"
}  // namespace

RangeSensor::RangeSensor(const World& world, const SensorErrors& errors, uint64_t seed,
                         bool from_centre)
    : world_(world), errors_(errors), origin_(from_centre ? 0.0 : Robot::kRadius),
      seed_(seed), noise_rng_(seed, kNoiseStream), dropout_rng_(seed, kDropoutStream),
      probe_noise_rng_(seed, probe_stream(kNoiseStream, 0)),
      probe_dropout_rng_(seed, probe_stream(kDropoutStream, 0))
{
}

void RangeSensor::reseed(uint64_t seed)
{
    seed_ = seed;
    noise_rng_ = Rng(seed, kNoiseStream);
    dropout_rng_ = Rng(seed, kDropoutStream);
    probing_ = false;
}

void RangeSensor::begin_probe(int after_episode)
{
    probe_noise_rng_ = Rng(seed_, probe_stream(kNoiseStream, after_episode));
    probe_dropout_rng_ = Rng(seed_, probe_stream(kDropoutStream, after_episode));
    probing_ = true;
}

void RangeSensor::end_probe()
{
    probing_ = false;
}

double RangeSensor::beam_angle(int i)
{
    return (-0.5 * HAL_BEAM_FAN_DEG + i * HAL_BEAM_FAN_DEG / (kBeams - 1)) * kPi / 180.0;
}

std::array<float, RangeSensor::kBeams> RangeSensor::read(const Robot& robot)
{
    const Pose& p = robot.pose();
    const double reach = Robot::kRadius + kRange;
    std::array<float, kBeams> out{};
    for (int i = 0; i < kBeams; ++i) {
        const double a = p.theta + beam_angle(i);
        const Point to{p.x + reach * std::cos(a), p.y + reach * std::sin(a)};
        const double f = world_.ray_fraction({p.x, p.y}, to);
        double r = std::clamp(f * reach - origin_, 0.0, kRange);
        // Both draws are made whatever the other does, so each stream's
        // sequence depends on its own option only.
        if (errors_.noise > 0.0) {
            Rng& noise = probing_ ? probe_noise_rng_ : noise_rng_;
            r = std::max(0.0, r * (1.0 + noise.uniform(-errors_.noise, errors_.noise)));
        }
        if (errors_.dropout > 0.0) {
            Rng& dropout = probing_ ? probe_dropout_rng_ : dropout_rng_;
            if (dropout.uniform(0.0, 1.0) < errors_.dropout) {
                r = kRange;
            }
        }
        out[static_cast<size_t>(i)] = static_cast<float>(r);
    }
    return out;
}

}  // namespace it2sim
