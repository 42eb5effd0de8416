// The boundary of the simulated region, in one place: which sides are walls
// and which are periodic, the wall elements a particle can touch, and the
// geometry both steppers (time-stepped and event-driven) ask of them.
//
// A wall element is anything a particle meets as an infinite-mass partner
// (physics.md 3.1): today the four sides of the box when box.boundary =
// "walls". Each element carries its own restitution and friction (today all
// from collision.wall_*), so that the obstacles of physics.md 10.1 (segments,
// polylines, capsules), moving walls and belts (10.2: a velocity and a surface
// speed per element) and per-side kinds (wall | open | periodic, 10.4) become
// more elements -- or more kinds of element -- of the same list, answered by
// the same contact(x, r) query, not a second code path. Periodicity is per
// axis; the minimum image and the wrap honour it axis by axis.
//
// Cost: every query is an inline switch on the element kind (no virtual call
// per particle); for a box side the arithmetic is exactly the one the steppers
// did before, so results are the same bit for bit.
#pragma once

#include "scene.hpp"
#include "state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pb {

// The sides of the box [0, W] x [0, H].
enum class BoxSide : std::int8_t { Left, Right, Floor, Ceiling };
const char* to_string(BoxSide side);

// physics.md 3.1 table: the unit normal from a particle towards the wall.
inline Vec2 side_normal(BoxSide side) {
    switch (side) {
        case BoxSide::Left: return Vec2(-1.0, 0.0);
        case BoxSide::Right: return Vec2(1.0, 0.0);
        case BoxSide::Floor: return Vec2(0.0, -1.0);
        default: return Vec2(0.0, 1.0);
    }
}
// The fixed tangent t0 = z x n of the same table.
inline Vec2 side_tangent(BoxSide side) {
    const Vec2 n = side_normal(side);
    return Vec2(-n.y(), n.x());
}
// The axis the side's normal lies along: 0 for x (left, right), 1 for y.
inline int side_axis(BoxSide side) { return side == BoxSide::Left || side == BoxSide::Right ? 0 : 1; }
// The component of a vector along the side's inward normal (away from the
// wall, -n): the rate of change of the gap for a velocity, of its rate for
// an acceleration. Exact (a sign), no multiplication.
inline double along_inward(BoxSide side, const Vec2& v) {
    switch (side) {
        case BoxSide::Left: return v.x();
        case BoxSide::Right: return -v.x();
        case BoxSide::Floor: return v.y();
        default: return -v.y();
    }
}
// The signed gap between the surface of a particle (centre x, radius r) and
// the side: > 0 apart, < 0 penetrating (the overlap is -gap).
inline double side_gap(BoxSide side, const Vec2& x, double r, double width, double height) {
    switch (side) {
        case BoxSide::Left: return x.x() - r;
        case BoxSide::Right: return width - r - x.x();
        case BoxSide::Floor: return x.y() - r;
        default: return height - r - x.y();
    }
}
// The centre put exactly at contact with the side (gap 0), the other
// coordinate untouched.
inline void put_at_side(BoxSide side, Vec2& x, double r, double width, double height) {
    switch (side) {
        case BoxSide::Left: x.x() = r; break;
        case BoxSide::Right: x.x() = width - r; break;
        case BoxSide::Floor: x.y() = r; break;
        default: x.y() = height - r; break;
    }
}

// Minimum image of a separation along one periodic axis of length L: the
// nearest image, |d| <= L/2 (for |d| < 3L/2, which holds for two centres
// inside the box).
inline double minimum_image(double d, double length) {
    if (d > 0.5 * length) return d - length;
    if (d < -0.5 * length) return d + length;
    return d;
}
inline Vec2 minimum_image(Vec2 d, double width, double height, bool periodic_x, bool periodic_y) {
    if (periodic_x) d.x() = minimum_image(d.x(), width);
    if (periodic_y) d.y() = minimum_image(d.y(), height);
    return d;
}
// Lees-Edwards images (physics.md 10.4): the row of images above the box is
// displaced by `offset` (in [0, width)) along x. The separation d = x_j - x_i
// through the nearest image: the nearest row first (|d.y| <= height/2), then
// the nearest image along x on that row.
inline Vec2 minimum_image_sheared(Vec2 d, double width, double height, double offset) {
    if (d.y() > 0.5 * height) {
        d.y() -= height;
        d.x() -= offset;
    } else if (d.y() < -0.5 * height) {
        d.y() += height;
        d.x() += offset;
    }
    // |d.x| < 2 width here: the shifted row can be a whole width away
    d.x() -= width * std::round(d.x() / width);
    return d;
}
// The x velocity of j's nearest image relative to j's own, for a raw
// separation d = x_j - x_i: the row above moves at +shear_velocity.
inline double sheared_image_velocity(double dy, double height, double shear_velocity) {
    return dy > 0.5 * height ? -shear_velocity : dy < -0.5 * height ? shear_velocity : 0.0;
}

// A coordinate wrapped into [0, L) of a periodic axis, whatever its distance
// outside (a tiny negative that rounds up to exactly L is 0). Not finite:
// left so, for the run guard to report.
inline void wrap_coordinate(double& q, double length) {
    if (!(q < 0.0 || q >= length)) return;
    double w = q - length * std::floor(q / length);
    if (w < 0.0 || w >= length) {
        // far outside, the product is inexact; fmod is exact
        w = std::fmod(q, length);
        if (w < 0.0) w += length;
    }
    q = w >= length ? 0.0 : w;
}

// A contact query's answer: the unit normal from the particle towards the
// element and the signed gap (< 0: penetrating by -gap).
struct WallGap {
    Vec2 normal = Vec2::Zero();
    double gap = 0.0;  // m
};

// One element of the boundary a particle collides with: a box side, or one
// segment of a [[wall]] obstacle (physics.md 10.1; a lone segment, or a piece
// of a polyline / polygon chain), possibly thick (a capsule of radius
// `thickness`). Each carries the velocity of its surface points for the
// impulse's relative velocity G = v - V_w - s_w t_w (physics.md 10.2).
struct WallElement {
    enum class Kind : std::int8_t { BoxSide, Segment };
    Kind kind = Kind::BoxSide;
    BoxSide side = BoxSide::Floor;  // kind BoxSide
    double restitution = 1.0;       // e_w of impacts on this element
    double friction = 0.0;          // f_w
    // kind Segment: the end points now (m), the core's thickness (m) and the
    // chain neighbours. A vertex shared by two segments belongs to the one that
    // ends there (its b); the one that starts there (its a) never reports it,
    // so a chain gives one contact per vertex (no ghost collisions).
    Vec2 a = Vec2::Zero(), b = Vec2::Zero();
    double thickness = 0.0;
    bool has_prev = false, has_next = false;  // a is shared with the previous segment, b with the next
    Vec2 next = Vec2::Zero();                 // the next segment's far end (when has_next)
    Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // bounding box, thickness included (m)
    std::int32_t obstacle = -1;               // index into Scene::walls (kind Segment)
    // Motion (physics.md 10.2): the surface point velocity V_w + s_w t_w (m/s),
    // zero for a wall at rest; t_w is the side's t0 (physics.md 3.1 table) or a
    // segment's direction a -> b.
    double surface_speed = 0.0;             // s_w, m/s
    Vec2 point_velocity = Vec2::Zero();     // m/s, at the current time
    Vec2 step_shift = Vec2::Zero();         // how far the element moved in the last step (m)
    bool moving = false;                    // point_velocity may be non-zero
};

// The side of the line through a segment a centre is on: the signed distance
// along the segment's left normal (m).
inline double segment_side(const WallElement& w, const Vec2& x) {
    const Vec2 d = w.b - w.a;
    return (d.x() * (x.y() - w.a.y()) - d.y() * (x.x() - w.a.x())) / d.norm();
}

// Particles rest on at most this many wall elements at once (the event-driven
// stepper keeps a bit mask per particle).
constexpr std::size_t kMaxRestingWalls = 8;

class BoundaryModel {
public:
    BoundaryModel() = default;
    explicit BoundaryModel(const Scene& scene, double t = 0.0) { build(scene, t); }
    // The elements of the scene, the moving ones placed where they are at time
    // t (s), with no step behind them (step_shift zero).
    void build(const Scene& scene, double t = 0.0);
    // Moves the moving elements to where the scene's motion law puts them at
    // time t (s), recording how far each moved (step_shift). Nothing without
    // moving walls.
    void move_to(double t);

    double width() const { return width_; }    // m
    double height() const { return height_; }  // m
    bool periodic_x() const { return periodic_x_; }
    bool periodic_y() const { return periodic_y_; }
    bool periodic() const { return periodic_x_ || periodic_y_; }
    // The seed's wall rule (box.wall_model = "report") instead of Crowe walls.
    bool report_walls() const { return report_walls_; }

    const std::vector<WallElement>& walls() const { return walls_; }
    std::size_t wall_count() const { return walls_.size(); }
    // [[wall]] obstacles are present (elements from first_obstacle() on).
    bool has_obstacles() const { return first_obstacle_ < walls_.size(); }
    std::size_t first_obstacle() const { return first_obstacle_; }
    // Some element moves or has a surface speed (physics.md 10.2).
    bool moving() const { return moving_; }

    // Normal towards box side k and the gap of a particle at x with radius r.
    WallGap contact(std::size_t k, const Vec2& x, double r) const {
        const WallElement& w = walls_[k];
        return {side_normal(w.side), gap(k, x, r)};
    }
    // The gap alone (box sides).
    double gap(std::size_t k, const Vec2& x, double r) const {
        const BoxSide side = walls_[k].side;
        if (!moving_planes_) return side_gap(side, x, r, width_, height_);
        return side == BoxSide::Left || side == BoxSide::Floor ? x[side_axis(side)] - r - plane_[int(side)]
                                                                : plane_[int(side)] - r - x[side_axis(side)];
    }
    // The contact search of a time step: calls penetrating(k, gap) for every
    // element k the particle penetrates (gap < 0), in element order. The box
    // sides take straight-line arithmetic (four gaps, no switch per side): this
    // runs for every particle every step. Obstacles of the next stage add
    // their loop after it.
    template <class Penetrating>
    void for_each_penetration(const Vec2& x, double r, Penetrating&& penetrating) const {
        if (!box_sides_) return;
        if (moving_planes_) {
            // a vibrating side: its plane is where move_to put it
            const double gap[4] = {x.x() - r - plane_[0], plane_[1] - r - x.x(), x.y() - r - plane_[2],
                                   plane_[3] - r - x.y()};
            for (int side = 0; side < 4; ++side)
                if (gap[side] < 0.0 && side_element_[side] >= 0)
                    penetrating(std::size_t(side_element_[side]), gap[side]);
            return;
        }
        const double gap[4] = {x.x() - r, width_ - r - x.x(), x.y() - r, height_ - r - x.y()};
        // most particles touch no side: one well-predicted branch for them
        if (std::min(std::min(gap[0], gap[1]), std::min(gap[2], gap[3])) >= 0.0) return;
        for (int side = 0; side < 4; ++side)
            if (gap[side] < 0.0 && side_element_[side] >= 0) penetrating(std::size_t(side_element_[side]), gap[side]);
    }

    // The contact of a particle of radius r with obstacle segment k
    // (physics.md 10.1), its centre at x now and at x_prev at the start of the
    // step. Swept, so that no centre passes through a segment at any speed or
    // dt: if the centre's path crossed the segment (in the segment's frame),
    // the contact is on the side the centre came from, as deep as it went
    // (out.gap < 0, possibly below -r); otherwise the nearest point: the
    // segment's normal in its interior, the end point's direction at an end
    // (a corner of infinite mass) -- reported only by the segment that owns
    // the vertex, and only when the centre projects onto neither segment's
    // interior, so a chain gives one contact per vertex (a concave corner two
    // interior ones). False when apart (gap >= 0).
    bool segment_contact(std::size_t k, const Vec2& x_prev, const Vec2& x, double r, WallGap& out) const;
    // Calls touching(k, WallGap) for every obstacle segment the particle
    // touches, in element order. A bounding-box test per segment first: the
    // cost is O(segments) cheap tests per particle, right for tens of segments
    // (hundreds would want a grid of segments).
    template <class Touching>
    void for_each_obstacle_contact(const Vec2& x_prev, const Vec2& x, double r, Touching&& touching) const {
        for (std::size_t k = first_obstacle_; k < walls_.size(); ++k) {
            const WallElement& w = walls_[k];
            const Vec2 start = x_prev + w.step_shift;  // the start of the step in the segment's frame
            if (std::max(x.x(), start.x()) + r < w.lo.x() || std::min(x.x(), start.x()) - r > w.hi.x() ||
                std::max(x.y(), start.y()) + r < w.lo.y() || std::min(x.y(), start.y()) - r > w.hi.y())
                continue;
            WallGap contact;
            if (segment_contact(k, x_prev, x, r, contact)) touching(k, contact);
        }
    }
    Vec2 normal(std::size_t k, const Vec2& /*x*/) const { return side_normal(walls_[k].side); }
    // A particle put exactly at contact with element k.
    void put_at_contact(std::size_t k, Vec2& x, double r) const {
        put_at_side(walls_[k].side, x, r, width_, height_);
    }
    // The velocity of element k's surface point under a contact, m/s.
    const Vec2& point_velocity(std::size_t k) const { return walls_[k].point_velocity; }

    // Separation through the nearest periodic image, axis by axis (through
    // the sheared rows with Lees-Edwards images).
    Vec2 min_image(const Vec2& d) const {
        if (lees_edwards_) return minimum_image_sheared(d, width_, height_, shear_offset_);
        return minimum_image(d, width_, height_, periodic_x_, periodic_y_);
    }
    // A centre wrapped into the box along the periodic axes. With Lees-Edwards
    // images a particle leaving through the ceiling comes back through the
    // floor displaced by -offset and slowed by the image velocity (and the
    // reverse), as the image it became.
    // (Without sheared images, for the event-driven stepper, which refuses them.)
    void wrap(Vec2& x) const {
        if (periodic_x_) wrap_coordinate(x.x(), width_);
        if (periodic_y_) wrap_coordinate(x.y(), height_);
    }
    void wrap(Vec2& x, Vec2& v) const {
        if (lees_edwards_ && (x.y() < 0.0 || x.y() >= height_)) {
            const double rows = std::floor(x.y() / height_);
            if (std::isfinite(rows)) {
                x.x() -= rows * shear_offset_;
                v.x() -= rows * shear_velocity_;
            }
        }
        wrap(x);
    }
    // Lees-Edwards images: how far the row above is displaced along x now
    // (m, in [0, width)) and how fast it moves (shear_rate * height, m/s).
    bool lees_edwards() const { return lees_edwards_; }
    double shear_offset() const { return shear_offset_; }
    double shear_velocity() const { return shear_velocity_; }
    // A centre moved back along each walled axis so that it is at least
    // `margin` from the walls (margin r: back to contact; 0: inside the box).
    // An axis shorter than 2 margin has no such position: left alone.
    // An open side (physics.md 10.4) holds nothing back: only the wall sides clamp.
    void clamp_to_walls(Vec2& x, double margin) const {
        // open or vibrating sides: each wall side's plane where it is now
        if (moving_planes_ || open_sides_) return clamp_to_wall_sides(x, margin);
        if (!periodic_x_ && width_ >= 2.0 * margin) x.x() = std::clamp(x.x(), margin, width_ - margin);
        if (!periodic_y_ && height_ >= 2.0 * margin) x.y() = std::clamp(x.y(), margin, height_ - margin);
    }
    // Some side of the box is open (box.<side>.kind = "open").
    bool open_sides() const { return open_sides_; }
    // A centre a round-off outside [0, L) of a periodic axis put back inside.
    void clamp_periodic(Vec2& x) const {
        if (periodic_x_) x.x() = std::clamp(x.x(), 0.0, std::nextafter(width_, 0.0));
        if (periodic_y_) x.y() = std::clamp(x.y(), 0.0, std::nextafter(height_, 0.0));
    }
    // The inside test of the run guard: the centre lies in the closed box.
    // The tolerance is that of the contact models: a time-stepped hard sphere
    // may sink into a wall by up to its radius before the contact pass moves
    // it back (and the report's rule lets centres sit within r of a wall), so
    // only a centre beyond a wall's plane -- or beyond a periodic edge, which
    // the wrap prevents -- is outside.
    // A vibrating side counts where it is now.
    bool inside(const Vec2& x) const {
        if (moving_planes_)
            return x.x() >= std::min(0.0, plane_[0]) && x.y() >= std::min(0.0, plane_[2]) &&
                   x.x() <= std::max(width_, plane_[1]) && x.y() <= std::max(height_, plane_[3]);
        return x.x() >= 0.0 && x.y() >= 0.0 && x.x() <= width_ && x.y() <= height_;
    }

private:
    double sheared_image_offset(double t) const;
    void clamp_to_wall_sides(Vec2& x, double margin) const {
        auto wall = [&](BoxSide side) { return side_element_[static_cast<int>(side)] >= 0; };
        if (plane_[1] - plane_[0] >= 2.0 * margin) {
            if (wall(BoxSide::Left)) x.x() = std::max(x.x(), plane_[0] + margin);
            if (wall(BoxSide::Right)) x.x() = std::min(x.x(), plane_[1] - margin);
        }
        if (plane_[3] - plane_[2] >= 2.0 * margin) {
            if (wall(BoxSide::Floor)) x.y() = std::max(x.y(), plane_[2] + margin);
            if (wall(BoxSide::Ceiling)) x.y() = std::min(x.y(), plane_[3] - margin);
        }
    }

    double width_ = 0.0, height_ = 0.0;
    bool open_sides_ = false;
    bool periodic_x_ = false, periodic_y_ = false;
    bool lees_edwards_ = false;
    double shear_velocity_ = 0.0, shear_offset_ = 0.0;  // m/s, m (Lees-Edwards)
    bool report_walls_ = false;
    std::vector<WallElement> walls_;
    bool box_sides_ = false;                    // some side of the box is a wall
    std::int32_t side_element_[4] = {-1, -1, -1, -1};  // element of each BoxSide (-1: not a wall)
    std::size_t first_obstacle_ = 0;            // elements from here on are obstacle segments
    // motion (physics.md 10.2)
    bool moving_ = false;                       // some element moves or has a surface speed
    bool moving_planes_ = false;                // some box side vibrates: its plane is plane_
    double plane_[4] = {0.0, 0.0, 0.0, 0.0};    // where each side's plane is now (x or y, m)
    SideParams side_params_[4];                 // the scene's sides, in BoxSide order
    std::vector<WallParams> obstacles_;         // the scene's [[wall]] entries
    struct SegmentBase {
        Vec2 a, b, next;  // at the scene position (displacement zero), m
    };
    std::vector<SegmentBase> base_;             // per obstacle element (index k - first_obstacle_)
    void place(double t, bool record_shift);
};

// The scene has a moving wall: a box side or an obstacle with a velocity, a
// surface speed or an oscillation (physics.md 10.2).
bool has_moving_walls(const Scene& scene);

}  // namespace pb
