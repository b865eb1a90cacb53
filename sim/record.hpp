// What a run did, for --out (report.cpp) and the progress lines.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry.hpp"

namespace it2sim {

enum class Outcome { none, goal, collision, timeout };

const char* outcome_name(Outcome o);  // "goal", "collision", "timeout", "none"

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

struct RunRecord {
    std::vector<EpisodeRecord> episodes;  // training episodes completed
    std::optional<int> first_goal_episode;
    std::optional<EvalRecord> eval;
    bool complete = false;  // false when the controller fell silent
};

struct RunInfo {
    std::string map_path;  // as given
    uint64_t seed = 0;
    double noise = 0.0;
    int max_steps = 0;
};

// Writes the run as JSON to path; floats to 6 significant digits so equal
// runs give equal bytes. Returns false (errno set) when the file cannot be
// written.
bool write_report(const std::string& path, const RunInfo& info, const RunRecord& run);

}  // namespace it2sim
