// The lockstep link to the controller over LCM: publish a frame, wait for
// the motor command that answers its seq, republish while none comes.
#pragma once

#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include <it2nav/episode_event_t.hpp>
#include <it2nav/motor_command_t.hpp>
#include <it2nav/robot_pose_t.hpp>
#include <it2nav/sensor_frame_t.hpp>

namespace it2sim {

extern const char* const kSensorsChannel;  // IT2_SENSORS
extern const char* const kMotorsChannel;   // IT2_MOTORS
extern const char* const kPoseChannel;     // IT2_POSE
extern const char* const kEpisodeChannel;  // IT2_EPISODE

// A controller's answer, checked.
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

class Link {
public:
    static constexpr double kMaxWheelSpeed = 10.0;  // m/s

    // url: an LCM provider URL, "" for LCM's default.
    explicit Link(const std::string& url);
    Link(const Link&) = delete;
    Link& operator=(const Link&) = delete;

    bool good() { return lcm_.good(); }

    void publish(const it2nav::sensor_frame_t& frame, const it2nav::robot_pose_t& pose);
    void publish(const it2nav::episode_event_t& event);

    // Publishes frame and pose, then waits for the command with frame.seq,
    // republishing both unchanged every resend_s of wall time. Returns
    // false when none came within timeout_s.
    bool exchange(const it2nav::sensor_frame_t& frame, const it2nav::robot_pose_t& pose,
                  double resend_s, double timeout_s, Command* out);

    const Refusals& refusals() const { return refusals_; }
    long resends() const { return resends_; }

private:
    void on_motors(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

    lcm::LCM lcm_;
    int32_t awaited_seq_ = -1;
    bool answered_ = false;
    Command answer_;
    Refusals refusals_;
    long resends_ = 0;
    bool publish_failed_ = false;
};

}  // namespace it2sim
