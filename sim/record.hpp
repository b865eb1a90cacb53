// What a run did, for --out (report.cpp) and the progress lines.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry.hpp"

namespace it2sim {

// aborted: the controller fell silent mid-episode (--peer-timeout); the run
// ends there.
enum class Outcome { none, goal, collision, timeout, aborted };

const char* outcome_name(Outcome o);  // "goal", "collision", "timeout", "aborted", "none"

struct EpisodeRecord {
    int index = 0;
    Outcome outcome = Outcome::none;
    int steps = 0;
    double reward = 0.0;      // sum of the rewards answering frames 1..steps
    double sim_time_s = 0.0;  // steps * dt
};

struct EvalRecord {
    EpisodeRecord episode;
    double path_length_m = 0.0;
    double min_clearance_m = 0.0;  // body surface to the nearest obstacle or wall
    std::vector<Point> path;       // centre at the start and after every step
};

// A periodic greedy evaluation (--eval-every): after_episode training
// episodes were done when it ran.
struct ProbeRecord {
    int after_episode = 0;
    EvalRecord eval;  // its path is not kept: only its length and clearance
};

// Motor commands dropped before anything looked at their content, by why
// (Link; docs/simulator.md, "Drop rules").
struct Drops {
    long undecodable = 0;       // not a motor_command_t: wrong size, does not decode
    long bad_crc = 0;           // decodes, but its crc does not match its bytes
    long bad_tag = 0;           // crc right, but its tag is not the run key's (keyed runs only)
    long wrong_run = 0;         // another run's id
    long other_controller = 0;  // this run's id, but not from the controller it is paired with
    long unexpected_seq = 0;    // from that controller, but for a frame not yet sent
};

struct RunRecord {
    std::vector<EpisodeRecord> episodes;  // training episodes completed
    std::optional<int> first_goal_episode;
    std::vector<ProbeRecord> evals;       // periodic evaluations completed, in order
    std::optional<EvalRecord> eval;       // the greedy run, when it completed
    std::optional<EpisodeRecord> aborted; // the episode the silent controller cut short
    bool aborted_eval = false;            // ... and whether it was an evaluation
    Drops dropped;
    bool complete = false;  // false when the controller fell silent
};

struct RunInfo {
    std::string map_path;  // as given
    uint64_t seed = 0;
    double noise = 0.0;
    double actuator_noise = 0.0;
    double dropout = 0.0;
    int max_steps = 0;
};

// Writes the run as JSON to path; floats to 6 significant digits so equal
// runs give equal bytes. Returns false (errno set) when the file cannot be
// written.
bool write_report(const std::string& path, const RunInfo& info, const RunRecord& run);

}  // namespace it2sim
