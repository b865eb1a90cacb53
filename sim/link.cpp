#include "link.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace it2sim {

const char* const kSensorsChannel = "IT2_SENSORS";
const char* const kMotorsChannel = "IT2_MOTORS";
const char* const kPoseChannel = "IT2_POSE";
const char* const kEpisodeChannel = "IT2_EPISODE";

namespace {

using Clock = std::chrono::steady_clock;

bool speed_ok(double s)
{
    return std::isfinite(s) && std::fabs(s) <= Link::kMaxWheelSpeed;
}

}  // namespace

Link::Link(const std::string& url) : lcm_(url)
{
    if (lcm_.good()) {
        lcm_.subscribe(kMotorsChannel, &Link::on_motors, this);
    }
}

void Link::publish(const it2nav::sensor_frame_t& frame, const it2nav::robot_pose_t& pose)
{
    const int a = lcm_.publish(kSensorsChannel, &frame);
    const int b = lcm_.publish(kPoseChannel, &pose);
    if ((a != 0 || b != 0) && !publish_failed_) {
        publish_failed_ = true;
        std::fprintf(stderr, "warning: it2sim: LCM publish failed (frame %d); will retry\n",
                     frame.seq);
    }
}

void Link::publish(const it2nav::episode_event_t& event)
{
    lcm_.publish(kEpisodeChannel, &event);
}

void Link::on_motors(const lcm::ReceiveBuffer* rbuf, const std::string&)
{
    it2nav::motor_command_t msg{};
    if (msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) {
        if (refusals_.undecodable++ == 0) {
            std::fprintf(stderr,
                         "warning: it2sim: dropped a %u-byte message on %s that is no "
                         "motor_command_t (reported once, counted)\n",
                         rbuf->data_size, kMotorsChannel);
        }
        return;
    }
    if (msg.seq != awaited_seq_ || answered_) {
        return;  // an answer to an earlier frame, or a repeat
    }
    answered_ = true;
    answer_ = Command{};
    if (!speed_ok(msg.left_mps) || !speed_ok(msg.right_mps)) {
        if (refusals_.bad_speed++ == 0) {
            std::fprintf(stderr,
                         "warning: it2sim: motor command for frame %d has wheel speeds %g, %g "
                         "m/s (finite, at most %g allowed): taken as a stop (reported once, "
                         "counted)\n",
                         msg.seq, static_cast<double>(msg.left_mps),
                         static_cast<double>(msg.right_mps), kMaxWheelSpeed);
        }
        return;
    }
    answer_.left_mps = msg.left_mps;
    answer_.right_mps = msg.right_mps;
    if (!std::isfinite(msg.reward)) {
        if (refusals_.bad_reward++ == 0) {
            std::fprintf(stderr,
                         "warning: it2sim: motor command for frame %d has a non-finite reward: "
                         "counted as 0 (reported once, counted)\n",
                         msg.seq);
        }
        return;
    }
    answer_.reward = msg.reward;
}

bool Link::exchange(const it2nav::sensor_frame_t& frame, const it2nav::robot_pose_t& pose,
                    double resend_s, double timeout_s, Command* out)
{
    awaited_seq_ = frame.seq;
    answered_ = false;
    const auto start = Clock::now();
    const auto give_up =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    const auto every =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(resend_s));
    auto next_send = start;
    while (!answered_) {
        const auto now = Clock::now();
        if (now >= give_up) {
            return false;
        }
        if (now >= next_send) {
            if (next_send != start) {
                ++resends_;
            }
            publish(frame, pose);
            next_send += every;
        }
        const auto until = std::min(next_send, give_up);
        const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
        // Rounded up, so the loop sleeps rather than spins near a deadline.
        lcm_.handleTimeout(static_cast<int>(std::max<long long>(1, wait.count() + 1)));
    }
    *out = answer_;
    return true;
}

}  // namespace it2sim
