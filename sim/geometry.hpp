// Plain 2-D types shared by the simulator: metres and radians, world frame
// x right, y up, angles counter-clockwise from +x.
#pragma once

#include <cmath>

namespace it2sim {

constexpr double kPi = 3.14159265358979323846;

struct Point {
    double x = 0.0;  // metres
    double y = 0.0;  // metres
};

struct Pose {
    double x = 0.0;      // metres
    double y = 0.0;      // metres
    double theta = 0.0;  // heading, radians, counter-clockwise from +x
};

// Angle folded into (-pi, pi].
inline double wrap_angle(double a)
{
    a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
    return a <= -kPi ? a + 2.0 * kPi : a;
}

inline double distance(Point a, Point b)
{
    return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace it2sim
