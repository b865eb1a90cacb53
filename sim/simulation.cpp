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
    case Outcome::goal: return it2nav::episode_event_t::GOAL;
    case Outcome::collision: return it2nav::episode_event_t::COLLISION;
    case Outcome::aborted: return it2nav::episode_event_t::ABORTED;
    default: return it2nav::episode_event_t::TIMEOUT;
    }
}

}  // namespace

Simulation::Simulation(const Options& opt, const Map& map, Robot& robot, RangeSensor& sensor,
                       Actuators& actuators, Link& link)
    : opt_(opt), map_(map), robot_(robot), sensor_(sensor), actuators_(actuators), link_(link)
{
}

int Simulation::run()
{
    bool ok = true;
    for (int i = 0; ok && i < opt_.episodes; ++i) {
        ok = run_episode(i, Kind::training);
        if (ok && opt_.eval_every > 0 && (i + 1) % opt_.eval_every == 0) {
            ok = run_probe(i + 1);
        }
    }
    if (ok) {
        ok = run_episode(opt_.episodes, Kind::final_eval);
    }
    // The done frame ends the run for the controller, also after an abort:
    // a controller that was only stalled stops instead of waiting on.
    const EpisodeRecord& last = ok ? record_.eval->episode : *record_.aborted;
    it2nav::sensor_frame_t done = make_frame(episode_, last.steps, kind_, Outcome::none);
    done.done = 1;
    const it2nav::robot_pose_t pose = make_pose(done, Move{});  // standing still
    for (int k = 0; k < kDoneRepeats; ++k) {
        link_.publish(done, pose);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    record_.complete = ok;
    record_.dropped = link_.drops();
    const Drops& d = record_.dropped;
    if (d.bad_crc + d.wrong_run + d.other_controller + d.unexpected_seq > 0) {
        // Undecodable ones are on main's "refused motor commands" line.
        std::fprintf(stderr,
                     "warning: it2sim: dropped motor commands: %ld bad CRC, %ld wrong run id, "
                     "%ld other controller, %ld unexpected seq\n",
                     d.bad_crc, d.wrong_run, d.other_controller, d.unexpected_seq);
    }
    return ok ? 0 : 3;
}

bool Simulation::run_probe(int after_episode)
{
    sensor_.begin_probe(after_episode);
    actuators_.begin_probe(after_episode);
    const bool ok = run_episode(after_episode, Kind::probe);
    sensor_.end_probe();
    actuators_.end_probe();
    return ok;
}

bool Simulation::run_episode(int index, Kind kind)
{
    const bool eval = kind != Kind::training;
    episode_ = next_episode_++;
    kind_ = kind;
    robot_.place(map_.start);
    EpisodeRecord rec;
    rec.index = index;
    publish_event(it2nav::episode_event_t::START, rec, kind);

    EvalRecord ev;
    if (eval) {
        ev.path.push_back({robot_.pose().x, robot_.pose().y});
        ev.min_clearance_m = robot_.clearance();
    }
    Move last;
    Outcome flag = Outcome::none;
    int step = 0;
    for (;;) {
        const it2nav::sensor_frame_t frame = make_frame(episode_, step, kind, flag);
        Command cmd;
        if (!link_.exchange(frame, make_pose(frame, last), kResendS, opt_.peer_timeout_s, &cmd)) {
            std::fprintf(stderr,
                         "error: it2sim: no motor command for frame %d within %g s (is the "
                         "controller running?)\n",
                         frame.seq, opt_.peer_timeout_s);
            // The robot stays where the last command left it; the episode
            // ends here, as "aborted", and so does the run.
            rec.outcome = Outcome::aborted;
            rec.steps = step;
            rec.sim_time_s = step * kDt;
            publish_event(it2nav::episode_event_t::ABORTED, rec, kind);
            record_.aborted = rec;
            record_.aborted_eval = eval;
            print_progress(rec, kind, eval ? &ev : nullptr);
            return false;
        }
        if (step > 0) {
            rec.reward += cmd.reward;
        }
        if (flag != Outcome::none) {
            break;  // the answer to the terminal frame carried the last reward
        }
        const Wheels w = actuators_.drive(cmd.left_mps, cmd.right_mps);
        last = robot_.drive(w.left_mps, w.right_mps, kDt, map_.goal, kGoalRadius);
        pace();
        ++step;
        ++sim_steps_;
        flag = last.collision      ? Outcome::collision
               : last.goal_reached ? Outcome::goal
               : step >= opt_.max_steps ? Outcome::timeout
                                        : Outcome::none;
        if (eval) {
            ev.path.push_back({robot_.pose().x, robot_.pose().y});
            ev.path_length_m += last.length_m;
            ev.min_clearance_m = std::min(ev.min_clearance_m, last.min_clearance_m);
        }
    }
    rec.outcome = flag;
    rec.steps = step;
    rec.sim_time_s = step * kDt;
    publish_event(end_kind(flag), rec, kind);

    if (eval) {
        ev.episode = rec;
        ev.min_clearance_m = std::max(0.0, ev.min_clearance_m);
    }
    if (kind == Kind::final_eval) {
        record_.eval = ev;
    } else if (kind == Kind::probe) {
        ev.path.clear();
        record_.evals.push_back({index, ev});
    } else {
        record_.episodes.push_back(rec);
        if (flag == Outcome::goal) {
            ++goals_;
            if (!record_.first_goal_episode) {
                record_.first_goal_episode = index;
            }
        }
    }
    print_progress(rec, kind, eval ? &ev : nullptr);
    return true;
}

it2nav::sensor_frame_t Simulation::make_frame(int episode, int step, Kind kind, Outcome flag)
{
    it2nav::sensor_frame_t f{};
    f.utime = sim_steps_ * kDtMicros;
    f.seq = next_seq_++;
    f.episode = episode;
    f.step = step;
    f.eval = static_cast<int8_t>(kind);
    const std::array<float, RangeSensor::kBeams> r = sensor_.read(robot_);
    std::copy(r.begin(), r.end(), f.ranges_m);
    f.range_max_m = static_cast<float>(RangeSensor::kRange);
    const Pose& p = robot_.pose();
    f.goal_dist_m = static_cast<float>(distance({p.x, p.y}, map_.goal));
    f.goal_angle_rad =
        static_cast<float>(wrap_angle(std::atan2(map_.goal.y - p.y, map_.goal.x - p.x) - p.theta));
    f.collision = flag == Outcome::collision;
    f.goal_reached = flag == Outcome::goal;
    f.timeout = flag == Outcome::timeout;
    f.done = 0;
    return f;
}

it2nav::robot_pose_t Simulation::make_pose(const it2nav::sensor_frame_t& frame,
                                           const Move& last) const
{
    it2nav::robot_pose_t m{};
    m.utime = frame.utime;
    m.seq = frame.seq;
    m.episode = frame.episode;
    m.step = frame.step;
    m.x_m = static_cast<float>(robot_.pose().x);
    m.y_m = static_cast<float>(robot_.pose().y);
    m.theta_rad = static_cast<float>(robot_.pose().theta);
    m.v_mps = frame.step > 0 ? static_cast<float>(last.v_mps) : 0.0f;
    m.omega_radps = frame.step > 0 ? static_cast<float>(last.omega_radps) : 0.0f;
    return m;
}

void Simulation::publish_event(int8_t event, const EpisodeRecord& e, Kind kind)
{
    it2nav::episode_event_t m{};
    m.utime = sim_steps_ * kDtMicros;
    m.seq = next_event_seq_++;
    m.kind = event;
    m.episode = episode_;
    m.eval = static_cast<int8_t>(kind);
    m.steps = e.steps;
    m.reward = static_cast<float>(e.reward);
    m.sim_time_s = static_cast<float>(e.sim_time_s);
    link_.publish(m);
}

void Simulation::print_progress(const EpisodeRecord& e, Kind kind, const EvalRecord* ev) const
{
    if (opt_.quiet) {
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
