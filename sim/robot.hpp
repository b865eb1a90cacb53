// The robot: a disc on differential drive, moved along exact arcs and
// tested against the world geometrically (World::nearest). It is not a
// Box2D body: a body placed and never stepped would grow Box2D's
// broad-phase move buffer by every move, for ever (seen in `make soak`).
#pragma once

#include "hal.h"  // the robot's constants, shared with the firmware and tools
#include "geometry.hpp"
#include "world.hpp"

namespace it2sim {

// What one control step did.
struct Move {
    bool collision = false;     // the disc overlapped an obstacle or wall; stopped there
    bool goal_reached = false;  // the centre came within the goal radius; stopped there
    double v_mps = 0.0;         // forward speed, from the wheel speeds driven
    double omega_radps = 0.0;   // turn rate, CCW positive, from the wheel speeds driven
    double length_m = 0.0;      // path length of the centre over the step
    double min_clearance_m = 0.0;  // smallest surface-to-obstacle distance over the step
};

class Robot {
public:
    static constexpr double kRadius = HAL_ROBOT_RADIUS_M;     // metres
    static constexpr double kWheelBase = HAL_WHEEL_BASE_M;  // metres
    static constexpr double kMaxSubstep = 0.02;  // metres of travel per collision test
    static constexpr int kMinSubsteps = 10;

    Robot(World& world, const Pose& start);
    Robot(const Robot&) = delete;
    Robot& operator=(const Robot&) = delete;

    void place(Pose p);
    const Pose& pose() const { return pose_; }

    // Distance from the body surface to the nearest obstacle or wall,
    // metres; negative when overlapping (down to -kRadius).
    double clearance() const;

    // Holds wheel speeds left/right (m/s) for dt seconds along the exact
    // arc, tested in sub-steps of at most kMaxSubstep (and at least
    // kMinSubsteps); stops at the first sub-step that collides or reaches
    // the goal (collision wins when both).
    Move drive(double left_mps, double right_mps, double dt, Point goal, double goal_radius);

private:
    World& world_;
    Pose pose_;
};

}  // namespace it2sim
