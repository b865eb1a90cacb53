// Command line of it2sim.
#pragma once

#include <cstdint>
#include <string>

namespace it2sim {

struct Options {
    std::string map_path;
    std::string lcm_url;        // "" = LCM's default
    std::string key_file;       // the run's key (--key-file); "" = none
    bool insecure = false;      // no key: unauthenticated messages (--insecure)
    int episodes = 100;         // training episodes before the greedy one
    uint64_t seed = 1;
    double noise = 0.0;         // fraction, [0, 1)
    double actuator_noise = 0.0;  // fraction, [0, 1)
    double dropout = 0.0;       // probability, [0, 1]
    bool range_from_centre = true;   // ranges from the centre (default), or the surface
    int max_steps = 2000;       // per episode, then a timeout
    int eval_every = 0;         // a greedy evaluation after every K-th training episode; 0: none
    bool realtime = false;      // one step per dt of wall time
    double peer_timeout_s = 5.0;
    std::string out_path;       // "" = no --out
    bool quiet = false;
    bool check = false;         // load and check the map, then exit
    bool print_config = false;  // check the map, print the resolved settings, exit
};

// Parses argv into opt. Returns -1 to go on, or an exit status (0 after
// --help, 2 after a usage error, with the message printed).
int parse_options(int argc, char** argv, Options* opt);

// The library's parse (include/it2sim.h): argv holds options only, no
// program name, and the modes (--help, --check, --print-config,
// --list-options) are refused. Prints nothing: false with the error line
// in *err.
bool parse_run_options(int argc, const char* const* argv, Options* opt, std::string* err);

}  // namespace it2sim
