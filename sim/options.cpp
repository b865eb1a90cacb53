#include "options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <nlohmann/json.hpp>

namespace it2sim {

namespace {

const char kUsage[] =
    "usage: it2sim --map FILE [--lcm URL] [--episodes N] [--seed S] [--noise F]\n"
    "              [--actuator-noise F] [--dropout P] [--max-steps N] [--realtime] [--peer-timeout S] [--out FILE] [--quiet]\n"
    "              [--range-origin surface|centre] [--eval-every K]\n"
    "       it2sim --map FILE --check\n"
    "       it2sim --map FILE --print-config [options]\n"
    "\n"
    "Box2D simulator for it2nav, in lockstep with a controller over LCM: N training\n"
    "episodes, then one greedy evaluation episode (and, with --eval-every K, one\n"
    "after every K-th training episode). See docs/simulator.md.\n"
    "\n"
    "  --map FILE        map (JSON)\n"
    "  --lcm URL         LCM provider, e.g. udpm://239.255.76.67:7667?ttl=0 (default: LCM's)\n"
    "  --episodes N      training episodes, >= 0 (default 100)\n"
    "  --seed S          seed of the noise, dropout and actuator streams (default 1)\n"
    "  --noise F         multiplicative range noise, uniform in +-F, 0 <= F < 1 (default 0)\n"
    "  --actuator-noise F  each wheel's speed times its own factor uniform in 1+-F,\n"
    "                    0 <= F < 1 (default 0)\n"
    "  --dropout P       each beam reads D (nothing seen) with probability P, 0 <= P <= 1\n"
    "                    (default 0)\n"
    "  --range-origin O  ranges measured from the robot's centre (default) or its surface\n"
    "  --max-steps N     steps per episode before a timeout (default 2000)\n"
    "  --eval-every K    a greedy evaluation episode after every K-th training episode;\n"
    "                    0: none (default 0)\n"
    "  --realtime        pace one step per 0.1 s of wall time\n"
    "  --peer-timeout S  give up after S s without a motor command (default 5)\n"
    "  --out FILE        write the run's results as JSON\n"
    "  --quiet           no progress lines on stdout\n"
    "  --check           only load and check the map\n"
    "  --print-config    check the map, print the settings a run would use (JSON)\n"
    "  --list-options    the options that change a run, as JSON (for tools)\n"
    "\n"
    "Exit status: 0 done, 1 runtime failure, 2 bad usage or bad map, 3 controller silent.\n";

// The options that change a run (not where it talks or writes), for tools
// that pass them on: tools/experiment asks `it2sim --list-options`.
struct RunOption {
    const char* name;
    const char* metavar;  // nullptr: a switch
    const char* help;
};

const RunOption kRunOptions[] = {
    {"noise", "F", "multiplicative range noise, uniform in +-F, 0 <= F < 1 (default 0)"},
    {"actuator-noise", "F",
     "each wheel's speed times its own factor uniform in 1+-F, 0 <= F < 1 (default 0)"},
    {"dropout", "P", "each beam reads D (nothing seen) with probability P, 0 <= P <= 1 (default 0)"},
    {"range-origin", "O", "ranges measured from the robot's centre (default) or its surface"},
    {"max-steps", "N", "steps per episode before a timeout (default 2000)"},
    {"peer-timeout", "S", "give up after S s without a motor command (default 5)"},
    {"realtime", nullptr, "pace one step per 0.1 s of wall time"},
    {"eval-every", "K",
     "a greedy evaluation episode after every K-th training episode; 0: none (default 0)"},
};

void list_options()
{
    nlohmann::json list = nlohmann::json::array();
    for (const RunOption& o : kRunOptions) {
        list.push_back({{"name", o.name}, {"metavar", o.metavar ? o.metavar : ""},
                        {"takes_value", o.metavar != nullptr}, {"help", o.help}});
    }
    std::printf("%s\n", list.dump().c_str());
}

int usage_error(const char* what, const char* arg)
{
    std::fprintf(stderr, "error: it2sim: %s%s%s\n%s", what, arg ? ": " : "", arg ? arg : "",
                 "try 'it2sim --help'\n");
    return 2;
}

bool parse_double(const char* s, double lo, double hi, double* out)
{
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
        return false;
    }
    *out = v;
    return true;
}

bool parse_long(const char* s, long long lo, long long hi, long long* out)
{
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) {
        return false;
    }
    *out = v;
    return true;
}

}  // namespace

int parse_options(int argc, char** argv, Options* opt)
{
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
        auto take_string = [&](std::string* dst) {
            const char* v = value();
            if (v) {
                *dst = v;
            }
            return v != nullptr;
        };
        long long n = 0;
        double d = 0.0;
        if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (std::strcmp(a, "--list-options") == 0) {
            list_options();
            return 0;
        } else if (std::strcmp(a, "--realtime") == 0) {
            opt->realtime = true;
        } else if (std::strcmp(a, "--quiet") == 0) {
            opt->quiet = true;
        } else if (std::strcmp(a, "--check") == 0) {
            opt->check = true;
        } else if (std::strcmp(a, "--print-config") == 0) {
            opt->print_config = true;
        } else if (std::strcmp(a, "--map") == 0) {
            if (!take_string(&opt->map_path)) {
                return usage_error("missing value after", a);
            }
        } else if (std::strcmp(a, "--lcm") == 0) {
            if (!take_string(&opt->lcm_url)) {
                return usage_error("missing value after", a);
            }
        } else if (std::strcmp(a, "--out") == 0) {
            if (!take_string(&opt->out_path)) {
                return usage_error("missing value after", a);
            }
        } else if (std::strcmp(a, "--episodes") == 0) {
            const char* v = value();
            if (!v || !parse_long(v, 0, 1000000, &n)) {
                return usage_error("--episodes needs an integer 0..1000000, got", v ? v : "nothing");
            }
            opt->episodes = static_cast<int>(n);
        } else if (std::strcmp(a, "--max-steps") == 0) {
            const char* v = value();
            if (!v || !parse_long(v, 1, 100000000, &n)) {
                return usage_error("--max-steps needs an integer >= 1, got", v ? v : "nothing");
            }
            opt->max_steps = static_cast<int>(n);
        } else if (std::strcmp(a, "--eval-every") == 0) {
            const char* v = value();
            if (!v || !parse_long(v, 0, 1000000, &n)) {
                return usage_error("--eval-every needs an integer 0..1000000, got",
                                   v ? v : "nothing");
            }
            opt->eval_every = static_cast<int>(n);
        } else if (std::strcmp(a, "--seed") == 0) {
            const char* v = value();
            if (!v || !parse_long(v, 0, INT64_MAX, &n)) {
                return usage_error("--seed needs a non-negative integer, got", v ? v : "nothing");
            }
            opt->seed = static_cast<uint64_t>(n);
        } else if (std::strcmp(a, "--noise") == 0) {
            const char* v = value();
            if (!v || !parse_double(v, 0.0, 0.999, &d)) {
                return usage_error("--noise needs a fraction 0 <= F < 1, got", v ? v : "nothing");
            }
            opt->noise = d;
        } else if (std::strcmp(a, "--actuator-noise") == 0) {
            const char* v = value();
            if (!v || !parse_double(v, 0.0, 0.999, &d)) {
                return usage_error("--actuator-noise needs a fraction 0 <= F < 1, got",
                                   v ? v : "nothing");
            }
            opt->actuator_noise = d;
        } else if (std::strcmp(a, "--dropout") == 0) {
            const char* v = value();
            if (!v || !parse_double(v, 0.0, 1.0, &d)) {
                return usage_error("--dropout needs a probability 0 <= P <= 1, got",
                                   v ? v : "nothing");
            }
            opt->dropout = d;
        } else if (std::strcmp(a, "--range-origin") == 0) {
            std::string o;
            if (!take_string(&o) || (o != "surface" && o != "centre")) {
                return usage_error("--range-origin needs surface or centre, got",
                                   o.empty() ? "nothing" : o.c_str());
            }
            opt->range_from_centre = o == "centre";
        } else if (std::strcmp(a, "--peer-timeout") == 0) {
            const char* v = value();
            if (!v || !parse_double(v, 0.01, 86400.0, &d)) {
                return usage_error("--peer-timeout needs seconds > 0, got", v ? v : "nothing");
            }
            opt->peer_timeout_s = d;
        } else {
            return usage_error("unknown argument", a);
        }
    }
    if (opt->map_path.empty()) {
        return usage_error("--map FILE is required", nullptr);
    }
    return -1;
}

}  // namespace it2sim
