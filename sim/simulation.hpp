// The episode loop: frames out, commands in, one control step per answer;
// training episodes (with --eval-every K, a greedy evaluation after every
// K-th), then one greedy evaluation, then the done frames.
#pragma once

#include <chrono>
#include <cstdint>

#include "actuators.hpp"
#include "hal.h"  // the robot's constants, shared with the firmware and tools
#include "link.hpp"
#include "map.hpp"
#include "options.hpp"
#include "record.hpp"
#include "robot.hpp"
#include "sensors.hpp"

namespace it2sim {

class Simulation {
public:
    static constexpr double kDt = HAL_DT_S;       // control period, seconds
    static constexpr int64_t kDtMicros = static_cast<int64_t>(HAL_DT_S * 1e6 + 0.5);  // kDt in utime units
    static constexpr double kGoalRadius = HAL_GOAL_RADIUS_M;  // metres, centre to goal
    static constexpr double kResendS = 0.2;       // republish an unanswered frame after this
    static constexpr int kDoneRepeats = 3;        // the done frame gets no answer: send it thrice

    Simulation(const Options& opt, const Map& map, Robot& robot, RangeSensor& sensor,
               Actuators& actuators, Link& link);

    // Returns the exit status: 0 when every episode ran, 3 when the
    // controller fell silent (the error line already printed).
    int run();

    const RunRecord& record() const { return record_; }

    // The frames' eval field: what the controller may do in the episode.
    enum class Kind : int8_t { training = 0, final_eval = 1, probe = 2 };

private:
    // index: the training episode's index, the final evaluation's
    // opt_.episodes, a probe's training episodes done.
    bool run_episode(int index, Kind kind);
    bool run_probe(int after_episode);
    it2nav::sensor_frame_t make_frame(int episode, int step, Kind kind, Outcome flag);
    it2nav::robot_pose_t make_pose(const it2nav::sensor_frame_t& frame, const Move& last) const;
    void publish_event(int8_t event, const EpisodeRecord& e, Kind kind);
    void print_progress(const EpisodeRecord& e, Kind kind, const EvalRecord* ev) const;
    void pace();  // --realtime: after a move, wait out the rest of its dt

    const Options& opt_;
    const Map& map_;
    Robot& robot_;
    RangeSensor& sensor_;
    Actuators& actuators_;
    Link& link_;

    int32_t next_seq_ = 0;
    int32_t next_event_seq_ = 0;
    int32_t next_episode_ = 0;  // frames' episode: +1 per episode of any kind
    int32_t episode_ = 0;       // the current (or last) one's
    Kind kind_ = Kind::training;  // ... and its kind
    int64_t sim_steps_ = 0;  // moves since the run began: utime = sim_steps_ * kDtMicros
    int goals_ = 0;          // training episodes that reached the goal
    RunRecord record_;
    bool paced_ = false;
    std::chrono::steady_clock::time_point next_due_;
};

}  // namespace it2sim
