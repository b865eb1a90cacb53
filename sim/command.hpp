// A controller's answer to a frame, as the simulator takes it: speeds a
// wheel cannot run and rewards that are no number are refused here, for
// the LCM link and the in-process run alike.
#pragma once

#include <cstdint>

namespace it2sim {

struct Command {
    double left_mps = 0.0;
    double right_mps = 0.0;
    double reward = 0.0;  // reward of the transition into the answered frame
};

// Commands refused since the start, by kind. A refused command that
// answers the awaited frame counts as a stop (zero speeds, zero reward).
struct Refusals {
    long undecodable = 0;   // bytes that are no motor_command_t (ignored: no seq to trust)
    long bad_speed = 0;     // non-finite or |speed| > kMaxWheelSpeed: stop
    long bad_reward = 0;    // non-finite reward: counted as 0
};

constexpr double kMaxWheelSpeed = 10.0;  // m/s

// A wheel speed a command may carry: finite, |s| <= kMaxWheelSpeed.
bool speed_ok(double s);

// The command that answers frame seq: the speeds when both are finite and
// within kMaxWheelSpeed, else a stop; the reward when finite, else 0. The
// first refusal of each kind is reported on stderr, all are counted.
Command check_command(float left_mps, float right_mps, float reward, int32_t seq,
                      Refusals* refusals);

}  // namespace it2sim
