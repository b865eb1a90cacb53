#include "instance.hpp"

namespace it2sim {

std::unique_ptr<Instance> Instance::create(const Options& opt, std::string* err)
{
    try {
        std::unique_ptr<Instance> inst(new Instance(opt, load_map(opt.map_path)));
        check_placement(inst->map_, *inst->world_, Robot::kRadius, Simulation::kGoalRadius);
        return inst;
    } catch (const MapError& e) {
        *err = "error: " + opt.map_path + ": " + e.where() + (e.where().empty() ? "" : ": ") +
               e.what();
        return nullptr;
    }
}

Instance::Instance(const Options& opt, Map map) : opt_(opt), map_(std::move(map))
{
    world_ = std::make_unique<World>(map_);
    robot_ = std::make_unique<Robot>(*world_, map_.start);
    sensor_ = std::make_unique<RangeSensor>(*world_, SensorErrors{opt_.noise, opt_.dropout},
                                            opt_.seed, opt_.range_from_centre);
    actuators_ = std::make_unique<Actuators>(opt_.actuator_noise, opt_.seed);
    sim_ = std::make_unique<Simulation>(opt_, map_, *robot_, *sensor_, *actuators_);
}

RunInfo Instance::run_info() const
{
    return RunInfo{opt_.map_path, opt_.seed,    opt_.noise,
                   opt_.actuator_noise, opt_.dropout, opt_.max_steps};
}

}  // namespace it2sim
