#include "command.hpp"

#include <cmath>
#include <cstdio>

namespace it2sim {

bool speed_ok(double s)
{
    return std::isfinite(s) && std::fabs(s) <= kMaxWheelSpeed;
}

Command check_command(float left_mps, float right_mps, float reward, int32_t seq,
                      Refusals* refusals)
{
    Command c;
    if (!speed_ok(left_mps) || !speed_ok(right_mps)) {
        if (refusals->bad_speed++ == 0) {
            std::fprintf(stderr,
                         "warning: it2sim: motor command for frame %d has wheel speeds %g, %g "
                         "m/s (finite, at most %g allowed): taken as a stop (reported once, "
                         "counted)\n",
                         seq, static_cast<double>(left_mps), static_cast<double>(right_mps),
                         kMaxWheelSpeed);
        }
        return c;
    }
    c.left_mps = left_mps;
    c.right_mps = right_mps;
    if (!std::isfinite(reward)) {
        if (refusals->bad_reward++ == 0) {
            std::fprintf(stderr,
                         "warning: it2sim: motor command for frame %d has a non-finite reward: "
                         "counted as 0 (reported once, counted)\n",
                         seq);
        }
        return c;
    }
    c.reward = reward;
    return c;
}

}  // namespace it2sim
