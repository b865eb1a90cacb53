#include "rng.hpp"

namespace it2sim {

namespace {

uint64_t splitmix64(uint64_t* state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

}  // namespace

Rng::Rng(uint64_t seed, uint64_t stream) : s_{}
{
    uint64_t state = seed ^ (stream * 0xd1342543de82ef95ULL);
    for (uint64_t& word : s_) {
        word = splitmix64(&state);
    }
}

uint64_t Rng::next()
{
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
}

double Rng::uniform(double lo, double hi)
{
    // 53 random bits: every double in [0, 1) on the 2^-53 grid.
    const double u = static_cast<double>(next() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
}

uint64_t probe_stream(uint64_t stream, int after_episode)
{
    constexpr uint64_t kProbeTag = 0x70726f6265ULL << 24;  // "probe"
    return stream ^ (kProbeTag + static_cast<uint64_t>(after_episode));
}

}  // namespace it2sim
