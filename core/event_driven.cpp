#include "event_driven.hpp"

#include "collision.hpp"
#include "forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pb {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// First t >= 0 at which a gap s(t) = s0 + u t + alpha t^2/2 reaches zero while
// decreasing (physics.md 7.4, the same forms for every wall and cell face);
// infinity if never. No root is computed as a difference of nearly equal
// numbers: the approaching root is 2 s0/(-u + sqrt(D)), the returning one
// (u + sqrt(D))/(-alpha), D = u^2 - 2 alpha s0.
double first_gap_zero(double s0, double u, double alpha) {
    if (s0 <= 0.0) {
        // at (or past, by round-off) the surface
        if (u < 0.0) return 0.0;
        if (alpha < 0.0) {
            const double D = std::max(u * u - 2.0 * alpha * s0, 0.0);
            return (u + std::sqrt(D)) / (-alpha);
        }
        return kInf;
    }
    if (alpha < 0.0) {  // pushed towards the surface: always reached
        const double sq = std::sqrt(u * u - 2.0 * alpha * s0);
        return u < 0.0 ? 2.0 * s0 / (-u + sq) : (u + sq) / (-alpha);
    }
    if (u >= 0.0) return kInf;
    if (alpha > 0.0) {  // pulled away: reached only if fast enough
        const double D = u * u - 2.0 * alpha * s0;
        if (D < 0.0) return kInf;
        return 2.0 * s0 / (-u + std::sqrt(D));
    }
    return s0 / (-u);
}

// Real roots of t^3 + a t^2 + b t + c (Numerical Recipes 5.6), polished by
// Newton. Returns how many were written to out.
int cubic_roots(double a, double b, double c, double out[3]) {
    const double Q = (a * a - 3.0 * b) / 9.0;
    const double R = (2.0 * a * a * a - 9.0 * a * b + 27.0 * c) / 54.0;
    int n = 0;
    if (R * R < Q * Q * Q) {
        const double theta = dmath::acos(std::clamp(R / std::sqrt(Q * Q * Q), -1.0, 1.0));
        const double m = -2.0 * std::sqrt(Q);
        out[0] = m * dmath::cos(theta / 3.0) - a / 3.0;
        out[1] = m * dmath::cos((theta + 2.0 * kPi) / 3.0) - a / 3.0;
        out[2] = m * dmath::cos((theta - 2.0 * kPi) / 3.0) - a / 3.0;
        n = 3;
    } else {
        const double A = -std::copysign(dmath::cbrt(std::abs(R) + std::sqrt(R * R - Q * Q * Q)), R);
        const double B = A != 0.0 ? Q / A : 0.0;
        out[0] = (A + B) - a / 3.0;
        n = 1;
    }
    for (int k = 0; k < n; ++k) {
        double t = out[k];
        for (int it = 0; it < 3; ++it) {
            const double p = ((t + a) * t + b) * t + c;
            const double dp = (3.0 * t + 2.0 * a) * t + b;
            if (dp == 0.0) break;
            const double tn = t - p / dp;
            if (!std::isfinite(tn)) break;
            t = tn;
        }
        out[k] = t;
    }
    return n;
}

// First t >= 0 with |p(t)|^2 = s2 while |p| decreases, p(t) = d + w t + A t^2/2,
// given |d|^2 >= s2 (A != 0: the relative motion of a pair with unequal
// accelerations). h(t) = |p|^2 - s2 is a quartic with positive leading
// coefficient; between consecutive zeros of h'/2 = p.p' (a cubic) it is
// monotone, so the first decreasing stretch that reaches zero brackets the
// root, which safeguarded Newton then finds to round-off.
double quartic_contact_time(const Vec2& d, const Vec2& w, const Vec2& A, double s2) {
    auto p_at = [&](double t) { return Vec2(d + t * (w + (0.5 * t) * A)); };
    auto h = [&](double t) { return p_at(t).squaredNorm() - s2; };
    auto g = [&](double t) { return p_at(t).dot(w + t * A); };  // h'/2

    const double A2 = A.squaredNorm();
    double roots[3];
    const int nr = cubic_roots(3.0 * w.dot(A) / A2, 2.0 * (w.squaredNorm() + d.dot(A)) / A2, 2.0 * d.dot(w) / A2,
                               roots);
    double pts[4];
    int np = 0;
    pts[np++] = 0.0;
    std::sort(roots, roots + nr);
    for (int k = 0; k < nr; ++k)
        if (roots[k] > 0.0 && std::isfinite(roots[k])) pts[np++] = roots[k];

    // a natural time scale, for the open last stretch
    const double length = std::sqrt(std::max(d.squaredNorm(), s2)), accel = std::sqrt(A2);
    const double scale = std::sqrt(length / accel) + length / std::max(w.norm(), std::sqrt(length * accel));
    for (int k = 0; k < np; ++k) {
        const double lo = pts[k];
        double hi = k + 1 < np ? pts[k + 1] : kInf;
        if (std::isinf(hi)) {
            // after the last critical point h increases; round-off in the cubic
            // could hide one, so look, and grow the stretch if it decreases
            double probe = lo + std::max(scale, lo);
            if (!(g(probe) < 0.0) && !(g(0.5 * (lo + probe)) < 0.0)) return kInf;
            hi = probe;
            for (int it = 0; it < 200 && g(hi) < 0.0 && h(hi) > 0.0; ++it) hi *= 2.0;
        } else if (!(g(0.5 * (lo + hi)) < 0.0)) {
            continue;  // increasing stretch
        }
        const double hlo = h(lo);
        if (hlo <= 0.0) return lo;
        if (h(hi) > 0.0) continue;
        // h(a) > 0 >= h(b): safeguarded Newton
        double a = lo, b = hi, t = lo;
        for (int it = 0; it < 200; ++it) {
            const double dh = 2.0 * g(t);
            double tn = dh != 0.0 ? t - h(t) / dh : 0.5 * (a + b);
            if (!(tn > a && tn < b)) tn = 0.5 * (a + b);
            t = tn;
            if (h(t) > 0.0) a = t;
            else b = t;
            if (b - a <= 4.0 * kEps * b) break;
        }
        return a;
    }
    return kInf;
}

// Time from now until the pair's next contact (relative motion d + w t + A t^2/2,
// contact distance sigma), infinity if none.
double contact_time(const Vec2& d, const Vec2& w, const Vec2& A, double sigma) {
    const double s2 = sigma * sigma;
    const double f0 = d.squaredNorm() - s2;
    const double b = d.dot(w);
    double target = s2;  // |p|^2 at the contact
    if (f0 <= 0.0) {
        // touching or overlapping (round-off): collide now if it approaches;
        // otherwise not before the overlap has grown by the slack
        if (b < 0.0 && -b > 1e-9 * std::sqrt(d.squaredNorm() * w.squaredNorm())) return 0.0;
        const double s = sigma * (1.0 - EventDrivenStepper::kContactSlack);
        target = std::min(s * s, d.squaredNorm() * (1.0 - 2.0 * EventDrivenStepper::kContactSlack));
    }
    if (A.x() == 0.0 && A.y() == 0.0) {
        // straight relative motion: physics.md 7.4
        if (b >= 0.0) return kInf;
        const double c = d.squaredNorm() - target;
        const double D = b * b - w.squaredNorm() * c;
        if (!(D > 0.0)) return kInf;
        return c / (-b + std::sqrt(D));
    }
    return quartic_contact_time(d, w, A, target);
}

// Bit for bit equal (0.0 and -0.0 differ).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool same_bits(const Vec2& a, const Vec2& b) { return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()); }

// Where a free flight x + v t + a t^2/2 is at time t.
inline Vec2 flight(const Vec2& x, const Vec2& v, const Vec2& a, double t) { return x + t * (v + (0.5 * t) * a); }

// The next time t >= 0 at which the gap q(t) = q0 + u t + alpha t^2/2 falls
// through zero, infinity if never. Below zero already, only a gap that rises
// above zero first (u > 0, alpha < 0) can fall through it again.
double down_crossing(double q0, double u, double alpha) {
    if (q0 > 0.0) return first_gap_zero(q0, u, alpha);
    if (!(u > 0.0 && alpha < 0.0)) return kInf;
    const double D = u * u - 2.0 * alpha * q0;
    return D > 0.0 ? (u + std::sqrt(D)) / (-alpha) : kInf;
}

// The fraction along a -> b of the foot of x on the segment's line.
inline double along(const WallElement& w, const Vec2& x) {
    const Vec2 d = w.b - w.a;
    return (x - w.a).dot(d) / d.squaredNorm();
}

// The left unit normal of a segment a -> b.
inline Vec2 left_normal(const WallElement& w) {
    const Vec2 d = (w.b - w.a).normalized();
    return Vec2(-d.y(), d.x());
}

// First time (from now) the centre, in free flight (x, v, a), comes within
// `reach` of the segment's line at a point of the segment (0 <= fraction <= 1),
// from either side: each side's gap falls through zero at most once in a
// flight, so the two candidates are checked where they happen. A centre
// already within reach, over the face and approaching, touches now; one that
// barely approaches (round-off, after an impact) touches once it is
// kContactSlack of reach deeper.
double face_time(const WallElement& w, const Vec2& x, const Vec2& v, const Vec2& a, double reach) {
    if ((w.b - w.a).squaredNorm() == 0.0) return kInf;  // a point: its corners
    const Vec2 m = left_normal(w);
    const double side_now = m.dot(x - w.a);
    double best = kInf;
    for (const double sigma : {1.0, -1.0}) {
        const double q0 = sigma * side_now - reach, u = sigma * m.dot(v), alpha = sigma * m.dot(a);
        double t;
        if (q0 <= 0.0 && sigma * side_now >= 0.0) {
            const double f = along(w, x);
            const bool over_face = f >= 0.0 && f <= 1.0;
            if (over_face && u < 0.0 && -u > 1e-9 * v.norm()) return 0.0;
            t = down_crossing(q0 + EventDrivenStepper::kContactSlack * reach, u, alpha);
        } else {
            t = down_crossing(q0, u, alpha);
        }
        if (!(t < best)) continue;
        const double f = along(w, flight(x, v, a, t));
        if (f >= 0.0 && f <= 1.0) best = t;
    }
    return best;
}

}  // namespace

EventDrivenStepper::EventDrivenStepper(const Scene& scene, State& state)
    : EventDrivenStepper(scene, state, Options{}) {}

EventDrivenStepper::EventDrivenStepper(const Scene& scene, State& s, Options options) {
    ForceModel forces;
    forces.build(scene, s);
    if (forces.has_flow())
        throw std::runtime_error("event-driven stepping cannot follow a flowing fluid: set fluid.flow = \"still\", "
                                 "or use a time-stepped integrator");
    if (forces.has_drag() || forces.has_lift() || forces.has_spin_drag())
        throw std::runtime_error(
            "event-driven stepping needs free flight between events: turn off fluid.drag, fluid.lift and "
            "fluid.spin_drag, or use a time-stepped integrator");
    boundary_.build(scene);
    if (boundary_.moving())
        throw std::runtime_error(
            "event-driven stepping needs walls at rest: remove the box sides' surface_speed / amplitude and the "
            "[[wall]] velocity / surface_speed / amplitude, or use a time-stepped integrator");
    box_sides_ = boundary_.first_obstacle();
    if (box_sides_ > kMaxRestingWalls)
        throw std::runtime_error("event-driven stepping: more than " + std::to_string(kMaxRestingWalls) +
                                 " wall elements");
    width_ = scene.box.width;
    height_ = scene.box.height;
    report_pairs_ = scene.collision.model == CollisionModel::ReportOriginal;
    e_ = scene.collision.restitution;
    f_ = scene.collision.friction;
    tc_ = scene.collision.tc_time;

    n_ = s.size();
    st_.now = s.time;
    st_.t_local.assign(n_, s.time);
    base_accel_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) base_accel_[i] = forces.other_acceleration(s, i, s.velocity[i]);
    accel_ = base_accel_;
    a0_ = n_ > 0 ? base_accel_[0] : Vec2::Zero();
    accel_odd_ = 0;
    for (const Vec2& a : accel_) accel_odd_ += !same_bits(a, a0_);
    r0_ = n_ > 0 ? s.radius[0] : 0.0;
    uniform_radius_ = true;
    for (double r : s.radius) uniform_radius_ = uniform_radius_ && same_bits(r, r0_);
    turning_.assign(n_, 0);
    turning_count_ = 0;
    for (std::size_t i = 0; i < n_; ++i) note_turning(s, i);
    st_.rest.assign(n_, 0);
    st_.last_collision.assign(n_, -kInf);
    st_.count.assign(n_, 0);
    st_.seq.assign(n_, 0);

    // the grid: cells at least one largest diameter wide (so that touching
    // particles are in neighbouring cells), and about one particle per cell
    double r_max = 0.0;
    for (double r : s.radius) r_max = std::max(r_max, r);
    double target = 2.0 * r_max * (1.0 + 1e-9);
    if (n_ > 0 && options.cells_per_particle > 0.0)
        target = std::max(target, std::sqrt(width_ * height_ / (options.cells_per_particle * static_cast<double>(n_))));
    auto cells_along = [&](double length) {
        if (options.brute_force || !(target > 0.0)) return 1;
        const double c = std::floor(length / target);
        return static_cast<int>(std::clamp(c, 1.0, 4096.0));
    };
    ncx_ = cells_along(width_);
    ncy_ = cells_along(height_);
    // minimum image is right for neighbours only with 4 or more cells
    if (boundary_.periodic_x()) {
        if (ncx_ < 4) ncx_ = 1;
        images_x_ = ncx_ == 1;
    }
    if (boundary_.periodic_y()) {
        if (ncy_ < 4) ncy_ = 1;
        images_y_ = ncy_ == 1;
    }
    cw_ = width_ / ncx_;
    ch_ = height_ / ncy_;
    st_.head.assign(static_cast<std::size_t>(ncx_) * ncy_, -1);
    st_.cell.assign(n_, -1);
    st_.next.assign(n_, -1);
    st_.prev.assign(n_, -1);
    for (std::size_t i = 0; i < n_; ++i) {
        Vec2& x = s.position[i];
        boundary_.wrap(x);
        const int cx = std::clamp(static_cast<int>(std::floor(x.x() / cw_)), 0, ncx_ - 1);
        const int cy = std::clamp(static_cast<int>(std::floor(x.y() / ch_)), 0, ncy_ - 1);
        cell_insert(i, cell_index(cx, cy));
    }
    pending_.assign(n_, Event{kInf, 0, -1, 0, 0, Event::Pair});
    queue_.reset(n_);
    for (std::size_t i = 0; i < n_; ++i) predict(s, i);
}

void EventDrivenStepper::restore(const EventDrivenState& saved) {
    auto fits = [&](std::size_t size, const char* what) {
        if (size != n_)
            throw std::runtime_error(std::string("event-driven state: ") + what + " has " + std::to_string(size) +
                                     " entries for " + std::to_string(n_) + " particles");
    };
    fits(saved.t_local.size(), "t_local");
    fits(saved.rest.size(), "rest");
    fits(saved.last_collision.size(), "last_collision");
    fits(saved.count.size(), "count");
    fits(saved.seq.size(), "seq");
    fits(saved.cell.size(), "cell");
    fits(saved.next.size(), "next");
    fits(saved.prev.size(), "prev");
    const auto cells = static_cast<std::size_t>(ncx_) * static_cast<std::size_t>(ncy_);
    if (saved.head.size() != cells)
        throw std::runtime_error("event-driven state: " + std::to_string(saved.head.size()) + " cells, the grid has " +
                                 std::to_string(cells));
    const auto n = static_cast<std::int64_t>(n_);
    auto particle_or_none = [&](std::int32_t k) { return k >= -1 && k < n; };
    for (std::size_t i = 0; i < n_; ++i)
        if (saved.cell[i] < 0 || static_cast<std::size_t>(saved.cell[i]) >= cells || !particle_or_none(saved.next[i]) ||
            !particle_or_none(saved.prev[i]) || (saved.rest[i] >> box_sides_) != 0)
            throw std::runtime_error("event-driven state: particle " + std::to_string(i) + " is out of range");
    for (std::int32_t h : saved.head)
        if (!particle_or_none(h)) throw std::runtime_error("event-driven state: a cell list is out of range");
    std::vector<Event> pending(n_, Event{kInf, 0, -1, 0, 0, Event::Pair});
    for (const Event& e : saved.heap) {
        const bool owner = e.i >= 0 && e.i < n;
        const bool partner = e.type == Event::Pair ? e.j >= 0 && e.j < n
                             : e.type == Event::Wall ? e.j >= 0 && static_cast<std::size_t>(e.j) < boundary_.wall_count() &&
                                                           e.cj <= (static_cast<std::size_t>(e.j) < box_sides_ ? 0u : 2u)
                                                     : e.j >= 0 && e.j < 4;
        if (!owner || !partner) throw std::runtime_error("event-driven state: an event is out of range");
        // only the owner's latest prediction is its event (older ones: stale
        // entries of a lazily cleaned heap, as earlier versions saved it)
        if (e.seq != saved.seq[e.i]) continue;
        if (!(e.t < kInf) || pending[e.i].t < kInf)
            throw std::runtime_error("event-driven state: particle " + std::to_string(e.i) +
                                     " has more than one event, or one that never happens");
        pending[e.i] = e;
    }
    st_ = saved;
    st_.heap.clear();
    pending_ = std::move(pending);
    queue_.reset(n_);
    for (std::size_t i = 0; i < n_; ++i) {
        set_acceleration(i);
        queue_.set(i, pending_[i].t);
    }
}

const EventDrivenState& EventDrivenStepper::state() const {
    st_.heap.clear();
    for (const Event& e : pending_)
        if (e.t < kInf) st_.heap.push_back(e);
    // earliest first, the order they will be processed in (and a binary heap
    // as earlier versions laid theirs out)
    std::sort(st_.heap.begin(), st_.heap.end(),
              [](const Event& a, const Event& b) { return a.t < b.t || (a.t == b.t && a.i < b.i); });
    return st_;
}

void EventDrivenStepper::cell_insert(std::size_t i, int cell) {
    st_.cell[i] = cell;
    st_.prev[i] = -1;
    st_.next[i] = st_.head[cell];
    if (st_.head[cell] >= 0) st_.prev[st_.head[cell]] = static_cast<std::int32_t>(i);
    st_.head[cell] = static_cast<std::int32_t>(i);
}

void EventDrivenStepper::cell_remove(std::size_t i) {
    const int cell = st_.cell[i];
    if (st_.prev[i] >= 0) st_.next[st_.prev[i]] = st_.next[i];
    else st_.head[cell] = st_.next[i];
    if (st_.next[i] >= 0) st_.prev[st_.next[i]] = st_.prev[i];
    st_.next[i] = st_.prev[i] = -1;
}

void EventDrivenStepper::update(State& s, std::size_t i, double t) {
    const double dt = t - st_.t_local[i];
    if (dt == 0.0) return;
    const Vec2& a = accel_[i];
    s.position[i] += dt * (s.velocity[i] + (0.5 * dt) * a);
    s.velocity[i] += dt * a;
    s.angle[i] += s.omega[i] * dt;
    st_.t_local[i] = t;
}

Vec2 EventDrivenStepper::position_at(const State& s, std::size_t j, double t) const {
    const double dt = t - st_.t_local[j];
    return s.position[j] + dt * (s.velocity[j] + (0.5 * dt) * accel_[j]);
}

Vec2 EventDrivenStepper::velocity_at(const State& s, std::size_t j, double t) const {
    return s.velocity[j] + (t - st_.t_local[j]) * accel_[j];
}

void EventDrivenStepper::set_acceleration(std::size_t i) {
    // a particle resting on a wall does not accelerate along that wall's normal
    Vec2 a = base_accel_[i];
    const auto& walls = boundary_.walls();
    for (std::size_t k = 0; k < box_sides_; ++k)
        if (st_.rest[i] >> k & 1u) a[side_axis(walls[k].side)] = 0.0;
    const bool was_odd = !same_bits(accel_[i], a0_), odd = !same_bits(a, a0_);
    accel_odd_ += static_cast<std::ptrdiff_t>(odd) - static_cast<std::ptrdiff_t>(was_odd);
    accel_[i] = a;
}

void EventDrivenStepper::wall_gap(const State& s, std::size_t i, std::size_t wall, double& gap, double& rate,
                                  double& alpha) const {
    const BoxSide side = boundary_.walls()[wall].side;
    gap = boundary_.gap(wall, s.position[i], s.radius[i]);
    rate = along_inward(side, s.velocity[i]);
    alpha = along_inward(side, accel_[i]);
}

double EventDrivenStepper::wall_alpha(std::size_t i, std::size_t wall) const {
    return along_inward(boundary_.walls()[wall].side, base_accel_[i]);
}

double EventDrivenStepper::wall_time(const State& s, std::size_t i, std::size_t wall) const {
    double gap, rate, alpha;
    wall_gap(s, i, wall, gap, rate, alpha);
    return st_.now + first_gap_zero(gap, rate, alpha);
}

double EventDrivenStepper::obstacle_time(const State& s, std::size_t i, std::size_t k, std::uint32_t& part) const {
    const WallElement& w = boundary_.walls()[k];
    const Vec2 &x = s.position[i], &v = s.velocity[i], &a = accel_[i];
    const double reach = s.radius[i] + w.thickness;
    double best = face_time(w, x, v, a, reach);
    part = kFace;
    // the corners this segment owns: its end b always, its start a unless the
    // previous segment of the chain ends there (physics.md 10.1)
    auto corner = [&](const Vec2& c, std::uint32_t which) {
        const double t = contact_time(c - x, -v, -a, reach);
        if (t < best) {
            best = t;
            part = which;
        }
    };
    if (!w.has_prev) corner(w.a, kCornerA);
    corner(w.b, kCornerB);
    return best;
}

void EventDrivenStepper::process_obstacle(State& s, std::size_t i, std::size_t k, std::uint32_t part) {
    update(s, i, st_.now);
    const WallElement& w = boundary_.walls()[k];
    const double r = s.radius[i], reach = r + w.thickness;
    Vec2& x = s.position[i];
    Vec2& v = s.velocity[i];
    // the normal from the centre towards what it touches; a corner touched
    // where a face of the chain is as near (round-off at a shared vertex)
    // counts as that face, so a chain has no ghost corners
    Vec2 n = Vec2::Zero();
    const WallElement* face = part == kFace ? &w : nullptr;
    if (!face) {
        const double f = along(w, x);
        if (f >= 0.0 && f <= 1.0) face = &w;
        else if (part == kCornerB && w.has_next) {
            WallElement next = w;
            next.a = w.b;
            next.b = w.next;
            const double g = along(next, x);
            if (g >= 0.0 && g <= 1.0) {
                const Vec2 m = left_normal(next);
                n = m.dot(x - next.a) >= 0.0 ? Vec2(-m) : m;
                x = x + (std::abs(m.dot(x - next.a)) - reach) * n;
            }
        }
    }
    if (face) {
        const Vec2 m = left_normal(*face);
        const double side = m.dot(x - face->a);
        n = side >= 0.0 ? Vec2(-m) : m;
        x = x + (std::abs(side) - reach) * n;  // exactly at contact
    } else if (n == Vec2::Zero()) {
        const Vec2 c = part == kCornerA ? w.a : w.b;
        const Vec2 to = c - x;
        n = to.norm() > 0.0 ? Vec2(to.normalized()) : Vec2(0.0, -1.0);
        x = c - reach * n;
    }
    const double vn = n.dot(v);
    if (vn > 0.0) {
        // the TC rule as for pairs: a particle that collided less than tc ago
        // hits elastically, so a sequence of impacts cannot collapse
        const bool elastic = tc_ > 0.0 && st_.now - st_.last_collision[i] < tc_;
        collide_wall(v, s.omega[i], n, r, s.inv_mass[i], s.inv_inertia[i], elastic ? 1.0 : w.restitution,
                     elastic ? 0.0 : w.friction, 0.0);
        // pushed onto the obstacle, a particle leaves it at least fast enough
        // to rise kRestHeight r: the bounces of a grain lying on a slope stay
        // apart in time (they would otherwise pile up without end)
        const double push = n.dot(accel_[i]);
        if (push > 0.0) {
            const double v_min = std::sqrt(2.0 * push * kRestHeight * r);
            if (-n.dot(v) < v_min) v += (-n.dot(v) - v_min) * n;
        }
        ++st_.stats.wall_hits;
        st_.last_collision[i] = st_.now;
        if (log_)
            log_->push_back({EventRecord::Wall, false, elastic, st_.now, static_cast<std::int32_t>(i),
                             static_cast<std::int32_t>(k), vn});
    }
    note_turning(s, i);
    ++st_.count[i];
    after_velocity_change(s, i);
    predict(s, i);
}

double EventDrivenStepper::crossing_time(const State& s, std::size_t i, int& direction) const {
    double best = kInf;
    const int cx = st_.cell[i] % ncx_, cy = st_.cell[i] / ncx_;
    const Vec2& x = s.position[i];
    const Vec2& v = s.velocity[i];
    const Vec2& a = accel_[i];
    auto axis = [&](int c, int nc, double size, double length, bool periodic, double q, double u, double acc,
                    int dir_lo) {
        if (nc == 1 && !periodic) return;
        const double lo = c * size;
        const double hi = c == nc - 1 ? length : (c + 1) * size;
        if (periodic || c < nc - 1) {
            const double t = first_gap_zero(hi - q, -u, -acc);
            if (t < best) { best = t; direction = dir_lo + 1; }
        }
        if (periodic || c > 0) {
            const double t = first_gap_zero(q - lo, u, acc);
            if (t < best) { best = t; direction = dir_lo; }
        }
    };
    axis(cx, ncx_, cw_, width_, boundary_.periodic_x(), x.x(), v.x(), a.x(), 0);
    axis(cy, ncy_, ch_, height_, boundary_.periodic_y(), x.y(), v.y(), a.y(), 2);
    return st_.now + best;
}

double EventDrivenStepper::pair_time(const State& s, std::size_t i, std::size_t j, const Vec2& xi,
                                     const Vec2& vi) const {
    const double dt = st_.now - st_.t_local[j];
    const Vec2& aj = accel_[j];
    const Vec2 w = s.velocity[j] + dt * aj - vi;
    const Vec2 d0 = s.position[j] + dt * (s.velocity[j] + (0.5 * dt) * aj) - xi;
    const Vec2 A = aj - accel_[i];
    const double sigma = s.radius[i] + s.radius[j];
    if (!images_x_ && !images_y_) {
        const Vec2 d = boundary_.min_image(d0);
        // the common case first: equal accelerations, apart and separating
        if (A.x() == 0.0 && A.y() == 0.0 && d.dot(w) >= 0.0 && d.squaredNorm() > sigma * sigma) return kInf;
        return st_.now + contact_time(d, w, A, sigma);
    }
    // a periodic axis of one cell: every image along it, the minimum image
    // along the other
    const Vec2 m = boundary_.min_image(d0);
    const Vec2 d(images_x_ ? d0.x() : m.x(), images_y_ ? d0.y() : m.y());
    double best = kInf;
    for (int kx = images_x_ ? -1 : 0; kx <= (images_x_ ? 1 : 0); ++kx)
        for (int ky = images_y_ ? -1 : 0; ky <= (images_y_ ? 1 : 0); ++ky)
            best = std::min(best, contact_time(Vec2(d.x() + kx * width_, d.y() + ky * height_), w, A, sigma));
    return st_.now + best;
}

void EventDrivenStepper::predict(State& s, std::size_t i) {
    update(s, i, st_.now);
    Event best{kInf, static_cast<std::int32_t>(i), -1, 0, 0, Event::Pair};
    const Vec2 xi = s.position[i], vi = s.velocity[i];

    // pairs, against the particles of the neighbouring cells
    const int cx = st_.cell[i] % ncx_, cy = st_.cell[i] / ncx_;
    int xs[3], ys[3], nx = 0, ny = 0;
    auto neighbours = [&](int c, int nc, bool periodic, int* out, int& n) {
        if (nc == 1) { out[n++] = 0; return; }
        for (int k = -1; k <= 1; ++k) {
            int q = c + k;
            if (periodic) q = (q + nc) % nc;
            else if (q < 0 || q >= nc) continue;
            out[n++] = q;
        }
    };
    neighbours(cx, ncx_, boundary_.periodic_x(), xs, nx);
    neighbours(cy, ncy_, boundary_.periodic_y(), ys, ny);
    for (int a = 0; a < ny; ++a)
        for (int b = 0; b < nx; ++b)
            for (std::int32_t j = st_.head[cell_index(xs[b], ys[a])]; j >= 0; j = st_.next[j]) {
                if (static_cast<std::size_t>(j) == i) continue;
                const double t = pair_time(s, i, j, xi, vi);
                if (t < best.t) {
                    best.t = t;
                    best.j = j;
                    best.cj = st_.count[j];
                    best.type = Event::Pair;
                }
            }
    // walls
    for (std::size_t k = 0; k < box_sides_; ++k) {
        if (st_.rest[i] >> k & 1u) continue;
        const double t = wall_time(s, i, k);
        if (t < best.t) {
            best.t = t;
            best.j = static_cast<std::int32_t>(k);
            best.cj = 0;
            best.type = Event::Wall;
        }
    }
    // obstacles: every face and every corner (all of them: a scene has few)
    for (std::size_t k = box_sides_; k < boundary_.wall_count(); ++k) {
        std::uint32_t part = 0;
        const double t = st_.now + obstacle_time(s, i, k, part);
        if (t < best.t) {
            best.t = t;
            best.j = static_cast<std::int32_t>(k);
            best.cj = part;
            best.type = Event::Wall;
        }
    }
    // cell faces
    int direction = 0;
    const double t = crossing_time(s, i, direction);
    if (t < best.t) {
        best.t = t;
        best.j = direction;
        best.type = Event::Cross;
    }
    best.seq = ++st_.seq[i];
    if (!std::isfinite(best.t)) best.t = kInf;
    // a pending event of another particle than the one being processed is
    // replaced before it happened
    if (pending_[i].t < kInf && static_cast<std::int64_t>(i) != head_) ++st_.stats.stale;
    pending_[i] = best;
    queue_.set(i, best.t);
}

void EventDrivenStepper::after_velocity_change(State& s, std::size_t i) {
    // a rested particle leaves its wall once its normal velocity is not zero
    if (st_.rest[i]) {
        for (std::size_t k = 0; k < box_sides_; ++k)
            if ((st_.rest[i] >> k & 1u) && boundary_.normal(k, s.position[i]).dot(s.velocity[i]) != 0.0)
                st_.rest[i] = static_cast<unsigned char>(st_.rest[i] & ~(1u << k));
        set_acceleration(i);
    }
}

void EventDrivenStepper::process_pair(State& s, std::size_t i, std::size_t j) {
    update(s, i, st_.now);
    update(s, j, st_.now);
    const Vec2 d = boundary_.min_image(s.position[j] - s.position[i]);
    const double dist = d.norm();
    const Vec2 n = dist > 0.0 ? Vec2(d / dist) : Vec2(1.0, 0.0);
    const double gn = n.dot(s.velocity[i] - s.velocity[j]);
    const bool elastic = tc_ > 0.0 && (st_.now - st_.last_collision[i] < tc_ || st_.now - st_.last_collision[j] < tc_);
    const double e = elastic ? 1.0 : e_, f = elastic ? 0.0 : f_;
    bool applied = false;
    if (report_pairs_) {
        if (gn > 0.0) {
            collide_pair_report_original(s.velocity[i], s.velocity[j], n);
            applied = true;
        }
    } else {
        const Impulse impulse = collide_pair(s.velocity[i], s.omega[i], s.velocity[j], s.omega[j], n, s.radius[i],
                                             s.radius[j], s.inv_mass[i], s.inv_mass[j], s.inv_inertia[i],
                                             s.inv_inertia[j], e, f, 0.0);
        applied = impulse.applied;
        // exactly at contact: r_ij . J_j = dist |J_n|
        if (tally_) tally_->add_pair(s.position[i], n, dist, -impulse.normal, impulse.tangential);
    }
    if (applied) {
        ++st_.stats.collisions;
        if (elastic) ++st_.stats.elastic_tc;
        st_.last_collision[i] = st_.last_collision[j] = st_.now;
        if (log_)
            log_->push_back({EventRecord::Pair, false, elastic, st_.now, static_cast<std::int32_t>(i),
                             static_cast<std::int32_t>(j), gn});
    }
    note_turning(s, i);
    note_turning(s, j);
    ++st_.count[i];
    ++st_.count[j];
    after_velocity_change(s, i);
    after_velocity_change(s, j);
    predict(s, i);
    predict(s, j);
}

void EventDrivenStepper::process_wall(State& s, std::size_t i, std::size_t wall) {
    update(s, i, st_.now);
    const double r = s.radius[i];
    Vec2& x = s.position[i];
    Vec2& v = s.velocity[i];
    const WallElement& element = boundary_.walls()[wall];
    // exactly at contact (the root put it there up to round-off)
    boundary_.put_at_contact(wall, x, r);
    const Vec2 n = boundary_.normal(wall, x);
    const double vn = n.dot(v);
    // resting rule: pushed towards this wall, and the rebound would rise less
    // than kRestHeight r
    const double alpha = wall_alpha(i, wall);
    const bool towards = alpha < 0.0;
    const double v_rest = towards ? std::sqrt(2.0 * (-alpha) * kRestHeight * r) : 0.0;
    const bool settle = towards && element.restitution * std::max(vn, 0.0) < v_rest && vn > -v_rest;
    if (vn > 0.0) {
        const double e = settle ? 0.0 : element.restitution;
        if (boundary_.report_walls()) collide_wall_report(v, s.omega[i], n, e);
        else {
            const Impulse impulse =
                collide_wall(v, s.omega[i], n, r, s.inv_mass[i], s.inv_inertia[i], e, element.friction, 0.0);
            if (tally_) tally_->wall[wall] += -impulse.normal;
        }
        ++st_.stats.wall_hits;
        st_.last_collision[i] = st_.now;
        if (log_)
            log_->push_back({EventRecord::Wall, settle, false, st_.now, static_cast<std::int32_t>(i),
                             static_cast<std::int32_t>(wall), vn});
    }
    if (settle) {
        v[side_axis(element.side)] = 0.0;
        ++st_.stats.rests;
    }
    note_turning(s, i);
    ++st_.count[i];
    after_velocity_change(s, i);
    if (settle) {
        st_.rest[i] = static_cast<unsigned char>(st_.rest[i] | (1u << wall));
        set_acceleration(i);
    }
    predict(s, i);
}

void EventDrivenStepper::process_crossing(State& s, std::size_t i, int direction) {
    update(s, i, st_.now);
    int cx = st_.cell[i] % ncx_, cy = st_.cell[i] / ncx_;
    Vec2& x = s.position[i];
    switch (direction) {
        case 0: if (--cx < 0) { cx = ncx_ - 1; x.x() += width_; } break;
        case 1: if (++cx == ncx_) { cx = 0; x.x() -= width_; } break;
        case 2: if (--cy < 0) { cy = ncy_ - 1; x.y() += height_; } break;
        default: if (++cy == ncy_) { cy = 0; x.y() -= height_; } break;
    }
    cell_remove(i);
    cell_insert(i, cell_index(cx, cy));
    ++st_.stats.cell_crossings;
    predict(s, i);
}

void EventDrivenStepper::advance_to(State& s, double t_target) {
    if (s.size() != n_)
        throw std::runtime_error("EventDrivenStepper::advance_to: the state has " + std::to_string(s.size()) +
                                 " particles, the stepper was built for " + std::to_string(n_));
    // every event processed predicts its owner again, which replaces it
    while (queue_.top_time() < kInf && queue_.top_time() <= t_target) {
        const Event ev = pending_[queue_.top()];
        head_ = ev.i;
        st_.now = std::max(st_.now, ev.t);
        switch (ev.type) {
            case Event::Pair:
                if (st_.count[ev.j] != ev.cj) {
                    // the partner changed course: the owner's own motion did
                    // not, so predicting again from here is exact
                    ++st_.stats.repredictions;
                    predict(s, ev.i);
                } else {
                    process_pair(s, ev.i, ev.j);
                }
                break;
            case Event::Wall:
                if (static_cast<std::size_t>(ev.j) < box_sides_) process_wall(s, ev.i, ev.j);
                else process_obstacle(s, ev.i, ev.j, ev.cj);
                break;
            case Event::Cross: process_crossing(s, ev.i, ev.j); break;
        }
    }
    head_ = -1;
    st_.now = std::max(st_.now, t_target);
    synchronise(s);
    s.time = st_.now;
}

void EventDrivenStepper::synchronise(State& s) {
    // the loop over every particle at the end of each advance_to: update()
    // and the boundary's clamps written out so that nothing is re-evaluated
    // per particle (the same operations in the same order, hence the same
    // bits). It reads as little as it can: the angles only if some particle's
    // angle can change (turning_count_), one acceleration and one radius for
    // all when they are all the same, the velocities only where they change.
    const double now = st_.now;
    double* __restrict t_local = st_.t_local.data();
    Vec2* __restrict position = s.position.data();
    Vec2* __restrict velocity = s.velocity.data();
    double* __restrict angle = s.angle.data();
    const double* __restrict omega = s.omega.data();
    const bool turning = turning_count_ > 0;
    const bool plain_box = !boundary_.moving() && !boundary_.open_sides();
    const bool px = boundary_.periodic_x(), py = boundary_.periodic_y();
    const double width = boundary_.width(), height = boundary_.height();
    const double top_x = std::nextafter(width, 0.0), top_y = std::nextafter(height, 0.0);
    if (!plain_box || accel_odd_ > 0 || !uniform_radius_) {
        if (turning)
            for (std::size_t i = 0; i < n_; ++i) {
                const double dt = now - t_local[i];
                if (dt != 0.0) angle[i] += omega[i] * dt;
            }
        const double* __restrict radius = s.radius.data();
        const Vec2* __restrict accel = accel_.data();
        for (std::size_t i = 0; i < n_; ++i) {
            const double dt = now - t_local[i];
            Vec2& x = position[i];
            if (dt != 0.0) {
                const Vec2& a = accel[i];
                Vec2& v = velocity[i];
                x += dt * (v + (0.5 * dt) * a);
                v += dt * a;
                t_local[i] = now;
            }
            // round-off may leave a centre a hair outside its range
            if (!plain_box) {
                boundary_.clamp_periodic(x);
                boundary_.clamp_to_walls(x, radius[i]);
                continue;
            }
            const double r = radius[i];
            if (px) x.x() = std::clamp(x.x(), 0.0, top_x);
            else if (width >= 2.0 * r) x.x() = std::clamp(x.x(), r, width - r);
            if (py) x.y() = std::clamp(x.y(), 0.0, top_y);
            else if (height >= 2.0 * r) x.y() = std::clamp(x.y(), r, height - r);
        }
        return;
    }
    // a plain box, every particle with the same acceleration and radius: the
    // ranges once for all
    const Vec2 a = a0_;
    const double r = r0_;
    const bool clamp_x = px || width >= 2.0 * r, clamp_y = py || height >= 2.0 * r;
    const double lo_x = px ? 0.0 : r, hi_x = px ? top_x : width - r;
    const double lo_y = py ? 0.0 : r, hi_y = py ? top_y : height - r;
    // adding dt a = +-0 changes a velocity component only if it is a zero
    const bool still = a.x() == 0.0 && a.y() == 0.0;
#if defined(__SSE2__)
    // both components at once: IEEE operations lane by lane, so the same bits
    // as the scalar loop below. std::clamp(x, lo, hi) = x < lo ? lo : (hi < x ?
    // hi : x) is max_pd(lo, x) then min_pd(hi, .) (each returns its second
    // operand on a tie, as clamp keeps x); an axis without a clamp gets the
    // range (-inf, inf).
    const __m128d lo = _mm_set_pd(clamp_y ? lo_y : -kInf, clamp_x ? lo_x : -kInf);
    const __m128d hi = _mm_set_pd(clamp_y ? hi_y : kInf, clamp_x ? hi_x : kInf);
    const __m128d av = _mm_set_pd(a.y(), a.x());
    double* __restrict xp = position->data();
    double* __restrict vp = velocity->data();
    auto sweep = [&](auto turns) {
        for (std::size_t i = 0; i < n_; ++i) {
            const double dt = now - t_local[i];
            __m128d x = _mm_loadu_pd(xp + 2 * i);
            if (dt != 0.0) {
                const __m128d v = _mm_loadu_pd(vp + 2 * i);
                const __m128d d = _mm_set1_pd(dt), h = _mm_set1_pd(0.5 * dt);
                x = _mm_add_pd(x, _mm_mul_pd(d, _mm_add_pd(v, _mm_mul_pd(h, av))));
                if (!still || _mm_movemask_pd(_mm_cmpeq_pd(v, _mm_setzero_pd())) != 0)
                    _mm_storeu_pd(vp + 2 * i, _mm_add_pd(v, _mm_mul_pd(d, av)));
                if (decltype(turns)::value) angle[i] += omega[i] * dt;
                t_local[i] = now;
            }
            _mm_storeu_pd(xp + 2 * i, _mm_min_pd(hi, _mm_max_pd(lo, x)));
        }
    };
#else
    auto sweep = [&](auto turns) {
        for (std::size_t i = 0; i < n_; ++i) {
            const double dt = now - t_local[i];
            Vec2& x = position[i];
            if (dt != 0.0) {
                Vec2& v = velocity[i];
                x += dt * (v + (0.5 * dt) * a);
                if (!still || v.x() == 0.0 || v.y() == 0.0) v += dt * a;
                if (decltype(turns)::value) angle[i] += omega[i] * dt;
                t_local[i] = now;
            }
            if (clamp_x) x.x() = std::clamp(x.x(), lo_x, hi_x);
            if (clamp_y) x.y() = std::clamp(x.y(), lo_y, hi_y);
        }
    };
#endif
    if (turning) sweep(std::true_type{});
    else sweep(std::false_type{});
}

void EventDrivenStepper::note_turning(const State& s, std::size_t i) {
    // an angle changes in free flight if the spin is not zero; a zero spin
    // still turns an angle of -0 into +0
    const bool turning = s.omega[i] != 0.0 || (s.angle[i] == 0.0 && std::signbit(s.angle[i]));
    if (turning == (turning_[i] != 0)) return;
    turning_[i] = turning;
    if (turning) ++turning_count_;
    else --turning_count_;
}

}  // namespace pb
