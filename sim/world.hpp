// The Box2D world: owns the b2World, the border walls and the obstacles.
// Nothing is ever stepped: the world serves ray casts and distance queries,
// and the robot's kinematic body is placed by hand (see robot.hpp).
#pragma once

#include <utility>
#include <vector>

#include <box2d/box2d.h>

#include "map.hpp"

namespace it2sim {

class World {
public:
    // Walls: static boxes kWallThickness thick lying outside the world,
    // their inner faces exactly on the border lines x = 0, x = width,
    // y = 0, y = height.
    static constexpr float kWallThickness = 0.5f;  // metres

    explicit World(const Map& map);
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    // Distance from p to the nearest obstacle or wall surface, metres; 0
    // when p is inside one. obstacle: its index in Map::obstacles, or -1
    // for a wall.
    struct Nearest {
        double distance_m = 0.0;
        int obstacle = -1;
    };
    Nearest nearest(Point p) const;

    // Fraction in [0, 1] along from -> to of the first obstacle or wall
    // surface the segment enters, 1 when none.
    double ray_fraction(Point from, Point to) const;

private:
    void add(const b2Shape& shape, int obstacle);

    b2World world_;
    b2Body* ground_ = nullptr;            // static: every wall and obstacle fixture
    std::vector<b2Fixture*> fixtures_;    // owned by world_
    std::vector<int> owner_;              // obstacle index per fixture, -1 = wall
    std::vector<b2AABB> boxes_;           // each fixture's bounding box, skin included
    // nearest()'s work list: (lower bound, fixture), kept to spare an
    // allocation per call.
    mutable std::vector<std::pair<float, size_t>> order_;
};

// Throws MapError when the start disc (radius robot_radius) overlaps an
// obstacle or wall, when the goal lies inside an obstacle, or when the
// start is already within goal_radius of the goal.
void check_placement(const Map& map, const World& world, double robot_radius,
                     double goal_radius);

}  // namespace it2sim
