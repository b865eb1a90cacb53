// The lockstep link to the controller over LCM: publish a frame, wait for
// the motor command that answers its seq, republish while none comes.
//
// The bus may be shared, so every message carries the run's id and a
// CRC-32 (hal/lcmtypes/sensor_frame_t.lcm defines both), and a run drives
// one controller: the first that claims it (docs/simulator.md, "Run id,
// controller id, CRC"). Commands of other runs or controllers, corrupt
// ones, and ones ahead of the awaited seq are dropped and counted.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include <it2nav/episode_event_t.hpp>
#include <it2nav/motor_command_t.hpp>
#include <it2nav/robot_pose_t.hpp>
#include <it2nav/sensor_frame_t.hpp>

#include "command.hpp"
#include "include/it2sim.h"
#include "record.hpp"

namespace it2sim {

extern const char* const kSensorsChannel;  // IT2_SENSORS
extern const char* const kMotorsChannel;   // IT2_MOTORS
extern const char* const kPoseChannel;     // IT2_POSE
extern const char* const kEpisodeChannel;  // IT2_EPISODE

// CRC-32 of the n - 4 bytes before a message's last field, its crc
// (zlib's crc32, the firmware's it2_crc32).
uint32_t message_crc(const uint8_t* data, size_t n);

class Link {
public:
    // url: an LCM provider URL, "" for LCM's default. Draws the run id.
    explicit Link(const std::string& url);
    Link(const Link&) = delete;
    Link& operator=(const Link&) = delete;

    bool good() { return lcm_.good(); }

    // Each as its LCM message, stamped with the run id (the frame also
    // with the paired controller's id) and the crc, then published.
    void publish(const hal_frame& frame, const it2sim_pose& pose);
    void publish(const it2sim_event& event);

    // Publishes frame and pose, then waits for the command with frame.seq,
    // republishing both unchanged every resend_s of wall time (at once when
    // a controller's claim pairs the run). Returns false when none came
    // within timeout_s.
    bool exchange(const hal_frame& frame, const it2sim_pose& pose, double resend_s,
                  double timeout_s, Command* out);

    const Refusals& refusals() const { return refusals_; }
    const Drops& drops() const { return drops_; }
    long resends() const { return resends_; }
    int64_t run_id() const { return run_id_; }
    int64_t controller_id() const { return ctl_id_; }

private:
    void on_motors(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    // true when msg (whole, crc checked) is of this run and from its
    // controller; pairs the run with the first claim for the awaited frame.
    bool from_our_controller(const it2nav::motor_command_t& msg);
    template <class Msg>
    void publish_sealed(const char* channel, Msg msg);

    lcm::LCM lcm_;
    int64_t run_id_ = 0;
    int64_t ctl_id_ = 0;  // the controller the run is paired with, 0 until a claim
    bool paired_now_ = false;
    int32_t awaited_seq_ = -1;
    bool answered_ = false;
    Command answer_;
    Refusals refusals_;
    Drops drops_;
    long resends_ = 0;
    bool publish_failed_ = false;
    std::vector<uint8_t> buf_;
};

}  // namespace it2sim
