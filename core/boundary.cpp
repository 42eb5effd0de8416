#include "boundary.hpp"

namespace pb {

const char* to_string(BoxSide side) {
    switch (side) {
        case BoxSide::Left: return "left";
        case BoxSide::Right: return "right";
        case BoxSide::Floor: return "floor";
        default: return "ceiling";
    }
}

namespace {
bool side_moves(const SideParams& side) {
    return side.surface_speed != 0.0 || (side.amplitude != 0.0 && side.frequency != 0.0);
}
bool side_vibrates(const SideParams& side) { return side.amplitude != 0.0 && side.frequency != 0.0; }
bool obstacle_moves(const WallParams& w) {
    return w.velocity != Vec2::Zero() || w.surface_speed != 0.0 || (w.amplitude != Vec2::Zero() && w.frequency != 0.0);
}
// A path that crosses a segment's line this close beyond an end point (as a
// fraction of its length) still counts as through it: a centre that slips
// between two segments at their shared vertex by round-off is caught.
constexpr double kCrossingSlack = 1e-9;
}  // namespace

bool has_moving_walls(const Scene& scene) {
    if (scene.box.boundary == Boundary::Walls)
        for (const SideParams* side : {&scene.box.left, &scene.box.right, &scene.box.floor, &scene.box.ceiling})
            if (side->kind == SideKind::Wall && side_moves(*side)) return true;
    for (const WallParams& w : scene.walls)
        if (obstacle_moves(w)) return true;
    return false;
}

void BoundaryModel::build(const Scene& scene, double t) {
    width_ = scene.box.width;
    height_ = scene.box.height;
    // periodicity per axis, from the sides' kinds (box.boundary sets their default)
    periodic_x_ = scene.box.periodic_x();
    periodic_y_ = scene.box.periodic_y();
    report_walls_ = !(periodic_x_ && periodic_y_) && scene.box.wall_model == WallModel::Report;
    lees_edwards_ = scene.box.boundary == Boundary::LeesEdwards;
    shear_velocity_ = lees_edwards_ ? scene.box.shear_rate * height_ : 0.0;
    shear_offset_ = 0.0;
    walls_.clear();
    box_sides_ = false;
    moving_ = moving_planes_ = false;
    for (auto& k : side_element_) k = -1;
    side_params_[0] = scene.box.left;
    side_params_[1] = scene.box.right;
    side_params_[2] = scene.box.floor;
    side_params_[3] = scene.box.ceiling;
    plane_[0] = 0.0;
    plane_[1] = width_;
    plane_[2] = 0.0;
    plane_[3] = height_;
    // the sides of the walled axes, in the order of physics.md 3.1's table
    open_sides_ = false;
    auto add_side = [&](BoxSide side) {
        const SideParams& params = side_params_[static_cast<int>(side)];
        // an open side is no wall element: particles cross it and leave (open_boundaries.hpp)
        if (params.kind == SideKind::Open) {
            open_sides_ = true;
            return;
        }
        WallElement w;
        w.kind = WallElement::Kind::BoxSide;
        w.side = side;
        w.restitution = params.restitution.value_or(scene.collision.wall_restitution);
        w.friction = params.friction.value_or(scene.collision.wall_friction);
        w.surface_speed = params.surface_speed;
        w.moving = side_moves(params);
        moving_ |= w.moving;
        moving_planes_ |= side_vibrates(params);
        side_element_[static_cast<int>(side)] = static_cast<std::int32_t>(walls_.size());
        box_sides_ = true;
        walls_.push_back(w);
    };
    if (!periodic_x_) {
        add_side(BoxSide::Left);
        add_side(BoxSide::Right);
    }
    if (!periodic_y_) {
        add_side(BoxSide::Floor);
        add_side(BoxSide::Ceiling);
    }
    // the obstacles: each a chain of segments (physics.md 10.1)
    first_obstacle_ = walls_.size();
    obstacles_ = scene.walls;
    base_.clear();
    for (std::size_t o = 0; o < obstacles_.size(); ++o) {
        const WallParams& params = obstacles_[o];
        const auto& p = params.points;
        const bool closed = params.kind == WallShape::Polygon && p.size() >= 3;
        const std::size_t n = p.size();
        const std::size_t segments = params.kind == WallShape::Segment ? std::min<std::size_t>(n, 2) / 2
                                     : closed                          ? n
                                                                       : (n >= 2 ? n - 1 : 0);
        for (std::size_t i = 0; i < segments; ++i) {
            WallElement w;
            w.kind = WallElement::Kind::Segment;
            w.obstacle = static_cast<std::int32_t>(o);
            w.restitution = params.restitution.value_or(scene.collision.wall_restitution);
            w.friction = params.friction.value_or(scene.collision.wall_friction);
            w.thickness = params.thickness;
            w.surface_speed = params.surface_speed;
            w.moving = obstacle_moves(params);
            moving_ |= w.moving;
            w.has_prev = closed || i > 0;
            w.has_next = closed || i + 1 < segments;
            SegmentBase base;
            base.a = p[i];
            base.b = p[(i + 1) % n];
            base.next = w.has_next ? p[(i + 2) % n] : base.b;
            walls_.push_back(w);
            base_.push_back(base);
        }
    }
    place(t, false);
    if (lees_edwards_) shear_offset_ = sheared_image_offset(t);
}

void BoundaryModel::move_to(double t) {
    if (moving_) place(t, true);
    if (lees_edwards_) shear_offset_ = sheared_image_offset(t);
}

double BoundaryModel::sheared_image_offset(double t) const {
    // fmod is exact: the offset stays in [0, width) however long the run
    double offset = std::fmod(shear_velocity_ * t, width_);
    if (offset < 0.0) offset += width_;
    return offset >= width_ ? 0.0 : offset;
}

void BoundaryModel::place(double t, bool record_shift) {
    for (int side = 0; side < 4; ++side) {
        if (side_element_[side] < 0) continue;
        WallElement& w = walls_[side_element_[side]];
        if (!w.moving) continue;
        const SideParams& params = side_params_[side];
        const BoxSide s = static_cast<BoxSide>(side);
        if (side_vibrates(params)) {
            // the displacement is towards the inside of the box
            const double inward = side_displacement(params, t);
            plane_[side] = s == BoxSide::Left ? inward : s == BoxSide::Right ? width_ - inward
                         : s == BoxSide::Floor ? inward : height_ - inward;
        }
        w.point_velocity = -side_normal(s) * (side_vibrates(params) ? side_velocity(params, t) : 0.0) +
                           side_tangent(s) * params.surface_speed;
    }
    for (std::size_t k = first_obstacle_; k < walls_.size(); ++k) {
        WallElement& w = walls_[k];
        const SegmentBase& base = base_[k - first_obstacle_];
        const WallParams& params = obstacles_[w.obstacle];
        const Vec2 shift = w.moving ? wall_displacement(params, t) : Vec2(Vec2::Zero());
        const Vec2 a = base.a + shift;
        w.step_shift = record_shift ? Vec2(a - w.a) : Vec2(Vec2::Zero());
        w.a = a;
        w.b = base.b + shift;
        w.next = base.next + shift;
        w.lo = w.a.cwiseMin(w.b) - Vec2::Constant(w.thickness);
        w.hi = w.a.cwiseMax(w.b) + Vec2::Constant(w.thickness);
        if (w.moving) {
            const Vec2 d = w.b - w.a;
            const double len = d.norm();
            w.point_velocity = wall_velocity(params, t) + (len > 0.0 ? Vec2(d * (params.surface_speed / len))
                                                                     : Vec2(Vec2::Zero()));
        }
    }
}

bool BoundaryModel::segment_contact(std::size_t k, const Vec2& x_prev, const Vec2& x, double r,
                                    WallGap& out) const {
    const WallElement& w = walls_[k];
    const double reach = r + w.thickness;  // centre-to-core distance at contact, m
    const Vec2 d = w.b - w.a;
    const double len2 = d.squaredNorm();
    const Vec2 start = x_prev + w.step_shift;  // the start of the step in the segment's frame
    double s = 0.0;                            // the nearest point's fraction along a -> b
    Vec2 m = Vec2(0.0, 1.0);                   // the left unit normal
    double side_now = 0.0;
    if (len2 > 0.0) {
        const double len = std::sqrt(len2);
        m = Vec2(-d.y() / len, d.x() / len);
        side_now = m.dot(x - w.a);
        const double side_start = m.dot(start - w.a);
        if ((side_start >= 0.0) != (side_now >= 0.0)) {
            // the centre's path crossed the segment's line: through the segment
            // itself? Then it is pushed back to the side it came from.
            const double lambda = side_start / (side_start - side_now);
            const double crossing = (start + (x - start) * lambda - w.a).dot(d) / len2;
            if (crossing >= -kCrossingSlack && crossing <= 1.0 + kCrossingSlack) {
                const double sigma = side_start >= 0.0 ? 1.0 : -1.0;
                out.normal = m * -sigma;
                out.gap = sigma * side_now - reach;
                return true;
            }
        }
        s = (x - w.a).dot(d) / len2;
        if (s > 0.0 && s < 1.0) {
            // the interior: the segment's own normal (a sloping floor)
            const double gap = std::abs(side_now) - reach;
            if (gap >= 0.0) return false;
            out.normal = side_now >= 0.0 ? Vec2(-m) : m;
            out.gap = gap;
            return true;
        }
        if (s <= 0.0 && w.has_prev) return false;  // the vertex a belongs to the previous segment
        if (s >= 1.0 && w.has_next) {
            const Vec2 e = w.next - w.b;
            const double s_next = (x - w.b).dot(e) / e.squaredNorm();
            if (s_next > 0.0 && s_next < 1.0) return false;  // the next segment's interior contact
        }
    }
    // an end point: a corner of infinite mass, the normal towards it
    const Vec2 to_corner = (s >= 1.0 ? w.b : w.a) - x;
    const double dist = to_corner.norm();
    const double gap = dist - reach;
    if (gap >= 0.0) return false;
    out.normal = dist > 0.0 ? Vec2(to_corner / dist) : Vec2(side_now >= 0.0 ? Vec2(-m) : m);
    out.gap = gap;
    return true;
}

}  // namespace pb
