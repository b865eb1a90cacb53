#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <box2d/b2_distance.h>

namespace it2sim {

namespace {

b2Vec2 vec(Point p)
{
    return {static_cast<float>(p.x), static_cast<float>(p.y)};
}

class ClosestHit : public b2RayCastCallback {
public:
    float ReportFixture(b2Fixture*, const b2Vec2&, const b2Vec2&, float fraction) override
    {
        fraction_ = fraction;
        return fraction;  // clip: later reports can only be closer
    }

    float fraction() const { return fraction_; }

private:
    float fraction_ = 1.0f;
};

}  // namespace

World::World(const Map& map) : world_(b2Vec2(0.0f, 0.0f))
{
    b2BodyDef def;
    def.type = b2_staticBody;
    ground_ = world_.CreateBody(&def);

    const float w = static_cast<float>(map.width), h = static_cast<float>(map.height);
    const float t = kWallThickness;
    b2PolygonShape wall;
    // Bottom and top span the corners too, so the border is closed.
    wall.SetAsBox(w / 2 + t, t / 2, b2Vec2(w / 2, -t / 2), 0.0f);
    add(wall, -1);
    wall.SetAsBox(w / 2 + t, t / 2, b2Vec2(w / 2, h + t / 2), 0.0f);
    add(wall, -1);
    wall.SetAsBox(t / 2, h / 2, b2Vec2(-t / 2, h / 2), 0.0f);
    add(wall, -1);
    wall.SetAsBox(t / 2, h / 2, b2Vec2(w + t / 2, h / 2), 0.0f);
    add(wall, -1);

    for (size_t i = 0; i < map.obstacles.size(); ++i) {
        const Obstacle& o = map.obstacles[i];
        const int index = static_cast<int>(i);
        if (o.type == Obstacle::Type::box) {
            b2PolygonShape box;
            box.SetAsBox(static_cast<float>(o.w / 2), static_cast<float>(o.h / 2), vec(o.centre),
                         static_cast<float>(o.angle));
            add(box, index);
        } else if (o.type == Obstacle::Type::circle) {
            b2CircleShape circle;
            circle.m_p = vec(o.centre);
            circle.m_radius = static_cast<float>(o.r);
            add(circle, index);
        } else {
            std::vector<b2Vec2> pts;
            for (const Point& p : o.points) {
                pts.push_back(vec(p));
            }
            b2PolygonShape poly;
            poly.Set(pts.data(), static_cast<int32>(pts.size()));
            add(poly, index);
        }
    }
}

void World::add(const b2Shape& shape, int obstacle)
{
    fixtures_.push_back(ground_->CreateFixture(&shape, 0.0f));
    owner_.push_back(obstacle);
    b2AABB box;
    shape.ComputeAABB(&box, ground_->GetTransform(), 0);
    boxes_.push_back(box);
}

namespace {

// Distance from p to box: never more than to anything inside it.
float box_distance(const b2AABB& box, const b2Vec2& p)
{
    const float dx = std::max({box.lowerBound.x - p.x, 0.0f, p.x - box.upperBound.x});
    const float dy = std::max({box.lowerBound.y - p.y, 0.0f, p.y - box.upperBound.y});
    return std::sqrt(dx * dx + dy * dy);
}

// A fixture whose box is this much farther than the nearest distance found
// is not measured: far more than b2Distance's error, so the answer is the
// one measuring every fixture gives, bit for bit.
constexpr float kCullMarginM = 1e-3f;

}  // namespace

// The fixtures nearest by their boxes first, and b2Distance (GJK, the hot
// spot of a move: it runs for every sub-step) only for those whose box is
// nearer than the best distance so far. Ties go to the lower fixture
// index, as a scan in index order with a strict < gives them.
World::Nearest World::nearest(Point p) const
{
    const b2Vec2 point = vec(p);
    order_.clear();
    for (size_t i = 0; i < fixtures_.size(); ++i) {
        order_.emplace_back(box_distance(boxes_[i], point), i);
    }
    std::sort(order_.begin(), order_.end());

    b2DistanceInput in;
    in.proxyA.Set(&point, 1, 0.0f);
    in.transformA.SetIdentity();
    in.transformB = ground_->GetTransform();
    in.useRadii = true;
    Nearest best;
    best.distance_m = std::numeric_limits<double>::infinity();
    size_t best_index = fixtures_.size();
    for (const auto& [bound, i] : order_) {
        if (bound > best.distance_m + kCullMarginM) {
            break;  // sorted: every box after this one is farther still
        }
        const b2Shape* shape = fixtures_[i]->GetShape();
        in.proxyB.Set(shape, 0);
        // Box2D pads polygons with a skin of b2_polygonRadius (1 cm) for
        // its solver; drop it so distances match the map's geometry and the
        // ray casts, which ignore the skin.
        if (shape->GetType() == b2Shape::e_polygon) {
            in.proxyB.m_radius = 0.0f;
        }
        b2SimplexCache cache;
        cache.count = 0;
        b2DistanceOutput out;
        b2Distance(&out, &cache, &in);
        if (out.distance < best.distance_m || (out.distance == best.distance_m && i < best_index)) {
            best.distance_m = out.distance;
            best.obstacle = owner_[i];
            best_index = i;
        }
    }
    return best;
}

double World::ray_fraction(Point from, Point to) const
{
    ClosestHit hit;
    world_.RayCast(&hit, vec(from), vec(to));
    return hit.fraction();
}

namespace {

std::string what_is(int obstacle)
{
    return obstacle < 0 ? "a wall" : "obstacles[" + std::to_string(obstacle) + "]";
}

}  // namespace

void check_placement(const Map& map, const World& world, double robot_radius,
                     double goal_radius)
{
    const Point start{map.start.x, map.start.y};
    const World::Nearest s = world.nearest(start);
    if (s.distance_m < robot_radius) {
        std::ostringstream reason;
        reason << "the robot disc (radius " << robot_radius << " m) overlaps " << what_is(s.obstacle);
        throw MapError("start", reason.str());
    }
    const World::Nearest g = world.nearest(map.goal);
    if (g.distance_m <= 0.0) {
        throw MapError("goal", "inside " + what_is(g.obstacle));
    }
    if (distance(start, map.goal) <= goal_radius) {
        throw MapError("goal", "within the goal radius of the start");
    }
}

}  // namespace it2sim
