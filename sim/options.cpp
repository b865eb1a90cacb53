#include "options.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

namespace it2sim {

namespace {

// What an option takes on the command line.
enum class Kind {
    flag,     // nothing: sets a bool
    text,     // any word
    integer,  // an integer in [lo, hi]
    real,     // a finite number in [lo, hi]
    choice,   // one of two words: the bool is set by the second, cleared by the first
    action,   // nothing: does something, then it2sim exits 0
};

// Which options a tool hands on, and where the synopsis shows them.
enum class Group {
    required,  // in the synopsis unbracketed, checked after parsing
    setting,   // where it2sim talks or writes, or what tools set themselves (--seed)
    run,       // changes a run: listed by --list-options for tools to hand on
    mode,      // what it2sim does instead of a run: not in the first synopsis line
};

// Where an option's value goes: one member of Options, or an action. The
// constructor for the member's type fills in its pointer; they convert
// implicitly, so a row names just the member (&Options::noise).
struct Target {
    constexpr Target(bool Options::*m) : flag(m) {}
    constexpr Target(bool Options::*m, const char* off_word, const char* on_word)
        : flag(m), off(off_word), on(on_word)
    {
    }
    constexpr Target(std::string Options::*m) : text(m) {}
    constexpr Target(int Options::*m) : count(m) {}
    constexpr Target(uint64_t Options::*m) : wide(m) {}
    constexpr Target(double Options::*m) : real(m) {}
    // By reference, so that no row can hold a null action, and `acts` says
    // there is one: under -fsanitize=null (gcc keeps null-pointer checks)
    // whether a function's address is null is not a constant expression,
    // and table_is_whole could not be asserted in the sanitized build.
    constexpr Target(void (&f)()) : action(&f), acts(true) {}

    bool Options::*flag = nullptr;
    const char* off = nullptr;  // choice: the two words
    const char* on = nullptr;
    std::string Options::*text = nullptr;
    int Options::*count = nullptr;
    uint64_t Options::*wide = nullptr;
    double Options::*real = nullptr;
    void (*action)() = nullptr;
    bool acts = false;
};

struct OptionSpec {
    const char* name;     // without the leading "--"
    const char* metavar;  // nullptr: takes no value
    Kind kind;
    Target to;
    Group group;
    const char* help;     // one line of --help (wrapped), and --list-options' "help"
    // integer, real: the error line's "--NAME needs <needs>, got: V", and
    // the values accepted (integers compare as double: exact below 2^53).
    const char* needs = nullptr;
    double lo = 0.0;
    double hi = 0.0;
};

void print_usage();
void list_options();

// Every option of it2sim, in the order of --help; the run options in the
// order --list-options has always given them.
constexpr OptionSpec kOptions[] = {
    {"map", "FILE", Kind::text, &Options::map_path, Group::required, "map (JSON)"},
    {"lcm", "URL", Kind::text, &Options::lcm_url, Group::setting,
     "LCM provider, e.g. udpm://239.255.76.67:7667?ttl=0 (default: LCM's)"},
    {"key-file", "FILE", Kind::text, &Options::key_file, Group::setting,
     "the run's 32-byte key (mode 0600): sign and check every message"},
    {"insecure", nullptr, Kind::flag, &Options::insecure, Group::setting,
     "no key: unauthenticated messages, anyone on the bus can drive"},
    {"episodes", "N", Kind::integer, &Options::episodes, Group::setting,
     "training episodes, >= 0 (default 100)", "an integer 0..1000000", 0, 1000000},
    {"seed", "S", Kind::integer, &Options::seed, Group::setting,
     "seed of the noise, dropout and actuator streams (default 1)", "a non-negative integer",
     0, static_cast<double>(INT64_MAX)},
    {"noise", "F", Kind::real, &Options::noise, Group::run,
     "multiplicative range noise, uniform in +-F, 0 <= F < 1 (default 0)",
     "a fraction 0 <= F < 1", 0.0, 0.999},
    {"actuator-noise", "F", Kind::real, &Options::actuator_noise, Group::run,
     "each wheel's speed times its own factor uniform in 1+-F, 0 <= F < 1 (default 0)",
     "a fraction 0 <= F < 1", 0.0, 0.999},
    {"dropout", "P", Kind::real, &Options::dropout, Group::run,
     "each beam reads D (nothing seen) with probability P, 0 <= P <= 1 (default 0)",
     "a probability 0 <= P <= 1", 0.0, 1.0},
    {"range-origin", "O", Kind::choice, {&Options::range_from_centre, "surface", "centre"},
     Group::run, "ranges measured from the robot's centre (default) or its surface"},
    {"max-steps", "N", Kind::integer, &Options::max_steps, Group::run,
     "steps per episode before a timeout (default 2000)", "an integer >= 1", 1, 100000000},
    {"peer-timeout", "S", Kind::real, &Options::peer_timeout_s, Group::run,
     "give up after S s without a motor command (default 5)", "seconds > 0", 0.01, 86400.0},
    {"realtime", nullptr, Kind::flag, &Options::realtime, Group::run,
     "pace one step per 0.1 s of wall time"},
    {"eval-every", "K", Kind::integer, &Options::eval_every, Group::run,
     "a greedy evaluation episode after every K-th training episode; 0: none (default 0)",
     "an integer 0..1000000", 0, 1000000},
    {"out", "FILE", Kind::text, &Options::out_path, Group::setting,
     "write the run's results as JSON"},
    {"quiet", nullptr, Kind::flag, &Options::quiet, Group::setting, "no progress lines on stdout"},
    {"check", nullptr, Kind::flag, &Options::check, Group::mode, "only load and check the map"},
    {"print-config", nullptr, Kind::flag, &Options::print_config, Group::mode,
     "check the map, print the settings a run would use (JSON)"},
    {"list-options", nullptr, Kind::action, list_options, Group::mode,
     "the options that change a run, as JSON (for tools)"},
};

// A row's kind names the member its target fills in, and it takes a value
// (a metavar) unless it is a switch or an action.
constexpr bool row_is_whole(const OptionSpec& o)
{
    const bool takes_value = o.kind != Kind::flag && o.kind != Kind::action;
    if ((o.metavar != nullptr) != takes_value) {
        return false;
    }
    if (o.group == Group::required && o.kind != Kind::text) {
        return false;  // parse_options checks a required option by its text
    }
    switch (o.kind) {
    case Kind::flag:
        return o.to.flag && !o.to.on;
    case Kind::choice:
        return o.to.flag && o.to.off && o.to.on;
    case Kind::text:
        return o.to.text;
    case Kind::integer:
        return (o.to.count || o.to.wide) && o.needs && o.lo <= o.hi;
    case Kind::real:
        return o.to.real && o.needs && o.lo <= o.hi;
    case Kind::action:
        return o.to.acts;
    }
    return false;
}

constexpr bool table_is_whole()
{
    for (const OptionSpec& o : kOptions) {
        if (!row_is_whole(o)) {
            return false;
        }
    }
    return true;
}

static_assert(table_is_whole(), "an option of kOptions does not match its member or metavar");

// The usage beyond the first synopsis line and the option lines.
const char kModes[] =
    "       it2sim --map FILE --check\n"
    "       it2sim --map FILE --print-config [options]\n";
const char kDescription[] =
    "Box2D simulator for it2nav, in lockstep with a controller over LCM: N training\n"
    "episodes, then one greedy evaluation episode (and, with --eval-every K, one\n"
    "after every K-th training episode). See docs/simulator.md.\n";
const char kExitStatus[] =
    "Exit status: 0 done, 1 runtime failure, 2 bad usage or bad map, 3 controller silent.\n";

const std::size_t kWidth = 88;       // columns of --help
const std::size_t kHelpColumn = 20;  // where an option's help starts

std::string spelled(const OptionSpec& o)
{
    std::string s = std::string("--") + o.name;
    if (o.metavar) {
        s += std::string(" ") + o.metavar;
    }
    return s;
}

// The words of text; an operator (a word without a letter or digit, such
// as <=) stays on one line with the words either side, so bounds read
// whole, and so does a label ("0:") with the word after it.
std::vector<std::string> words_of(const char* text)
{
    std::vector<std::string> words;
    std::istringstream in(text);
    bool glue = false;
    for (std::string w; in >> w;) {
        const bool op = std::none_of(w.begin(), w.end(),
                                     [](unsigned char c) { return std::isalnum(c) != 0; });
        if ((op || glue) && !words.empty()) {
            words.back() += " " + w;
        } else {
            words.push_back(w);
        }
        glue = op || w.back() == ':';
    }
    return words;
}

// Appends each word to out's last line after a space, or, where it would
// pass kWidth, on a new line indented by `indent`; then ends the line.
void wrap(std::string* out, const std::vector<std::string>& words, std::size_t indent)
{
    std::size_t col = out->size() - (out->rfind('\n') + 1);  // npos + 1 wraps to 0
    for (const std::string& w : words) {
        if (col > indent && col + 1 + w.size() > kWidth) {
            *out += "\n" + std::string(indent, ' ');
            col = indent;
        } else {
            *out += ' ';
            ++col;
        }
        *out += w;
        col += w.size();
    }
    *out += '\n';
}

void print_usage()
{
    std::string text = "usage: it2sim";
    std::vector<std::string> synopsis;
    for (const OptionSpec& o : kOptions) {
        if (o.group == Group::required) {
            synopsis.push_back(spelled(o));
        } else if (o.kind == Kind::choice) {
            synopsis.push_back(std::string("[--") + o.name + " " + o.to.off + "|" + o.to.on + "]");
        } else if (o.group != Group::mode) {
            synopsis.push_back("[" + spelled(o) + "]");
        }
    }
    wrap(&text, synopsis, std::strlen("usage: it2sim "));
    text += std::string(kModes) + "\n" + kDescription + "\n";
    for (const OptionSpec& o : kOptions) {
        // The help in its column, or two spaces after a long option.
        std::string line = "  " + spelled(o);
        line.resize(std::max(line.size() + 1, kHelpColumn - 1), ' ');
        text += line;
        wrap(&text, words_of(o.help), kHelpColumn);
    }
    text += std::string("\n") + kExitStatus;
    std::fputs(text.c_str(), stdout);
}

// For tools that hand the run options on: tools/experiment asks
// `it2sim --list-options`.
void list_options()
{
    nlohmann::json list = nlohmann::json::array();
    for (const OptionSpec& o : kOptions) {
        if (o.group == Group::run) {
            list.push_back({{"name", o.name}, {"metavar", o.metavar ? o.metavar : ""},
                            {"takes_value", o.metavar != nullptr}, {"help", o.help}});
        }
    }
    std::printf("%s\n", list.dump().c_str());
}

// The error line in *err; returns 2, the status of a usage error.
int usage_error(std::string* err, const char* what, const char* arg)
{
    *err = std::string("error: it2sim: ") + what + (arg ? ": " : "") + (arg ? arg : "");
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

bool parse_long(const char* s, double lo, double hi, long long* out)
{
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || static_cast<double>(v) < lo ||
        static_cast<double>(v) > hi) {
        return false;
    }
    *out = v;
    return true;
}

const OptionSpec* find_option(const char* arg)
{
    if (std::strncmp(arg, "--", 2) != 0) {
        return nullptr;
    }
    for (const OptionSpec& o : kOptions) {
        if (std::strcmp(arg + 2, o.name) == 0) {
            return &o;
        }
    }
    return nullptr;
}

// Stores the value v of option o in opt; false if v is missing or refused.
bool set_value(const OptionSpec& o, const char* v, Options* opt)
{
    if (!v) {
        return false;
    }
    const Target& to = o.to;
    switch (o.kind) {
    case Kind::text:
        opt->*to.text = v;
        return true;
    case Kind::integer: {
        long long n = 0;
        if (!parse_long(v, o.lo, o.hi, &n)) {
            return false;
        }
        if (to.count) {
            opt->*to.count = static_cast<int>(n);
        } else {
            opt->*to.wide = static_cast<uint64_t>(n);
        }
        return true;
    }
    case Kind::real:
        return parse_double(v, o.lo, o.hi, &(opt->*to.real));
    case Kind::choice:
        if (std::strcmp(v, to.on) != 0 && std::strcmp(v, to.off) != 0) {
            return false;
        }
        opt->*to.flag = std::strcmp(v, to.on) == 0;
        return true;
    case Kind::flag:
    case Kind::action:
        break;
    }
    return false;
}

int value_error(const OptionSpec& o, const char* v, std::string* err)
{
    const std::string name = std::string("--") + o.name;
    if (o.kind == Kind::text) {
        return usage_error(err, "missing value after", name.c_str());
    }
    std::string what = name + " needs ";
    if (o.kind == Kind::choice) {
        what += std::string(o.to.off) + " or " + o.to.on;
    } else {
        what += o.needs;
    }
    // A choice reads an empty word as none given.
    const bool none = !v || (o.kind == Kind::choice && *v == '\0');
    return usage_error(err, (what + ", got").c_str(), none ? "nothing" : v);
}

// argv[first..argc) into opt: 0 to go on, 1 after --help or an action
// (done, exit 0), 2 with the error line in *err. Without `modes`, the
// mode options (--help, --check, ...) are refused as unknown.
int parse(int argc, const char* const* argv, int first, bool modes, Options* opt,
          std::string* err)
{
    for (int i = first; i < argc; ++i) {
        const char* a = argv[i];
        if (modes && (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0)) {
            print_usage();
            return 1;
        }
        const OptionSpec* o = find_option(a);
        if (!o || (!modes && o->group == Group::mode)) {
            return usage_error(err, "unknown argument", a);
        }
        if (o->kind == Kind::action) {
            o->to.action();
            return 1;
        }
        if (o->kind == Kind::flag) {
            opt->*o->to.flag = true;
            continue;
        }
        const char* v = i + 1 < argc ? argv[++i] : nullptr;
        if (!set_value(*o, v, opt)) {
            return value_error(*o, v, err);
        }
    }
    for (const OptionSpec& o : kOptions) {
        if (o.group == Group::required && (opt->*o.to.text).empty()) {
            return usage_error(err, (spelled(o) + " is required").c_str(), nullptr);
        }
    }
    return 0;
}

}  // namespace

int parse_options(int argc, char** argv, Options* opt)
{
    std::string err;
    const int r = parse(argc, argv, 1, true, opt, &err);
    if (r == 2) {
        std::fprintf(stderr, "%s\ntry 'it2sim --help'\n", err.c_str());
    }
    return r == 0 ? -1 : r == 1 ? 0 : 2;
}

bool parse_run_options(int argc, const char* const* argv, Options* opt, std::string* err)
{
    return parse(argc, argv, 0, false, opt, err) == 0;
}

}  // namespace it2sim
