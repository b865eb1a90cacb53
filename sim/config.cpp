#include "config.hpp"

#include <nlohmann/json.hpp>

#include "robot.hpp"
#include "sensors.hpp"
#include "simulation.hpp"
#include "version.hpp"

namespace it2sim {

std::string config_json(const Options& opt)
{
    nlohmann::json c;
    c["version"] = kVersion;
    c["episodes"] = opt.episodes;
    c["seed"] = opt.seed;
    c["noise"] = opt.noise;
    c["actuator_noise"] = opt.actuator_noise;
    c["dropout"] = opt.dropout;
    c["range_origin"] = opt.range_from_centre ? "centre" : "surface";
    c["max_steps"] = opt.max_steps;
    c["eval_every"] = opt.eval_every;
    c["peer_timeout_s"] = opt.peer_timeout_s;
    c["constants"] = {
        {"dt_s", Simulation::kDt},
        {"goal_radius_m", Simulation::kGoalRadius},
        {"resend_s", Simulation::kResendS},
        {"beams", RangeSensor::kBeams},
        {"beam_fan_deg", HAL_BEAM_FAN_DEG},
        {"range_max_m", RangeSensor::kRange},
        {"robot_radius_m", Robot::kRadius},
        {"wheel_base_m", Robot::kWheelBase},
        {"max_substep_m", Robot::kMaxSubstep},
    };
    return c.dump();
}

}  // namespace it2sim
