// The episode loop: frames out, commands in, one control step per answer;
// training episodes, then one greedy evaluation, then the done frames.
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

private:
    bool run_episode(int index, bool eval);
    it2nav::sensor_frame_t make_frame(int episode, int step, bool eval, Outcome flag);
    it2nav::robot_pose_t make_pose(const it2nav::sensor_frame_t& frame, const Move& last) const;
    void publish_event(int8_t kind, const EpisodeRecord& e, bool eval);
    void print_progress(const EpisodeRecord& e, bool eval, const EvalRecord* ev) const;
    void pace();  // --realtime: after a move, wait out the rest of its dt

    const Options& opt_;
    const Map& map_;
    Robot& robot_;
    RangeSensor& sensor_;
    Actuators& actuators_;
    Link& link_;

    int32_t next_seq_ = 0;
    int32_t next_event_seq_ = 0;
    int64_t sim_steps_ = 0;  // moves since the run began: utime = sim_steps_ * kDtMicros
    int goals_ = 0;          // training episodes that reached the goal
    RunRecord record_;
    bool paced_ = false;
    std::chrono::steady_clock::time_point next_due_;
};

}  // namespace it2sim
