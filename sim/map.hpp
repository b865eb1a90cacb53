// The map file: a rectangular world [0, width] x [0, height] with walls on
// its border, a start pose, a goal point and static obstacles. Format and
// rules: docs/simulator.md.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "geometry.hpp"

namespace it2sim {

struct Obstacle {
    enum class Type { box, circle, polygon };
    Type type = Type::box;
    Point centre;               // box and circle centre, metres
    double w = 0.0, h = 0.0;    // box full sizes, metres, > 0
    double angle = 0.0;         // box rotation, radians, CCW
    double r = 0.0;             // circle radius, metres, > 0
    std::vector<Point> points;  // polygon vertices, convex, 3..8, any winding
};

struct Map {
    std::string name;
    double width = 0.0;   // metres
    double height = 0.0;  // metres
    Pose start;
    Point goal;
    std::vector<Obstacle> obstacles;
};

// A map file that cannot be used. where() is the offending field
// ("obstacles[2].points") or "line N" for a JSON syntax error.
class MapError : public std::runtime_error {
public:
    MapError(std::string where, const std::string& reason)
        : std::runtime_error(reason), where_(std::move(where)) {}
    const std::string& where() const { return where_; }

private:
    std::string where_;
};

constexpr int kMaxPolygonPoints = 8;     // Box2D's b2_maxPolygonVertices
constexpr double kMaxWorldSize = 1000.0;  // metres: Box2D works in float
constexpr double kMinEdge = 0.01;         // metres: Box2D welds closer points

// Reads and checks a map file: JSON syntax, keys, types, sizes, polygon
// shape, start and goal inside the world. Throws MapError. Overlap of the
// start or goal with obstacles needs the geometry: check_placement().
Map load_map(const std::string& path);

}  // namespace it2sim
