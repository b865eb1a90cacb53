// it2sim: the Box2D simulator of it2nav. See docs/simulator.md.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "actuators.hpp"
#include "config.hpp"
#include "link.hpp"
#include "map.hpp"
#include "options.hpp"
#include "record.hpp"
#include "robot.hpp"
#include "sensors.hpp"
#include "simulation.hpp"
#include "world.hpp"

using namespace it2sim;

namespace {

void report_refusals(const Link& link)
{
    const Refusals& r = link.refusals();
    if (r.undecodable + r.bad_speed + r.bad_reward > 0) {
        std::fprintf(stderr,
                     "warning: it2sim: refused motor commands: %ld undecodable, %ld bad wheel "
                     "speed, %ld non-finite reward\n",
                     r.undecodable, r.bad_speed, r.bad_reward);
    }
}

int run_main(int argc, char** argv)
{
    Options opt;
    const int parsed = parse_options(argc, argv, &opt);
    if (parsed >= 0) {
        return parsed;
    }

    Map map;
    std::unique_ptr<World> world;
    try {
        map = load_map(opt.map_path);
        world = std::make_unique<World>(map);
        check_placement(map, *world, Robot::kRadius, Simulation::kGoalRadius);
    } catch (const MapError& e) {
        std::fprintf(stderr, "error: %s: %s%s%s\n", opt.map_path.c_str(), e.where().c_str(),
                     e.where().empty() ? "" : ": ", e.what());
        return 2;
    }
    if (opt.print_config) {
        std::printf("%s\n", config_json(opt).c_str());
        return 0;
    }
    if (opt.check) {
        std::printf("%s: ok: \"%s\", %g x %g m, %zu obstacles\n", opt.map_path.c_str(),
                    map.name.c_str(), map.width, map.height, map.obstacles.size());
        return 0;
    }

    Robot robot(*world, map.start);
    RangeSensor sensor(*world, SensorErrors{opt.noise, opt.dropout}, opt.seed,
                       opt.range_from_centre);
    Actuators actuators(opt.actuator_noise, opt.seed);
    Link link(opt.lcm_url);
    if (!link.good()) {
        std::fprintf(stderr, "error: it2sim: cannot open LCM provider '%s' (try tools/lcm-net)\n",
                     opt.lcm_url.c_str());
        return 1;
    }
    Simulation sim(opt, map, robot, sensor, actuators, link);
    int status = sim.run();
    report_refusals(link);

    if (!opt.out_path.empty()) {
        const RunInfo info{opt.map_path, opt.seed, opt.noise, opt.actuator_noise, opt.dropout,
                           opt.max_steps};
        if (!write_report(opt.out_path, info, sim.record())) {
            std::fprintf(stderr, "error: it2sim: cannot write %s: %s\n", opt.out_path.c_str(),
                         std::strerror(errno));
            return status != 0 ? status : 1;
        }
    }
    return status;
}

}  // namespace

int main(int argc, char** argv)
{
    try {
        return run_main(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: it2sim: %s\n", e.what());
        return 1;
    }
}
