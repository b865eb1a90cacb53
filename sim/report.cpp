#include "record.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace it2sim {

const char* outcome_name(Outcome o)
{
    switch (o) {
    case Outcome::goal: return "goal";
    case Outcome::collision: return "collision";
    case Outcome::timeout: return "timeout";
    case Outcome::aborted: return "aborted";
    case Outcome::none: break;
    }
    return "none";
}

namespace {

std::string num(double v)
{
    if (!std::isfinite(v)) {
        return "null";  // JSON has no inf/nan
    }
    if (v == 0.0) {
        v = std::fabs(v);  // -0 to 0: no "-0"
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string episode_fields(const EpisodeRecord& e)
{
    return "\"outcome\": \"" + std::string(outcome_name(e.outcome)) +
           "\", \"steps\": " + std::to_string(e.steps) + ", \"reward\": " + num(e.reward) +
           ", \"sim_time_s\": " + num(e.sim_time_s);
}

std::string render(const RunInfo& info, const RunRecord& run)
{
    std::string s = "{\n";
    s += "  \"map\": " + nlohmann::json(info.map_path).dump() + ",\n";
    s += "  \"seed\": " + std::to_string(info.seed) + ",\n";
    s += "  \"noise\": " + num(info.noise) + ",\n";
    s += "  \"actuator_noise\": " + num(info.actuator_noise) + ",\n";
    s += "  \"dropout\": " + num(info.dropout) + ",\n";
    s += "  \"max_steps\": " + std::to_string(info.max_steps) + ",\n";
    s += "  \"complete\": " + std::string(run.complete ? "true" : "false") + ",\n";
    s += "  \"episodes\": [";
    for (size_t i = 0; i < run.episodes.size(); ++i) {
        const EpisodeRecord& e = run.episodes[i];
        s += i ? ",\n" : "\n";
        s += "    {\"index\": " + std::to_string(e.index) + ", " + episode_fields(e) + "}";
    }
    s += run.episodes.empty() ? "],\n" : "\n  ],\n";
    s += "  \"first_goal_episode\": " +
         (run.first_goal_episode ? std::to_string(*run.first_goal_episode) : "null") + ",\n";
    s += "  \"evals\": [";
    for (size_t i = 0; i < run.evals.size(); ++i) {
        const ProbeRecord& p = run.evals[i];
        s += i ? ",\n" : "\n";
        s += "    {\"after_episode\": " + std::to_string(p.after_episode) + ", " +
             episode_fields(p.eval.episode) + ", \"path_length_m\": " + num(p.eval.path_length_m) +
             ", \"min_clearance_m\": " + num(p.eval.min_clearance_m) + "}";
    }
    s += run.evals.empty() ? "],\n" : "\n  ],\n";
    if (run.aborted) {
        const EpisodeRecord& a = *run.aborted;
        s += "  \"aborted\": {\"index\": " + std::to_string(a.index) +
             ", \"eval\": " + (run.aborted_eval ? "true" : "false") + ", " + episode_fields(a) +
             "},\n";
    } else {
        s += "  \"aborted\": null,\n";
    }
    const Drops& d = run.dropped;
    s += "  \"dropped\": {\"undecodable\": " + std::to_string(d.undecodable) +
         ", \"bad_crc\": " + std::to_string(d.bad_crc) +
         ", \"bad_tag\": " + std::to_string(d.bad_tag) +
         ", \"wrong_run\": " + std::to_string(d.wrong_run) +
         ", \"other_controller\": " + std::to_string(d.other_controller) +
         ", \"unexpected_seq\": " + std::to_string(d.unexpected_seq) + "},\n";
    if (!run.eval) {
        s += "  \"eval\": null\n}\n";
        return s;
    }
    const EvalRecord& ev = *run.eval;
    s += "  \"eval\": {" + episode_fields(ev.episode) + ",\n";
    s += "    \"path_length_m\": " + num(ev.path_length_m) +
         ", \"min_clearance_m\": " + num(ev.min_clearance_m) + ",\n";
    s += "    \"path\": [";
    for (size_t i = 0; i < ev.path.size(); ++i) {
        s += (i ? ", [" : "[") + num(ev.path[i].x) + ", " + num(ev.path[i].y) + "]";
    }
    s += "]}\n}\n";
    return s;
}

}  // namespace

bool write_report(const std::string& path, const RunInfo& info, const RunRecord& run)
{
    const std::string text = render(info, run);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        return false;
    }
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    return std::fclose(f) == 0 && ok;
}

}  // namespace it2sim
