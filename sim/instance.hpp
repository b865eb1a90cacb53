// One simulator: a map, its world, the robot, its sensor and wheels, and
// the episode loop over them, owned in this one place (the Box2D objects
// live in World). The it2sim program and the library (include/it2sim.h)
// both make theirs here.
#pragma once

#include <memory>
#include <string>

#include "actuators.hpp"
#include "map.hpp"
#include "options.hpp"
#include "record.hpp"
#include "robot.hpp"
#include "sensors.hpp"
#include "simulation.hpp"
#include "world.hpp"

namespace it2sim {

class Instance {
public:
    // Loads and checks opt.map_path. nullptr on a bad map, with the line
    // it2sim prints for it in *err ("error: FILE: where: why").
    static std::unique_ptr<Instance> create(const Options& opt, std::string* err);

    Instance(const Instance&) = delete;
    Instance& operator=(const Instance&) = delete;

    const Options& options() const { return opt_; }
    const Map& map() const { return map_; }
    RunInfo run_info() const;  // what --out records of the settings
    Simulation& sim() { return *sim_; }
    const Simulation& sim() const { return *sim_; }

private:
    Instance(const Options& opt, Map map);

    // Declared in the order they are built: each refers to those above it.
    Options opt_;
    Map map_;
    std::unique_ptr<World> world_;
    std::unique_ptr<Robot> robot_;
    std::unique_ptr<RangeSensor> sensor_;
    std::unique_ptr<Actuators> actuators_;
    std::unique_ptr<Simulation> sim_;
};

}  // namespace it2sim
