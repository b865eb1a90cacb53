#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace it2sim {

namespace {

int8_t end_kind(Outcome o)
{
    switch (o) {
    case Outcome::goal: return IT2SIM_EVENT_GOAL;
    case Outcome::collision: return IT2SIM_EVENT_COLLISION;
    case Outcome::aborted: return IT2SIM_EVENT_ABORTED;
    default: return IT2SIM_EVENT_TIMEOUT;
    }
}

}  // namespace

Simulation::Simulation(const Options& opt, const Map& map, Robot& robot, RangeSensor& sensor,
                       Actuators& actuators)
    : opt_(opt), map_(map), robot_(robot), sensor_(sensor), actuators_(actuators)
{
}

const hal_frame& Simulation::frame()
{
    if (phase_ == Phase::before) {
        if (opt_.episodes > 0) {
            begin_episode(0, Kind::training);
        } else {
            begin_episode(0, Kind::final_eval);
        }
    }
    return frame_;
}

void Simulation::answer(const Command& cmd)
{
    if (phase_ != Phase::episode) {
        return;
    }
    if (step_ > 0) {
        rec_.reward += cmd.reward;
    }
    if (flag_ != Outcome::none) {
        end_episode();  // the answer to the terminal frame carried the last reward
        begin_next();
        return;
    }
    move(cmd);
}

void Simulation::abort()
{
    if (phase_ != Phase::episode) {
        return;
    }
    // The robot stays where the last command left it; the episode ends
    // here, as "aborted", and so does the run.
    rec_.outcome = Outcome::aborted;
    rec_.steps = step_;
    rec_.sim_time_s = step_ * kDt;
    emit(IT2SIM_EVENT_ABORTED);
    record_.aborted = rec_;
    record_.aborted_eval = kind_ != Kind::training;
    print_progress(rec_, kind_, kind_ != Kind::training ? &ev_ : nullptr);
    if (kind_ == Kind::probe) {
        sensor_.end_probe();
        actuators_.end_probe();
    }
    finish_run(rec_);
}

void Simulation::reset(uint64_t seed)
{
    sensor_.reseed(seed);
    actuators_.reseed(seed);
    keep_record_ = false;
    begin_episode(next_episode_, Kind::training);
}

bool Simulation::step(const Command& cmd)
{
    if (phase_ != Phase::episode || flag_ != Outcome::none) {
        return false;
    }
    move(cmd);
    return true;
}

void Simulation::begin_episode(int index, Kind kind)
{
    if (kind == Kind::probe) {
        sensor_.begin_probe(index);
        actuators_.begin_probe(index);
    }
    phase_ = Phase::episode;
    episode_ = next_episode_++;
    kind_ = kind;
    robot_.place(map_.start);
    rec_ = EpisodeRecord{};
    rec_.index = index;
    emit(IT2SIM_EVENT_START);

    ev_ = EvalRecord{};
    if (kind != Kind::training) {
        ev_.path.push_back({robot_.pose().x, robot_.pose().y});
        ev_.min_clearance_m = robot_.clearance();
    }
    last_ = Move{};
    flag_ = Outcome::none;
    step_ = 0;
    make_frame();
}

void Simulation::move(const Command& cmd)
{
    const Wheels w = actuators_.drive(cmd.left_mps, cmd.right_mps);
    last_ = robot_.drive(w.left_mps, w.right_mps, kDt, map_.goal, kGoalRadius);
    pace();
    ++step_;
    ++sim_steps_;
    flag_ = last_.collision      ? Outcome::collision
            : last_.goal_reached ? Outcome::goal
            : step_ >= opt_.max_steps ? Outcome::timeout
                                      : Outcome::none;
    if (kind_ != Kind::training) {
        ev_.path.push_back({robot_.pose().x, robot_.pose().y});
        ev_.path_length_m += last_.length_m;
        ev_.min_clearance_m = std::min(ev_.min_clearance_m, last_.min_clearance_m);
    }
    make_frame();
}

void Simulation::end_episode()
{
    rec_.outcome = flag_;
    rec_.steps = step_;
    rec_.sim_time_s = step_ * kDt;
    emit(end_kind(flag_));

    if (kind_ != Kind::training) {
        ev_.episode = rec_;
        ev_.min_clearance_m = std::max(0.0, ev_.min_clearance_m);
    }
    if (kind_ == Kind::final_eval) {
        record_.eval = ev_;
    } else if (kind_ == Kind::probe) {
        ev_.path.clear();
        record_.evals.push_back({rec_.index, ev_});
    } else {
        record_.episodes.push_back(rec_);
        if (flag_ == Outcome::goal) {
            ++goals_;
            if (!record_.first_goal_episode) {
                record_.first_goal_episode = rec_.index;
            }
        }
    }
    print_progress(rec_, kind_, kind_ != Kind::training ? &ev_ : nullptr);
    if (kind_ == Kind::probe) {
        sensor_.end_probe();
        actuators_.end_probe();
    }
}

// After training episode i: a probe when --eval-every divides i + 1, then
// training episode i + 1, or the final evaluation after the last one.
void Simulation::begin_next()
{
    const int index = rec_.index;
    if (kind_ == Kind::final_eval) {
        record_.complete = true;
        finish_run(rec_);
        return;
    }
    const int done = kind_ == Kind::probe ? index : index + 1;
    if (kind_ == Kind::training && opt_.eval_every > 0 && done % opt_.eval_every == 0) {
        begin_episode(done, Kind::probe);
    } else if (done < opt_.episodes) {
        begin_episode(done, Kind::training);
    } else {
        begin_episode(opt_.episodes, Kind::final_eval);
    }
}

// The done frame ends the run for the controller, also after an abort: a
// controller that was only stalled stops instead of waiting on.
void Simulation::finish_run(const EpisodeRecord& last)
{
    phase_ = Phase::over;
    step_ = last.steps;
    flag_ = Outcome::none;
    last_ = Move{};  // standing still
    make_frame();
    frame_.done = 1;
}

void Simulation::make_frame()
{
    hal_frame& f = frame_;
    f = hal_frame{};
    f.utime = sim_steps_ * kDtMicros;
    f.seq = next_seq_++;
    f.episode = episode_;
    f.step = step_;
    f.eval = static_cast<uint8_t>(kind_);
    const std::array<float, RangeSensor::kBeams> r = sensor_.read(robot_);
    std::copy(r.begin(), r.end(), f.ranges_m);
    f.range_max_m = static_cast<float>(RangeSensor::kRange);
    const Pose& p = robot_.pose();
    f.goal_dist_m = static_cast<float>(distance({p.x, p.y}, map_.goal));
    f.goal_angle_rad =
        static_cast<float>(wrap_angle(std::atan2(map_.goal.y - p.y, map_.goal.x - p.x) - p.theta));
    f.collision = flag_ == Outcome::collision;
    f.goal_reached = flag_ == Outcome::goal;
    f.timeout = flag_ == Outcome::timeout;
    f.done = 0;

    it2sim_pose& m = pose_;
    m = it2sim_pose{};
    m.utime = f.utime;
    m.seq = f.seq;
    m.episode = f.episode;
    m.step = f.step;
    m.x_m = static_cast<float>(p.x);
    m.y_m = static_cast<float>(p.y);
    m.theta_rad = static_cast<float>(p.theta);
    m.v_mps = f.step > 0 ? static_cast<float>(last_.v_mps) : 0.0f;
    m.omega_radps = f.step > 0 ? static_cast<float>(last_.omega_radps) : 0.0f;
}

void Simulation::emit(int8_t kind)
{
    if (!sink_ || !keep_record_) {
        return;
    }
    it2sim_event m{};
    m.utime = sim_steps_ * kDtMicros;
    m.seq = next_event_seq_++;
    m.kind = kind;
    m.episode = episode_;
    m.eval = static_cast<int8_t>(kind_);
    m.steps = rec_.steps;
    m.reward = static_cast<float>(rec_.reward);
    m.sim_time_s = static_cast<float>(rec_.sim_time_s);
    sink_(m);
}

void Simulation::print_progress(const EpisodeRecord& e, Kind kind, const EvalRecord* ev) const
{
    if (opt_.quiet || !keep_record_) {
        return;
    }
    if (kind == Kind::probe) {
        std::printf("eval after %4d: %-9s steps %5d  reward %9.3f  path %.2f m\n", e.index,
                    outcome_name(e.outcome), e.steps, e.reward, ev->path_length_m);
    } else if (kind == Kind::final_eval) {
        std::printf("eval: %-9s steps %5d  reward %9.3f  time %.1f s  path %.2f m  clearance "
                    "%.3f m\n",
                    outcome_name(e.outcome), e.steps, e.reward, e.sim_time_s, ev->path_length_m,
                    ev->min_clearance_m);
    } else {
        const int done = e.index + 1;
        std::printf("episode %4d: %-9s steps %5d  reward %9.3f  success %d/%d (%.1f%%)\n",
                    e.index, outcome_name(e.outcome), e.steps, e.reward, goals_, done,
                    100.0 * goals_ / done);
    }
    std::fflush(stdout);
}

void Simulation::pace()
{
    if (!opt_.realtime) {
        return;
    }
    // Due times on a fixed grid, so small delays do not add up; far behind
    // (a slow controller) restarts the grid rather than bursting to catch up.
    using Clock = std::chrono::steady_clock;
    const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kDt));
    const auto now = Clock::now();
    if (!paced_ || next_due_ + dt < now) {
        next_due_ = now;
        paced_ = true;
    }
    next_due_ += dt;
    std::this_thread::sleep_until(next_due_);
}

}  // namespace it2sim
