// Pair collisions, Crowe hard-sphere model (physics.md 2 and 4): the invariants
// of one impulsive collision checked on thousands of random approaching pairs,
// and the closed forms of physics.md 2.5 and 2.6.
//
// Tolerances. Every quantity below is a handful of double-precision operations
// (a dot product, a division by K_t, one multiply-add per component) on inputs
// of order one in their natural scale, so its round-off is a few ulp of that
// scale, ~1e-15. We compare to 1e-12 of the natural scale (the sum of the
// magnitudes that enter the quantity, e.g. m1|v1| + m2|v2| for momentum):
// three orders of headroom over round-off, and still far below any modelling
// error (a wrong factor or sign shows up at 1e-2 or larger).

#include "test_helpers.hpp"

#include "core/collision.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using pb::Vec2;
using pbtest::Body;
using pbtest::close;
using pbtest::cross;

namespace {

constexpr double kTol = 1e-12;

struct PairCase {
    Body a, b;
    double e = 0.0, f = 0.0;
};

// Unequal masses (0.1 to 10 kg, log-uniform) and radii (5 to 50 mm), centres in
// contact along a random normal, velocities up to 2 m/s per component chosen
// until the pair approaches, spins with r|w| up to 2 m/s, e in [0, 1],
// f in [0, 2].
PairCase random_pair(pb::Rng& rng, double kappa = 0.4) {
    PairCase c;
    const double r1 = rng.uniform(0.005, 0.05), r2 = rng.uniform(0.005, 0.05);
    const double m1 = std::pow(10.0, rng.uniform(-1.0, 1.0)), m2 = std::pow(10.0, rng.uniform(-1.0, 1.0));
    const Vec2 x1(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    const double theta = rng.uniform(0.0, 2.0 * pbtest::kPi);
    const Vec2 x2 = x1 + (r1 + r2) * Vec2(std::cos(theta), std::sin(theta));
    const Vec2 n = (x2 - x1).normalized();
    Vec2 v1, v2;
    do {
        v1 = Vec2(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        v2 = Vec2(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
    } while (!(n.dot(v1 - v2) > 1e-3));
    const double w1 = rng.uniform(-2.0, 2.0) / r1, w2 = rng.uniform(-2.0, 2.0) / r2;
    c.a = pbtest::make_body(x1, v1, w1, r1, m1, kappa);
    c.b = pbtest::make_body(x2, v2, w2, r2, m2, kappa);
    c.e = rng.uniform(0.0, 1.0);
    c.f = rng.uniform(0.0, 2.0);
    return c;
}

// The unit normal from 1 to 2, computed from the centres as the simulation does.
Vec2 normal_of(const Body& a, const Body& b) { return (b.x - a.x).normalized(); }

pb::Impulse collide(Body& a, Body& b, double e, double f, double rest_velocity = 0.0) {
    return pb::collide_pair(a.v, a.w, b.v, b.w, normal_of(a, b), a.r, b.r, 1.0 / a.m, 1.0 / b.m, 1.0 / a.I,
                            1.0 / b.I, e, f, rest_velocity);
}

// Signed slip along t0 = z x n at the contact point (physics.md 2.1).
double slip(const Body& a, const Body& b, const Vec2& n) {
    return (a.v - b.v).dot(pb::tangent_of(n)) + a.r * a.w + b.r * b.w;
}

// Total angular momentum about the origin.
double angular_momentum(const Body& a, const Body& b) {
    return a.I * a.w + a.m * cross(a.x, a.v) + b.I * b.w + b.m * cross(b.x, b.v);
}

// The scale of velocities in a pair: everything that can enter v', r w'.
double velocity_scale(const Body& a, const Body& b) {
    return a.v.norm() + b.v.norm() + (a.v - b.v).norm() + a.r * std::abs(a.w) + b.r * std::abs(b.w);
}

// Crowe's closed forms for spheres (physics.md 2.5, "written out for spheres
// in Crowe's notation"), written independently of the impulse form: t is the
// unit slip direction sign(u) t0, |G_ct| = |u|, and n x t is the scalar sign(u).
void crowe_closed_form(Body& a, Body& b, double e, double f) {
    const Vec2 n = normal_of(a, b);
    const Vec2 G = a.v - b.v;
    const double gn = n.dot(G);
    const double u = slip(a, b, n);
    const double s = pbtest::sign_of(u);
    const Vec2 t = s * pb::tangent_of(n);
    const double g_ct = std::abs(u), n_x_t = s;
    const double M = a.m + b.m;
    const bool sliding = g_ct > 3.5 * f * (1.0 + e) * gn;  // Crowe: gn/|G_ct| < 2/(7 f (1+e))
    if (sliding) {
        const Vec2 dv = (n + f * t) * (gn * (1.0 + e));
        a.w -= (5.0 / (2.0 * a.r)) * f * (1.0 + e) * gn * n_x_t * b.m / M;
        b.w -= (5.0 / (2.0 * b.r)) * f * (1.0 + e) * gn * n_x_t * a.m / M;
        a.v -= dv * (b.m / M);
        b.v += dv * (a.m / M);
    } else {
        const Vec2 dv = (1.0 + e) * gn * n + (2.0 / 7.0) * g_ct * t;
        a.w -= (5.0 / (7.0 * a.r)) * g_ct * n_x_t * b.m / M;
        b.w -= (5.0 / (7.0 * b.r)) * g_ct * n_x_t * a.m / M;
        a.v -= dv * (b.m / M);
        b.v += dv * (a.m / M);
    }
}

}  // namespace

TEST_CASE("pair collision: invariants of physics.md 4 on random approaching pairs") {
    // For any masses, radii, spins, 0 <= e <= 1 and f >= 0 an impulsive
    // collision conserves linear momentum, conserves each particle's angular
    // momentum about the contact point (the impulse acts there), restores the
    // normal relative velocity as -e times itself, and loses exactly
    // 1/2 m* (1 - e^2) g_n^2 - J_t (u + u')/2 of kinetic energy. Sticking
    // impacts end with zero slip using no more than the Coulomb limit; sliding
    // impacts use exactly the limit and never reverse the slip.
    pb::Rng rng(20240601);
    const int trials = 20000;
    int sticking = 0, sliding = 0;
    for (int k = 0; k < trials; ++k) {
        const PairCase c = random_pair(rng);
        Body a = c.a, b = c.b;
        const Vec2 n = normal_of(a, b);
        const Vec2 t0 = pb::tangent_of(n);
        const double gn = n.dot(a.v - b.v);
        const double u = slip(a, b, n);
        const double m_star = a.m * b.m / (a.m + b.m);
        const double kt = 1.0 / a.m + 1.0 / b.m + a.r * a.r / a.I + b.r * b.r / b.I;
        const double jn_expected = -(1.0 + c.e) * m_star * gn;
        const bool sticks = std::abs(u) / kt <= c.f * std::abs(jn_expected);
        (sticks ? sticking : sliding)++;

        const Vec2 p_before = a.m * a.v + b.m * b.v;
        const double L1_before = a.I * a.w - a.m * a.r * cross(n, a.v);
        const double L2_before = b.I * b.w + b.m * b.r * cross(n, b.v);
        const double L_before = angular_momentum(a, b);
        const double E_before = a.kinetic() + b.kinetic();
        const double vscale_before = velocity_scale(a, b);
        const Body a0 = a, b0 = b;

        const pb::Impulse imp = collide(a, b, c.e, c.f);
        INFO("trial " << k << " e=" << c.e << " f=" << c.f << " gn=" << gn << " u=" << u);
        REQUIRE(imp.applied);

        const double vscale = vscale_before + velocity_scale(a, b);

        // linear momentum, both components
        const double p_scale = a0.m * a0.v.norm() + b0.m * b0.v.norm() + a.m * a.v.norm() + b.m * b.v.norm();
        CHECK(close(a.m * a.v + b.m * b.v, p_before, p_scale, kTol));

        // angular momentum about the contact point, each particle separately
        const double L1_scale = a.I * (std::abs(a0.w) + std::abs(a.w)) + a.m * a.r * (a0.v.norm() + a.v.norm());
        const double L2_scale = b.I * (std::abs(b0.w) + std::abs(b.w)) + b.m * b.r * (b0.v.norm() + b.v.norm());
        CHECK(close(a.I * a.w - a.m * a.r * cross(n, a.v), L1_before, L1_scale, kTol));
        CHECK(close(b.I * b.w + b.m * b.r * cross(n, b.v), L2_before, L2_scale, kTol));
        // and so the total about the origin
        const double L_scale = L1_scale + L2_scale + a.m * a.x.norm() * (a0.v.norm() + a.v.norm()) +
                               b.m * b.x.norm() * (b0.v.norm() + b.v.norm());
        CHECK(close(angular_momentum(a, b), L_before, L_scale, kTol));

        // normal restitution, n.(v1' - v2') = -e n.(v1 - v2)
        CHECK(close(n.dot(a.v - b.v), -c.e * gn, vscale, kTol));
        CHECK(close(imp.normal, jn_expected, std::abs(jn_expected), kTol));

        // energy: never gained, and the loss is the formula of physics.md 2.5
        const double E_after = a.kinetic() + b.kinetic();
        const double u_after = slip(a, b, n);
        const double dE_formula = -0.5 * m_star * (1.0 - c.e * c.e) * gn * gn +
                                  imp.tangential * (u + u_after) / 2.0;
        CHECK(E_after <= E_before * (1.0 + kTol));
        CHECK(close(E_after - E_before, dE_formula, E_before, kTol));

        const double slip_scale = vscale;
        if (sticks) {
            // the contact point stops slipping; friction within the Coulomb cone
            CHECK(close(u_after, 0.0, slip_scale, kTol));
            CHECK(std::abs(imp.tangential) <= c.f * std::abs(imp.normal) * (1.0 + kTol));
            CHECK(close(imp.tangential, -u / kt, std::abs(u) / kt + std::abs(imp.normal), kTol));
            // sticking: Delta E_t = -u^2 / (2 K_t)
            CHECK(close(imp.tangential * (u + u_after) / 2.0, -u * u / (2.0 * kt), E_before, kTol));
        } else {
            // Coulomb limit for the whole impact; the slip shrinks, keeps its sign
            CHECK(close(std::abs(imp.tangential), c.f * std::abs(imp.normal), std::abs(imp.normal), kTol));
            if (c.f > 0.0) CHECK(pbtest::sign_of(imp.tangential) == -pbtest::sign_of(u));
            CHECK(u_after * pbtest::sign_of(u) >= -kTol * slip_scale);
            CHECK(std::abs(u_after) <= std::abs(u) + kTol * slip_scale);
        }
        // the tangential impulse is along t0 only; spins change by r J_t / I, same sense
        CHECK(close(a.v, a0.v + (imp.normal * n + imp.tangential * t0) / a.m, vscale, kTol));
        CHECK(close(a.w, a0.w + a.r * imp.tangential / a.I, vscale / a.r, kTol));
        CHECK(close(b.w, b0.w + b.r * imp.tangential / b.I, vscale / b.r, kTol));
    }
    // both regimes must really have been exercised (about 3/4 sticking, 1/4 sliding here)
    MESSAGE("random pairs: " << sticking << " sticking, " << sliding << " sliding");
    CHECK(sticking > trials / 10);
    CHECK(sliding > trials / 10);
}

TEST_CASE("pair collision: agrees with Crowe's closed forms for spheres (physics.md 2.5)") {
    // The impulse form and Crowe's written-out sliding / non-sliding formulas
    // are the same algebra; physics.md reports agreement to 2e-13 on 1e5
    // random collisions. Checked at 1e-12 of the velocity scale (and of
    // that scale over r for spins).
    pb::Rng rng(77);
    int sliding = 0, sticking = 0;
    for (int k = 0; k < 20000; ++k) {
        const PairCase c = random_pair(rng);
        Body a = c.a, b = c.b, ca = c.a, cb = c.b;
        const Vec2 n = normal_of(a, b);
        const bool slides = std::abs(slip(a, b, n)) > 3.5 * c.f * (1.0 + c.e) * n.dot(a.v - b.v);
        (slides ? sliding : sticking)++;
        collide(a, b, c.e, c.f);
        crowe_closed_form(ca, cb, c.e, c.f);
        const double vs = velocity_scale(c.a, c.b);
        INFO("trial " << k << (slides ? " sliding" : " sticking"));
        CHECK(close(a.v, ca.v, vs, kTol));
        CHECK(close(b.v, cb.v, vs, kTol));
        CHECK(close(a.w, ca.w, vs / a.r, kTol));
        CHECK(close(b.w, cb.w, vs / b.r, kTol));
    }
    CHECK(sliding > 1000);
    CHECK(sticking > 1000);
}

TEST_CASE("pair collision: e = 1, f = 0 conserves kinetic energy exactly (to round-off)") {
    // With neither normal loss nor friction, Delta E = 0 (physics.md 2.5).
    pb::Rng rng(5);
    for (int k = 0; k < 5000; ++k) {
        const PairCase c = random_pair(rng);
        Body a = c.a, b = c.b;
        const double E0 = a.kinetic() + b.kinetic();
        collide(a, b, 1.0, 0.0);
        CHECK(close(a.kinetic() + b.kinetic(), E0, E0, kTol));
    }
}

TEST_CASE("pair collision: f = 0 leaves spins unchanged, exactly") {
    // Without friction the impulse is along n, which has no moment about the
    // centres: the spins must come out bit-for-bit as they went in.
    pb::Rng rng(6);
    for (int k = 0; k < 2000; ++k) {
        const PairCase c = random_pair(rng);
        Body a = c.a, b = c.b;
        const pb::Impulse imp = collide(a, b, c.e, 0.0);
        CHECK(imp.tangential == 0.0);
        CHECK(a.w == c.a.w);
        CHECK(b.w == c.b.w);
    }
}

TEST_CASE("pair collision: head-on and spin-free (u = 0) gives no tangential impulse and no NaN") {
    // The seed divided by |G_ct|, which is zero here, and turned both particles
    // into NaN (physics.md 2.7 eq. 5). With the signed slip u = 0 the
    // tangential impulse must be exactly zero and the spins untouched, at any f.
    for (const Vec2& n : {Vec2(1.0, 0.0), Vec2(0.0, 1.0), Vec2(-1.0, 0.0), Vec2(0.0, -1.0)}) {
        for (double f : {0.0, 0.5, 2.0}) {
            Body a = pbtest::make_body(Vec2::Zero(), 1.5 * n, 0.0, 0.02, 0.08, 0.4);
            Body b = pbtest::make_body(0.05 * n, -0.5 * n, 0.0, 0.03, 0.3, 0.4);
            const pb::Impulse imp = collide(a, b, 0.7, f);
            CHECK(imp.applied);
            CHECK(imp.tangential == 0.0);
            CHECK(a.w == 0.0);
            CHECK(b.w == 0.0);
            CHECK(a.v.allFinite());
            CHECK(b.v.allFinite());
            CHECK(close(n.dot(a.v - b.v), -0.7 * 2.0, 2.0, kTol));
        }
    }
    // along an oblique normal the slip is only round-off (~1e-16 m/s): finite
    // results, tangential impulse at round-off level
    pb::Rng rng(8);
    for (int k = 0; k < 1000; ++k) {
        const double theta = rng.uniform(0.0, 2.0 * pbtest::kPi);
        const Vec2 n(std::cos(theta), std::sin(theta));
        Body a = pbtest::make_body(Vec2::Zero(), 1.0 * n, 0.0, 0.02, 0.08, 0.4);
        Body b = pbtest::make_body(0.04 * n, -1.0 * n, 0.0, 0.02, 0.08, 0.4);
        const pb::Impulse imp = collide(a, b, 0.5, 1.0);
        CHECK(a.v.allFinite());
        CHECK(std::isfinite(a.w));
        CHECK(std::abs(imp.tangential) <= kTol * std::abs(imp.normal));
    }
}

TEST_CASE("pair collision: a touching pair that separates (n.G <= 0) is left exactly unchanged") {
    // Resolving only approaching pairs is what stops the seed's sticking and
    // vibrating (physics.md 2.7): a receding or purely sliding pair must come
    // out bit-for-bit untouched and report no impulse.
    pb::Rng rng(9);
    for (int k = 0; k < 2000; ++k) {
        PairCase c = random_pair(rng);
        // reflect the relative velocity's normal part so that the pair recedes
        const Vec2 n = normal_of(c.a, c.b);
        const double gn = n.dot(c.a.v - c.b.v);
        c.a.v -= 2.0 * gn * n;
        if (!(n.dot(c.a.v - c.b.v) <= 0.0)) continue;
        Body a = c.a, b = c.b;
        const pb::Impulse imp = collide(a, b, c.e, c.f);
        CHECK_FALSE(imp.applied);
        CHECK(a.v == c.a.v);
        CHECK(b.v == c.b.v);
        CHECK(a.w == c.a.w);
        CHECK(b.w == c.b.w);
    }
    // exactly tangential relative motion (g_n = 0), with spin and friction
    Body a = pbtest::make_body(Vec2::Zero(), Vec2(0.0, 1.0), 3.0, 0.02, 0.08, 0.4);
    Body b = pbtest::make_body(Vec2(0.04, 0.0), Vec2(0.0, -1.0), -2.0, 0.02, 0.08, 0.4);
    const Body a0 = a, b0 = b;
    CHECK_FALSE(collide(a, b, 0.5, 1.0).applied);
    CHECK(a.v == a0.v);
    CHECK(b.v == b0.v);
    CHECK(a.w == a0.w);
    CHECK(b.w == b0.w);
}

TEST_CASE("pair collision: swapping the labels gives the same physical result") {
    // Particle 2 seen as particle 1: n -> -n, G -> -G, t0 -> -t0, the slip u
    // and both impulse components are the same, and each particle ends with
    // the same velocity and spin. Only the order of additions differs, so
    // the agreement is to round-off.
    pb::Rng rng(10);
    for (int k = 0; k < 5000; ++k) {
        const PairCase c = random_pair(rng);
        Body a = c.a, b = c.b, sa = c.a, sb = c.b;
        const pb::Impulse i12 = collide(a, b, c.e, c.f);
        const pb::Impulse i21 = collide(sb, sa, c.e, c.f);
        const double vs = velocity_scale(c.a, c.b);
        CHECK(close(i12.normal, i21.normal, std::abs(i12.normal), kTol));
        CHECK(close(i12.tangential, i21.tangential, std::abs(i12.normal) * (1.0 + c.f), kTol));
        CHECK(close(a.v, sa.v, vs, kTol));
        CHECK(close(b.v, sb.v, vs, kTol));
        CHECK(close(a.w, sa.w, vs / a.r, kTol));
        CHECK(close(b.w, sb.w, vs / b.r, kTol));
    }
}

TEST_CASE("pair collision: rotating the configuration rotates the result") {
    // The model has no preferred direction: rotate every position and velocity
    // by the same angle, leave the spins (z components) alone, and the
    // post-collision velocities are the rotated ones, the spins the same.
    pb::Rng rng(11);
    for (int k = 0; k < 5000; ++k) {
        const PairCase c = random_pair(rng);
        const double angle = rng.uniform(0.0, 2.0 * pbtest::kPi);
        Body a = c.a, b = c.b, ra = c.a, rb = c.b;
        ra.x = pbtest::rotate(ra.x, angle);
        rb.x = pbtest::rotate(rb.x, angle);
        ra.v = pbtest::rotate(ra.v, angle);
        rb.v = pbtest::rotate(rb.v, angle);
        collide(a, b, c.e, c.f);
        collide(ra, rb, c.e, c.f);
        const double vs = velocity_scale(c.a, c.b);
        CHECK(close(pbtest::rotate(a.v, angle), ra.v, vs, kTol));
        CHECK(close(pbtest::rotate(b.v, angle), rb.v, vs, kTol));
        CHECK(close(a.w, ra.w, vs / a.r, kTol));
        CHECK(close(b.w, rb.w, vs / b.r, kTol));
    }
}

TEST_CASE("pair collision: equal masses, e = 1, f = 0 exchange the normal velocities") {
    // The one case in which the seed's eq. (2) is right: an elastic,
    // frictionless hit between equal masses swaps the velocity components along
    // n and keeps the tangential ones; head-on, the velocities are exchanged.
    SUBCASE("head-on along the x axis") {
        Body a = pbtest::make_body(Vec2(0.0, 0.0), Vec2(0.3, 0.0), 0.0, 0.02, 0.0837758, 0.4);
        Body b = pbtest::make_body(Vec2(0.04, 0.0), Vec2(-0.1, 0.0), 0.0, 0.02, 0.0837758, 0.4);
        collide(a, b, 1.0, 0.0);
        CHECK(close(a.v, Vec2(-0.1, 0.0), 0.4, kTol));
        CHECK(close(b.v, Vec2(0.3, 0.0), 0.4, kTol));
    }
    SUBCASE("random normals, oblique velocities, unequal radii") {
        pb::Rng rng(12);
        for (int k = 0; k < 2000; ++k) {
            PairCase c = random_pair(rng);
            c.b.m = c.a.m;
            c.b.I = 0.4 * c.b.m * c.b.r * c.b.r;
            Body a = c.a, b = c.b;
            const Vec2 n = normal_of(a, b);
            const Vec2 t0 = pb::tangent_of(n);
            collide(a, b, 1.0, 0.0);
            const double vs = velocity_scale(c.a, c.b);
            CHECK(close(a.v.dot(n), c.b.v.dot(n), vs, kTol));
            CHECK(close(b.v.dot(n), c.a.v.dot(n), vs, kTol));
            CHECK(close(a.v.dot(t0), c.a.v.dot(t0), vs, kTol));
            CHECK(close(b.v.dot(t0), c.b.v.dot(t0), vs, kTol));
        }
    }
}

TEST_CASE("pair collision: disks (I = m r^2 / 2) stick with J_t = -(1/3) m* u") {
    // For disks K_t = 3/m*, so a sticking impact has J_t = -m* u / 3, the slide
    // criterion is |u| > 3 f (1 + e) g_n, and the spin changes by 2 J_t/(m r)
    // (physics.md 2.6).
    pb::Rng rng(13);
    int sticking = 0, sliding = 0;
    for (int k = 0; k < 5000; ++k) {
        const PairCase c = random_pair(rng, 0.5);
        Body a = c.a, b = c.b;
        const Vec2 n = normal_of(a, b);
        const double gn = n.dot(a.v - b.v), u = slip(a, b, n);
        const double m_star = a.m * b.m / (a.m + b.m);
        const pb::Impulse imp = collide(a, b, c.e, c.f);
        const double scale = m_star * (std::abs(u) + gn) * (1.0 + c.f);
        if (std::abs(u) <= 3.0 * c.f * (1.0 + c.e) * gn) {
            ++sticking;
            CHECK(close(imp.tangential, -m_star * u / 3.0, scale, kTol));
            CHECK(close(slip(a, b, n), 0.0, velocity_scale(c.a, c.b), kTol));
        } else {
            ++sliding;
            CHECK(close(imp.tangential, -pbtest::sign_of(u) * c.f * (1.0 + c.e) * m_star * gn, scale, kTol));
        }
        CHECK(close(a.w - c.a.w, 2.0 * imp.tangential / (a.m * a.r), velocity_scale(c.a, c.b) / a.r, kTol));
        CHECK(close(b.w - c.b.w, 2.0 * imp.tangential / (b.m * b.r), velocity_scale(c.a, c.b) / b.r, kTol));
    }
    CHECK(sticking > 500);
    CHECK(sliding > 500);
}

TEST_CASE("pair collision: impacts slower than the rest velocity are perfectly inelastic") {
    // physics.md 7.3: below the rest velocity the normal relative velocity is
    // removed (e -> 0); above it the restitution applies.
    Body a = pbtest::make_body(Vec2::Zero(), Vec2(0.002, 0.0), 0.0, 0.02, 0.1, 0.4);
    Body b = pbtest::make_body(Vec2(0.04, 0.0), Vec2::Zero(), 0.0, 0.02, 0.1, 0.4);
    Body a2 = a, b2 = b;
    collide(a, b, 0.8, 0.0, 0.004);
    CHECK(close(a.v.x() - b.v.x(), 0.0, 0.002, kTol));
    collide(a2, b2, 0.8, 0.0, 0.001);
    CHECK(close(a2.v.x() - b2.v.x(), -0.8 * 0.002, 0.002, kTol));
}
