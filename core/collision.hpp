// Impulsive hard-sphere collisions: the Crowe et al. model (physics.md 2 and 3)
// and the seed report's rules, kept only to reproduce its figures. Pure
// functions of velocities and constants; positions are never changed here.
#pragma once

#include "state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pb {

// The impulse a collision applied to particle 1 (particle 2 got the opposite),
// in the contact frame: J = normal n + tangential t0, t0 = z x n.
struct Impulse {
    bool applied = false;
    double normal = 0.0;      // J_n, N s (negative for an approaching pair)
    double tangential = 0.0;  // J_t, N s along t0
};

// The impulses a measurement sums over an interval (physics.md 11.2): the
// pair virial sum |r_ij| |J_n| (N s m) and the normal impulse on each wall
// element (N s, indexed like BoundaryModel::walls()). Filled only while a
// [measure] asks for pressure.
// With [measure] fields, also the virial tensor r_ij (x) J_j of the pairs
// per cell of the contact point (xx, xy symmetrised, yy; nx x ny cells,
// row-major).
struct ImpulseTally {
    double virial = 0.0;
    std::vector<double> wall;
    std::vector<double> cells;
    int nx = 0, ny = 0;
    double cell_width = 0.0, cell_height = 0.0;
    void clear() {
        virial = 0.0;
        std::fill(wall.begin(), wall.end(), 0.0);
        std::fill(cells.begin(), cells.end(), 0.0);
    }
    void configure_cells(int cells_x, int cells_y, double width, double height) {
        nx = cells_x;
        ny = cells_y;
        cell_width = nx > 0 ? width / nx : 0.0;
        cell_height = ny > 0 ? height / ny : 0.0;
        cells.assign(3 * std::size_t(std::max(nx, 0)) * std::size_t(std::max(ny, 0)), 0.0);
    }
    // A pair impulse: on j, push n - tangential t0 (t0 = z x n), with the
    // centres dist apart along n; xi the centre of i.
    void add_pair(const Vec2& xi, const Vec2& n, double dist, double push, double tangential) {
        virial += dist * push;
        if (cells.empty()) return;
        const Vec2 at = xi + n * (0.5 * dist);  // (a periodic image of the box wraps back)
        auto index = [](double q, double size, int count) {
            long c = static_cast<long>(std::floor(q / size)) % count;
            return c < 0 ? c + count : c;
        };
        const std::size_t c = 3 * std::size_t(index(at.y(), cell_height, ny) * nx + index(at.x(), cell_width, nx));
        const double half_cross = 0.5 * (n.x() * n.x() - n.y() * n.y());
        cells[c] += dist * (push * n.x() * n.x() + tangential * n.x() * n.y());
        cells[c + 1] += dist * (push * n.x() * n.y() - tangential * half_cross);
        cells[c + 2] += dist * (push * n.y() * n.y() - tangential * n.x() * n.y());
    }
};

// Unit tangent t0 = z x n (n turned by +90 degrees).
inline Vec2 tangent_of(const Vec2& n) { return Vec2(-n.y(), n.x()); }

// The impulses of one binary collision of a contact. The steppers give every
// collision a fresh accumulator: each Gauss-Seidel pass of
// Simulation::resolve_velocities applies a new, complete collision to a
// contact found approaching, and nothing is carried across passes.
// (solve_contact's accumulated form only lets a caller repeat updates of the
// same collision; repeated updates change nothing.)
struct ContactAccumulator {
    double push = 0.0;        // normal impulse magnitude, N s (>= 0; J_n = -push)
    double tangential = 0.0;  // J_t along t0, N s, |J_t| <= f push
    // The normal relative velocity n.G the contact is driven to: -e g_n, set at
    // its approach (0 below the rest velocity); NaN before.
    double target = std::numeric_limits<double>::quiet_NaN();
    bool impact = false;      // the first approach was at least the rest velocity
};

// One update of one contact, the Crowe hard-sphere model (physics.md 2.3-2.5)
// in accumulated form: the normal impulse brings n.G to its target and never
// pulls (push >= 0); the tangential impulse brings the slip to zero within the
// Coulomb limit |J_t| <= f push. For an isolated pair, one update from zero is
// exactly the collision of physics.md 2.5; repeated updates change nothing.
// Particle 2 is a wall (infinite mass, flat) when v2 is null; its surface
// point under the contact moves with wall_velocity = V_w + s_w t_w (physics.md
// 10.2: G = v - V_w - s_w t_w; zero for a wall at rest, which leaves every
// result bit for bit as before).
// n: unit normal from 1 to 2. Returns the largest impulse change (N s).
inline double solve_contact(Vec2& v1, double& omega1, Vec2* v2, double* omega2, const Vec2& n, double r1,
                            double r2, double inv_m1, double inv_m2, double inv_I1, double inv_I2,
                            double restitution, double friction, double rest_velocity,
                            ContactAccumulator& acc, const Vec2& wall_velocity = Vec2::Zero()) {
    const Vec2 G = v2 ? Vec2(v1 - *v2) : Vec2(v1 - wall_velocity);
    const double gn = n.dot(G);
    if (std::isnan(acc.target)) {
        if (!(gn > 0.0)) return 0.0;  // touching but separating: nothing
        acc.impact = gn >= rest_velocity;
        acc.target = acc.impact ? -restitution * gn : 0.0;
    }
    const double reduced_mass = 1.0 / (inv_m1 + inv_m2);
    const double push = std::max(acc.push + (gn - acc.target) * reduced_mass, 0.0);
    const double d_push = push - acc.push;
    acc.push = push;
    v1 -= n * (d_push * inv_m1);
    if (v2) *v2 += n * (d_push * inv_m2);
    double d_tangential = 0.0;
    if (friction > 0.0) {
        // the normal impulse does not change the slip (physics.md 2.4)
        const Vec2 t0 = tangent_of(n);
        const double slip =
            (v2 ? Vec2(v1 - *v2) : Vec2(v1 - wall_velocity)).dot(t0) + r1 * omega1 + (v2 ? r2 * *omega2 : 0.0);
        const double kt = inv_m1 + inv_m2 + r1 * r1 * inv_I1 + r2 * r2 * inv_I2;
        const double limit = friction * acc.push;
        const double tangential = std::clamp(acc.tangential - slip / kt, -limit, limit);
        d_tangential = tangential - acc.tangential;
        acc.tangential = tangential;
        v1 += t0 * (d_tangential * inv_m1);
        // both spins change in the same sense (physics.md 2.2)
        omega1 += r1 * d_tangential * inv_I1;
        if (v2) {
            *v2 -= t0 * (d_tangential * inv_m2);
            *omega2 += r2 * d_tangential * inv_I2;
        }
    }
    return std::max(std::abs(d_push), std::abs(d_tangential));
}

// Particle-particle collision, Crowe hard-sphere model (physics.md 2.5).
// n: unit normal from 1 to 2. Acts only on an approaching pair (n.(v1-v2) > 0).
// Impacts slower than rest_velocity are perfectly inelastic (physics.md 7.3).
inline Impulse collide_pair(Vec2& v1, double& omega1, Vec2& v2, double& omega2, const Vec2& n,
                            double r1, double r2, double inv_m1, double inv_m2, double inv_I1,
                            double inv_I2, double restitution, double friction,
                            double rest_velocity = 0.0) {
    ContactAccumulator acc;
    solve_contact(v1, omega1, &v2, &omega2, n, r1, r2, inv_m1, inv_m2, inv_I1, inv_I2, restitution,
                  friction, rest_velocity, acc);
    Impulse out;
    out.applied = !std::isnan(acc.target);
    out.normal = -acc.push;
    out.tangential = acc.tangential;
    return out;
}

// Particle-wall collision: the wall is a partner of infinite mass (physics.md
// 3.1), its surface point moving with wall_velocity (10.2; zero: at rest).
// n: unit vector from the centre towards the wall.
inline Impulse collide_wall(Vec2& v, double& omega, const Vec2& n, double r, double inv_m,
                            double inv_I, double restitution, double friction,
                            double rest_velocity = 0.0, const Vec2& wall_velocity = Vec2::Zero()) {
    ContactAccumulator acc;
    solve_contact(v, omega, nullptr, nullptr, n, r, 0.0, inv_m, 0.0, inv_I, 0.0, restitution, friction,
                  rest_velocity, acc, wall_velocity);
    Impulse out;
    out.applied = !std::isnan(acc.target);
    out.normal = -acc.push;
    out.tangential = acc.tangential;
    return out;
}

// The seed report's eq. (2) exchange, Delta v = n (G.n) added to 2 and
// subtracted from 1, whatever the masses, e and f: right only for equal masses,
// e = 1, f = 0 (physics.md 2.7). Applied once per contact (the report's
// collision matrix), approaching or not.
inline Impulse collide_pair_report_original(Vec2& v1, Vec2& v2, const Vec2& n) {
    Impulse out;
    const double gn = n.dot(v1 - v2);
    out.applied = true;
    v1 -= gn * n;
    v2 += gn * n;
    return out;
}

// The seed report's wall rule (physics.md 3.3): the normal component becomes
// e |v_n| pointing away from the wall, the tangential one is kept, and the spin
// becomes -e omega. Applied at every step in which the centre is within r.
inline Impulse collide_wall_report(Vec2& v, double& omega, const Vec2& n, double restitution) {
    Impulse out;
    const double vn = n.dot(v);
    out.applied = true;
    v += (-restitution * std::abs(vn) - vn) * n;
    omega = -restitution * omega;
    return out;
}

}  // namespace pb
