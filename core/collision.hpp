// Impulsive hard-sphere collisions: the Crowe et al. model (physics.md 2 and 3)
// and the seed report's rules, kept only to reproduce its figures. Pure
// functions of velocities and constants; positions are never changed here.
#pragma once

#include "state.hpp"

#include <cmath>

namespace pb {

// The impulse a collision applied to particle 1 (particle 2 got the opposite),
// in the contact frame: J = normal n + tangential t0, t0 = z x n.
struct Impulse {
    bool applied = false;
    double normal = 0.0;      // J_n, N s (negative for an approaching pair)
    double tangential = 0.0;  // J_t, N s along t0
};

// Unit tangent t0 = z x n (n turned by +90 degrees).
inline Vec2 tangent_of(const Vec2& n) { return Vec2(-n.y(), n.x()); }

// Crowe tangential impulse for a slip u (signed, along t0), normal impulse jn
// and compliance K_t = 1/m1 + 1/m2 + r1^2/I1 + r2^2/I2: sticking if the
// friction available suffices, else sliding at the Coulomb limit
// (physics.md 2.4). Safe at u = 0.
inline double tangential_impulse(double slip, double jn, double friction, double kt) {
    const double stick = std::abs(slip) / kt;
    const double slide = friction * std::abs(jn);
    const double magnitude = stick < slide ? stick : slide;
    return slip > 0.0 ? -magnitude : (slip < 0.0 ? magnitude : 0.0);
}

// Particle-particle collision, Crowe hard-sphere model (physics.md 2.5).
// n: unit normal from 1 to 2. Acts only on an approaching pair (n.(v1-v2) > 0).
// Impacts slower than rest_velocity are perfectly inelastic (physics.md 7.3).
inline Impulse collide_pair(Vec2& v1, double& omega1, Vec2& v2, double& omega2, const Vec2& n,
                            double r1, double r2, double inv_m1, double inv_m2, double inv_I1,
                            double inv_I2, double restitution, double friction,
                            double rest_velocity = 0.0) {
    Impulse out;
    const Vec2 G = v1 - v2;
    const double gn = n.dot(G);
    if (!(gn > 0.0)) return out;  // touching but separating: nothing
    const double e = gn < rest_velocity ? 0.0 : restitution;
    const double reduced_mass = 1.0 / (inv_m1 + inv_m2);
    out.applied = true;
    out.normal = -(1.0 + e) * reduced_mass * gn;
    Vec2 J = out.normal * n;
    if (friction > 0.0) {
        const Vec2 t0 = tangent_of(n);
        const double slip = G.dot(t0) + r1 * omega1 + r2 * omega2;
        const double kt = inv_m1 + inv_m2 + r1 * r1 * inv_I1 + r2 * r2 * inv_I2;
        out.tangential = tangential_impulse(slip, out.normal, friction, kt);
        J += out.tangential * t0;
        // both spins change in the same sense (physics.md 2.2)
        omega1 += r1 * out.tangential * inv_I1;
        omega2 += r2 * out.tangential * inv_I2;
    }
    v1 += J * inv_m1;
    v2 -= J * inv_m2;
    return out;
}

// Particle-wall collision: the wall is a partner of infinite mass at rest
// (physics.md 3.1). n: unit vector from the centre towards the wall.
inline Impulse collide_wall(Vec2& v, double& omega, const Vec2& n, double r, double inv_m,
                            double inv_I, double restitution, double friction,
                            double rest_velocity = 0.0) {
    Impulse out;
    const double gn = n.dot(v);
    if (!(gn > 0.0)) return out;
    const double e = gn < rest_velocity ? 0.0 : restitution;
    out.applied = true;
    out.normal = -(1.0 + e) * gn / inv_m;
    Vec2 J = out.normal * n;
    if (friction > 0.0) {
        const Vec2 t0 = tangent_of(n);
        const double slip = v.dot(t0) + r * omega;
        const double kt = inv_m + r * r * inv_I;
        out.tangential = tangential_impulse(slip, out.normal, friction, kt);
        J += out.tangential * t0;
        omega += r * out.tangential * inv_I;
    }
    v += J * inv_m;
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
