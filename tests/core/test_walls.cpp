// Particle-wall collisions (physics.md 3): the wall is a partner of infinite
// mass at rest. Checked on the four walls of the box (pb::side_normal),
// against the floor closed forms of 3.2, and for the invariant that survives
// an infinite mass: the particle's angular momentum about the contact point.
//
// Tolerances: as for pair collisions, a few floating-point operations on
// quantities of order one in their scale: 1e-12 of that scale (the speed
// |v| + r|w| for velocities, that over r for spins, m r (|v| + r|w|) for
// angular momenta), three orders above round-off.

#include "test_helpers.hpp"

#include "core/boundary.hpp"
#include "core/collision.hpp"

#include <doctest/doctest.h>

#include <cmath>

using pb::Vec2;
using pbtest::close;
using pbtest::cross;

namespace {

constexpr double kTol = 1e-12;

struct Ball {
    Vec2 v = Vec2::Zero();
    double w = 0.0, r = 0.02, m = 0.0837758, I = 0.4 * 0.0837758 * 0.02 * 0.02;
    double kinetic() const { return 0.5 * m * v.squaredNorm() + 0.5 * I * w * w; }
};

// Side k of the box in the order of physics.md 3.1's table (left, right, floor, ceiling).
Vec2 wall_normal(int side) { return pb::side_normal(static_cast<pb::BoxSide>(side)); }

pb::Impulse hit(Ball& b, int side, double e, double f, double rest_velocity = 0.0) {
    return pb::collide_wall(b.v, b.w, wall_normal(side), b.r, 1.0 / b.m, 1.0 / b.I, e, f, rest_velocity);
}

double speed_scale(const Ball& b) { return b.v.norm() + b.r * std::abs(b.w); }

// A ball of random size and mass moving into wall `side` at up to 3 m/s, with
// r|w| up to 3 m/s.
Ball random_ball(pb::Rng& rng, int side) {
    Ball b;
    b.r = rng.uniform(0.005, 0.05);
    b.m = std::pow(10.0, rng.uniform(-1.0, 1.0));
    b.I = 0.4 * b.m * b.r * b.r;
    const Vec2 n = wall_normal(side);
    do {
        b.v = Vec2(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
    } while (!(n.dot(b.v) > 1e-3));
    b.w = rng.uniform(-3.0, 3.0) / b.r;
    return b;
}

}  // namespace

TEST_CASE("walls: the normals and tangents of the table in physics.md 3.1") {
    // n points from the centre towards the wall; t0 = z x n; the slip is
    // v.t0 + r w: left -v_y + r w, right +v_y + r w, floor +v_x + r w,
    // ceiling -v_x + r w.
    CHECK(pb::side_normal(pb::BoxSide::Left) == Vec2(-1.0, 0.0));
    CHECK(pb::side_normal(pb::BoxSide::Right) == Vec2(1.0, 0.0));
    CHECK(pb::side_normal(pb::BoxSide::Floor) == Vec2(0.0, -1.0));
    CHECK(pb::side_normal(pb::BoxSide::Ceiling) == Vec2(0.0, 1.0));
    for (int side = 0; side < 4; ++side)
        CHECK(pb::tangent_of(wall_normal(side)) == pb::side_tangent(static_cast<pb::BoxSide>(side)));
    CHECK(pb::side_tangent(pb::BoxSide::Left) == Vec2(0.0, -1.0));
    CHECK(pb::side_tangent(pb::BoxSide::Right) == Vec2(0.0, 1.0));
    CHECK(pb::side_tangent(pb::BoxSide::Floor) == Vec2(1.0, 0.0));
    CHECK(pb::side_tangent(pb::BoxSide::Ceiling) == Vec2(-1.0, 0.0));

    // a sticking impact brings the table's slip to zero on every wall
    const Vec2 v(0.7, -0.4);
    const double r = 0.02, w = 13.0;
    const double table_slip[4] = {-v.y() + r * w, v.y() + r * w, v.x() + r * w, -v.x() + r * w};
    const Vec2 into[4] = {Vec2(-1.0, 0.3), Vec2(1.0, 0.3), Vec2(0.3, -1.0), Vec2(0.3, 1.0)};
    for (int side = 0; side < 4; ++side) {
        const Vec2 t0 = pb::tangent_of(wall_normal(side));
        CHECK(v.dot(t0) + r * w == doctest::Approx(table_slip[side]).epsilon(1e-15));
        Ball b;
        b.v = into[side];
        b.w = w;
        hit(b, side, 0.5, 100.0);  // f_w so large that it always sticks
        const double slip_after = b.v.dot(t0) + b.r * b.w;
        CHECK(std::abs(slip_after) <= kTol * 2.0);
    }
}

TEST_CASE("walls: e_w = 1, f_w = 0 is a mirror reflection with the spin unchanged") {
    // An elastic frictionless wall reverses the normal velocity component,
    // keeps the tangential one, and has no way to touch the spin.
    pb::Rng rng(21);
    for (int side = 0; side < 4; ++side) {
        const Vec2 n = wall_normal(side);
        for (int k = 0; k < 500; ++k) {
            Ball b = random_ball(rng, side);
            const Ball b0 = b;
            const pb::Impulse imp = hit(b, side, 1.0, 0.0);
            CHECK(imp.applied);
            const Vec2 mirror = b0.v - 2.0 * n.dot(b0.v) * n;
            CHECK(close(b.v, mirror, speed_scale(b0), kTol));
            CHECK(b.w == b0.w);
            CHECK(close(b.kinetic(), b0.kinetic(), b0.kinetic(), kTol));
        }
    }
}

TEST_CASE("walls: receding or grazing particles are left exactly unchanged") {
    for (int side = 0; side < 4; ++side) {
        const Vec2 n = wall_normal(side);
        Ball b;
        b.v = -0.3 * n + 0.2 * pb::tangent_of(n);
        b.w = 5.0;
        const Ball b0 = b;
        CHECK_FALSE(hit(b, side, 0.8, 0.5).applied);
        CHECK(b.v == b0.v);
        CHECK(b.w == b0.w);
        b.v = 0.4 * pb::tangent_of(n);  // exactly tangential: n.v = 0
        const Ball b1 = b;
        CHECK_FALSE(hit(b, side, 0.8, 0.5).applied);
        CHECK(b.v == b1.v);
        CHECK(b.w == b1.w);
    }
}

TEST_CASE("walls: floor closed forms of physics.md 3.2") {
    // Floor, v_y < 0. Normal: v_y' = -e_w v_y always.
    // Sticking (|v_x + r w| <= 7/2 f_w (1 + e_w)|v_y|):
    //   v_x' = 5/7 v_x - 2/7 r w,  r w' = -5/7 v_x + 2/7 r w, then rolling (v_x' + r w' = 0).
    // Sliding: v_x' = v_x - s f_w (1 + e_w)|v_y|, w' = w - s 5/(2r) f_w (1 + e_w)|v_y|,
    //   s = sign(v_x + r w).
    SUBCASE("a ball without spin keeps 5/7 of its tangential speed when it sticks") {
        Ball b;
        b.v = Vec2(0.7, -2.0);
        b.w = 0.0;
        hit(b, 2, 0.6, 0.5);  // |u| = 0.7 <= 3.5 * 0.5 * 1.6 * 2 = 5.6: sticks
        CHECK(close(b.v.x(), 0.5, 1.0, kTol));
        CHECK(close(b.v.y(), 1.2, 2.0, kTol));
        CHECK(close(b.r * b.w, -0.5, 1.0, kTol));
        CHECK(close(b.v.x() + b.r * b.w, 0.0, 1.0, kTol));  // rolls away, turning clockwise
    }
    SUBCASE("random hits in both regimes") {
        pb::Rng rng(22);
        int sticking = 0, sliding = 0;
        for (int k = 0; k < 5000; ++k) {
            Ball b = random_ball(rng, 2);
            const double e = rng.uniform(0.0, 1.0), f = rng.uniform(0.0, 1.0);
            const Ball b0 = b;
            const double vx = b0.v.x(), vy = b0.v.y(), rw = b0.r * b0.w;
            hit(b, 2, e, f);
            const double scale = speed_scale(b0);
            CHECK(close(b.v.y(), -e * vy, scale, kTol));
            if (std::abs(vx + rw) <= 3.5 * f * (1.0 + e) * std::abs(vy)) {
                ++sticking;
                CHECK(close(b.v.x(), 5.0 / 7.0 * vx - 2.0 / 7.0 * rw, scale, kTol));
                CHECK(close(b.r * b.w, -5.0 / 7.0 * vx + 2.0 / 7.0 * rw, scale, kTol));
                CHECK(close(b.v.x() + b.r * b.w, 0.0, scale, kTol));
            } else {
                ++sliding;
                const double s = pbtest::sign_of(vx + rw);
                CHECK(close(b.v.x(), vx - s * f * (1.0 + e) * std::abs(vy), scale, kTol));
                CHECK(close(b.w, b0.w - s * 5.0 / (2.0 * b.r) * f * (1.0 + e) * std::abs(vy), scale / b.r, kTol));
                // the slip shrinks without reversing
                CHECK((b.v.x() + b.r * b.w) * s >= -kTol * scale);
            }
        }
        CHECK(sticking > 500);
        CHECK(sliding > 500);
    }
}

TEST_CASE("walls: random hits on all four walls conserve angular momentum about the contact point") {
    // The wall's reaction acts at the contact point x_c = x + r n, so the
    // particle's angular momentum about it, I w + m (x - x_c) x v =
    // I w - m r (n x v), is unchanged. Also: n.v' = -e_w n.v, energy never
    // rises, sticking ends in rolling within the Coulomb cone, sliding uses
    // the full cone.
    pb::Rng rng(23);
    for (int side = 0; side < 4; ++side) {
        const Vec2 n = wall_normal(side);
        const Vec2 t0 = pb::tangent_of(n);
        int sticking = 0, sliding = 0;
        for (int k = 0; k < 3000; ++k) {
            Ball b = random_ball(rng, side);
            const double e = rng.uniform(0.0, 1.0), f = rng.uniform(0.0, 2.0);
            const Ball b0 = b;
            const double u = b0.v.dot(t0) + b0.r * b0.w;
            const double kt = 1.0 / b.m + b.r * b.r / b.I;  // 7/(2m) for a sphere
            const double jn = -(1.0 + e) * b.m * n.dot(b0.v);
            const bool sticks = std::abs(u) / kt <= f * std::abs(jn);
            (sticks ? sticking : sliding)++;
            const pb::Impulse imp = hit(b, side, e, f);
            INFO("side " << side << " trial " << k);
            const double scale = speed_scale(b0) + speed_scale(b);
            const double L0 = b0.I * b0.w - b0.m * b0.r * cross(n, b0.v);
            const double L1 = b.I * b.w - b.m * b.r * cross(n, b.v);
            CHECK(close(L1, L0, b.m * b.r * scale, kTol));
            CHECK(close(n.dot(b.v), -e * n.dot(b0.v), scale, kTol));
            CHECK(close(imp.normal, jn, std::abs(jn), kTol));
            CHECK(b.kinetic() <= b0.kinetic() * (1.0 + kTol));
            const double u_after = b.v.dot(t0) + b.r * b.w;
            if (sticks) {
                CHECK(close(u_after, 0.0, scale, kTol));
                CHECK(std::abs(imp.tangential) <= f * std::abs(imp.normal) * (1.0 + kTol));
            } else {
                CHECK(close(std::abs(imp.tangential), f * std::abs(imp.normal), std::abs(imp.normal), kTol));
                CHECK(u_after * pbtest::sign_of(u) >= -kTol * scale);
            }
            // energy bookkeeping of physics.md 2.5 with m* -> m
            const double dE = -0.5 * b.m * (1.0 - e * e) * std::pow(n.dot(b0.v), 2) +
                              imp.tangential * (u + u_after) / 2.0;
            CHECK(close(b.kinetic() - b0.kinetic(), dE, b0.kinetic(), kTol));
        }
        CHECK(sticking > 300);
        CHECK(sliding > 300);
    }
}

TEST_CASE("walls: a slow impact below the rest velocity is perfectly inelastic") {
    // physics.md 7.3: a resting contact under gravity gains |g| dt of approach
    // speed per step; below the rest velocity the wall removes the normal
    // velocity instead of bouncing it.
    Ball b;
    b.v = Vec2(0.1, -0.003);
    hit(b, 2, 0.8, 0.0, 0.004);
    CHECK(b.v.y() == doctest::Approx(0.0).scale(0.003).epsilon(kTol));
    CHECK(b.v.x() == 0.1);
    b.v = Vec2(0.1, -0.003);
    hit(b, 2, 0.8, 0.0, 0.002);
    CHECK(b.v.y() == doctest::Approx(0.0024).epsilon(kTol));
}
