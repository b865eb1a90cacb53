// The robot's constants as the simulator sees them: compiled with
// it2sim's headers and flags (mk/sim.mk's SIM_CXXFLAGS) and linked with
// its objects, printed one `NAME value` a line (%.17g: doubles read back
// exactly) for tests/consts/check_consts.py, which compares them with
// hal.h's robot block as tools/it2lab/common/robot.py reads it.
#include <cstdio>

#include "robot.hpp"
#include "sensors.hpp"
#include "simulation.hpp"

using it2sim::RangeSensor;
using it2sim::Robot;
using it2sim::Simulation;

int main()
{
    std::printf("Robot::kRadius %.17g\n", Robot::kRadius);
    std::printf("Robot::kWheelBase %.17g\n", Robot::kWheelBase);
    std::printf("RangeSensor::kRange %.17g\n", RangeSensor::kRange);
    std::printf("RangeSensor::kBeams %d\n", RangeSensor::kBeams);
    for (int i = 0; i < RangeSensor::kBeams; i++) {
        std::printf("RangeSensor::beam_angle(%d) %.17g\n", i, RangeSensor::beam_angle(i));
    }
    std::printf("Simulation::kDt %.17g\n", Simulation::kDt);
    std::printf("Simulation::kGoalRadius %.17g\n", Simulation::kGoalRadius);
    std::printf("Simulation::kDtMicros %lld\n", static_cast<long long>(Simulation::kDtMicros));
    return 0;
}
