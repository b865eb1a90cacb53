// The episode loop, as a state machine the caller drives: frame() is the
// frame awaiting an answer, answer() moves the robot by one control step.
// A run is training episodes (with --eval-every K, a greedy evaluation
// after every K-th), then one greedy evaluation, then the done frame.
//
// It knows no transport: the it2sim program carries frames over LCM
// (link.hpp), the library (include/it2sim.h) hands them to a controller
// or a learner in the same process. Both drive this one class, so the
// same options and seed give the same frames, byte for byte.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

#include "actuators.hpp"
#include "command.hpp"
#include "hal.h"  // the robot's constants and hal_frame, shared with the firmware and tools
#include "include/it2sim.h"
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

    // The frames' eval field: what the controller may do in the episode.
    enum class Kind : int8_t { training = 0, final_eval = 1, probe = 2 };

    using EventSink = std::function<void(const it2sim_event&)>;

    Simulation(const Options& opt, const Map& map, Robot& robot, RangeSensor& sensor,
               Actuators& actuators);
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    // Every episode's start and end, as they happen.
    void on_event(EventSink sink) { sink_ = std::move(sink); }

    // ---- The run ----

    // The frame awaiting an answer and the pose at it; the first call
    // starts the run. Once the run is over, the done frame (done = 1),
    // which takes no answer.
    const hal_frame& frame();
    const it2sim_pose& pose() const { return pose_; }

    // The answer to frame(): the robot holds cmd's wheel speeds for one
    // control period (an answer to a terminal frame only adds its reward).
    void answer(const Command& cmd);

    // The controller fell silent: the episode under way ends "aborted",
    // and so does the run.
    void abort();

    bool over() const { return phase_ == Phase::over; }
    const RunRecord& record() const { return record_; }
    RunRecord& record() { return record_; }

    // ---- One episode at a time (the learning environment) ----

    // A training episode from the map's start, the noise streams started
    // afresh from seed; frame() is its first frame. No record is kept and
    // nothing is printed.
    void reset(uint64_t seed);

    // One control step of the episode reset() began; false (nothing done)
    // once a terminal frame has ended it.
    bool step(const Command& cmd);

private:
    enum class Phase { before, episode, over };

    // index: the training episode's index, the final evaluation's
    // opt_.episodes, a probe's training episodes done.
    void begin_episode(int index, Kind kind);
    void move(const Command& cmd);
    void end_episode();
    void begin_next();  // the episode after the one that ended, or the done frame
    void finish_run(const EpisodeRecord& last);
    void make_frame();
    void emit(int8_t kind);
    void print_progress(const EpisodeRecord& e, Kind kind, const EvalRecord* ev) const;
    void pace();  // --realtime: after a move, wait out the rest of its dt

    const Options& opt_;
    const Map& map_;
    Robot& robot_;
    RangeSensor& sensor_;
    Actuators& actuators_;
    EventSink sink_;

    Phase phase_ = Phase::before;
    bool keep_record_ = true;  // false in reset()'s episodes
    hal_frame frame_{};
    it2sim_pose pose_{};

    // The episode under way (or the last).
    Kind kind_ = Kind::training;
    int32_t episode_ = 0;    // frames' episode number
    int step_ = 0;
    Outcome flag_ = Outcome::none;  // what the newest move ended in
    Move last_;
    EpisodeRecord rec_;
    EvalRecord ev_;

    int32_t next_seq_ = 0;
    int32_t next_event_seq_ = 0;
    int32_t next_episode_ = 0;  // +1 per episode of any kind
    int64_t sim_steps_ = 0;  // moves since the run began: utime = sim_steps_ * kDtMicros
    int goals_ = 0;          // training episodes that reached the goal
    RunRecord record_;
    bool paced_ = false;
    std::chrono::steady_clock::time_point next_due_;
};

}  // namespace it2sim
