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

// One element of the boundary a particle collides with. Today every element
// is a box side; the kinds of the next stage (segment, capsule, polyline
// vertex chains, moving and vibrating walls) add their data here and a case
// to BoundaryModel::contact.
struct WallElement {
    enum class Kind : std::int8_t { BoxSide };
    Kind kind = Kind::BoxSide;
    BoxSide side = BoxSide::Floor;  // kind BoxSide
    double restitution = 1.0;       // e_w of impacts on this element
    double friction = 0.0;          // f_w
};

// Particles rest on at most this many wall elements at once (the event-driven
// stepper keeps a bit mask per particle).
constexpr std::size_t kMaxRestingWalls = 8;

class BoundaryModel {
public:
    BoundaryModel() = default;
    explicit BoundaryModel(const Scene& scene) { build(scene); }
    void build(const Scene& scene);

    double width() const { return width_; }    // m
    double height() const { return height_; }  // m
    bool periodic_x() const { return periodic_x_; }
    bool periodic_y() const { return periodic_y_; }
    bool periodic() const { return periodic_x_ || periodic_y_; }
    // The seed's wall rule (box.wall_model = "report") instead of Crowe walls.
    bool report_walls() const { return report_walls_; }

    const std::vector<WallElement>& walls() const { return walls_; }
    std::size_t wall_count() const { return walls_.size(); }

    // Normal towards element k and the gap of a particle at x with radius r.
    WallGap contact(std::size_t k, const Vec2& x, double r) const {
        const WallElement& w = walls_[k];
        return {side_normal(w.side), side_gap(w.side, x, r, width_, height_)};
    }
    // The gap alone.
    double gap(std::size_t k, const Vec2& x, double r) const {
        return side_gap(walls_[k].side, x, r, width_, height_);
    }
    // The contact search of a time step: calls penetrating(k, gap) for every
    // element k the particle penetrates (gap < 0), in element order. The box
    // sides take straight-line arithmetic (four gaps, no switch per side): this
    // runs for every particle every step. Obstacles of the next stage add
    // their loop after it.
    template <class Penetrating>
    void for_each_penetration(const Vec2& x, double r, Penetrating&& penetrating) const {
        if (!box_sides_) return;
        const double gap[4] = {x.x() - r, width_ - r - x.x(), x.y() - r, height_ - r - x.y()};
        for (int side = 0; side < 4; ++side)
            if (gap[side] < 0.0 && side_element_[side] >= 0) penetrating(std::size_t(side_element_[side]), gap[side]);
    }
    Vec2 normal(std::size_t k, const Vec2& /*x*/) const { return side_normal(walls_[k].side); }
    // A particle put exactly at contact with element k.
    void put_at_contact(std::size_t k, Vec2& x, double r) const {
        put_at_side(walls_[k].side, x, r, width_, height_);
    }

    // Separation through the nearest periodic image, axis by axis.
    Vec2 min_image(const Vec2& d) const { return minimum_image(d, width_, height_, periodic_x_, periodic_y_); }
    // A centre wrapped into the box along the periodic axes.
    void wrap(Vec2& x) const {
        if (periodic_x_) wrap_coordinate(x.x(), width_);
        if (periodic_y_) wrap_coordinate(x.y(), height_);
    }
    // A centre moved back along each walled axis so that it is at least
    // `margin` from the walls (margin r: back to contact; 0: inside the box).
    // An axis shorter than 2 margin has no such position: left alone.
    // An open side (physics.md 10.4) holds nothing back: only the wall sides clamp.
    void clamp_to_walls(Vec2& x, double margin) const {
        if (open_sides_) return clamp_to_wall_sides(x, margin);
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
    bool inside(const Vec2& x) const {
        return x.x() >= 0.0 && x.y() >= 0.0 && x.x() <= width_ && x.y() <= height_;
    }

private:
    void clamp_to_wall_sides(Vec2& x, double margin) const {
        auto wall = [&](BoxSide side) { return side_element_[static_cast<int>(side)] >= 0; };
        if (width_ >= 2.0 * margin) {
            if (wall(BoxSide::Left)) x.x() = std::max(x.x(), margin);
            if (wall(BoxSide::Right)) x.x() = std::min(x.x(), width_ - margin);
        }
        if (height_ >= 2.0 * margin) {
            if (wall(BoxSide::Floor)) x.y() = std::max(x.y(), margin);
            if (wall(BoxSide::Ceiling)) x.y() = std::min(x.y(), height_ - margin);
        }
    }

    double width_ = 0.0, height_ = 0.0;
    bool open_sides_ = false;
    bool periodic_x_ = false, periodic_y_ = false;
    bool report_walls_ = false;
    std::vector<WallElement> walls_;
    bool box_sides_ = false;                    // some side of the box is a wall
    std::int32_t side_element_[4] = {-1, -1, -1, -1};  // element of each BoxSide (-1: not a wall)
};

}  // namespace pb
