// Fluid forces and time integration (physics.md 5, 5.8, 7.1) on one particle
// far from every wall: each test narrates the analytic solution, runs the
// Simulation at two or more time steps, and checks both the error and how it
// shrinks with dt (the integrator's order).
//
// Orders. Euler and symplectic Euler take the drag rate and lift at the start
// of the step: first order, so the error at dt = 1e-4 must be about 10 times
// smaller than at 1e-3 (we accept 7 to 13). Velocity Verlet takes them at the
// midpoint of each half kick: second order, about 100 times smaller (we accept
// more than 60). Gravity alone and linear drag are integrated exactly by the
// exponential update, and there the check is agreement to round-off at every
// dt instead.

#include "test_helpers.hpp"

#include "core/forces.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

using pb::Vec2;
using pbtest::kPi;

namespace {

constexpr double g = 9.81;
constexpr double kGlass = 2500.0;  // kg/m^3

const pb::Integrator kMethods[3] = {pb::Integrator::Euler, pb::Integrator::SymplecticEuler,
                                    pb::Integrator::VelocityVerlet};
const char* method_name(pb::Integrator m) { return pb::to_string(m); }

// A double as TOML text that reads back to the same value.
std::string number(double x) {
    std::ostringstream out;
    out.precision(17);
    out << x;
    return out.str();
}

// Steps sim until t_end (a whole number of steps), calling each(state) after every step.
void step_until(pb::Simulation& sim, double t_end, const std::function<void(const pb::State&)>& each) {
    const long n = std::lround(t_end / sim.scene().integrator.dt);
    for (long k = 0; k < n; ++k) {
        sim.step();
        each(sim.state());
    }
}

// Terminal velocity with Schiller-Naumann drag, by bisection of
// 3 pi mu d phi(Re) v = (rho_p - rho_f) V g (physics.md 5.8); the drag side
// increases monotonically with v.
double schiller_naumann_terminal(double r, double rho_p, double rho_f, double mu) {
    const double d = 2.0 * r, V = 4.0 / 3.0 * kPi * r * r * r;
    const double weight = (rho_p - rho_f) * V * g;
    double lo = 0.0, hi = 100.0;
    for (int k = 0; k < 200; ++k) {
        const double v = 0.5 * (lo + hi);
        const double drag = 3.0 * kPi * mu * d * pb::schiller_naumann_phi(rho_f * v * d / mu) * v;
        (drag > weight ? hi : lo) = v;
    }
    return 0.5 * (lo + hi);
}

// A particle of radius r (glass) at rest high in a huge box, under gravity, in
// a fluid preset with the given drag model and buoyancy on.
pb::Scene falling_in(const char* preset, pb::DragModel drag, double r, double dt, bool added_mass = false) {
    pb::Scene s = pbtest::single_particle_scene(r, kGlass, Vec2(5000.0, 5000.0), Vec2::Zero());
    pbtest::set_fluid(s, preset, drag);
    s.fluid.drag_coefficient = 0.44;
    s.fluid.buoyancy = true;
    s.fluid.added_mass = added_mass;
    s.forces.gravity = Vec2(0.0, -g);
    s.integrator.dt = dt;
    return s;
}

// Checks a convergence ratio err(dt)/err(dt/10) against the order p.
void check_order(double coarse, double fine, int order, const std::string& what) {
    const double ratio = coarse / fine;
    MESSAGE(what << ": error " << coarse << " at dt, " << fine << " at dt/10, ratio " << ratio);
    if (order == 1) {
        CHECK(ratio > 7.0);
        CHECK(ratio < 13.0);
    } else {
        CHECK(ratio > 60.0);
    }
}

}  // namespace

TEST_CASE("forces: free fall from rest, t = sqrt(2h/g), impact speed sqrt(2gh)") {
    // No fluid. Symplectic Euler puts the particle at y0 - g dt^2 n(n+1)/2
    // after n steps, i.e. half a step ahead of the parabola, and forward Euler
    // half a step behind: both reach the level h below the start within
    // dt/2 (plus the linear interpolation between steps, ~dt^2). Velocity
    // Verlet is exact for constant gravity; its only error is that of
    // interpolating a parabola linearly, g dt^2/8 in height, i.e.
    // dt^2/(8 t) in time. The speed is exact for all three (v += g dt).
    const double h = 1.0;
    const double t_exact = std::sqrt(2.0 * h / g), v_exact = std::sqrt(2.0 * g * h);
    for (pb::Integrator method : kMethods) {
        double err[2];
        int k = 0;
        for (double dt : {1e-3, 1e-4}) {
            pb::Scene s = pbtest::single_particle_scene(0.02, kGlass, Vec2(5000.0, 5000.0), Vec2::Zero());
            s.forces.gravity = Vec2(0.0, -g);
            s.integrator.method = method;
            s.integrator.dt = dt;
            pb::Simulation sim(s);
            const double level = 5000.0 - h;
            double t_prev = 0.0, y_prev = 5000.0, vy_prev = 0.0, t_hit = -1.0, v_hit = 0.0;
            step_until(sim, 0.6, [&](const pb::State& st) {
                const double y = st.position[0].y();
                if (t_hit < 0.0 && y <= level) {
                    const double frac = (y_prev - level) / (y_prev - y);
                    t_hit = t_prev + frac * (st.time - t_prev);
                    v_hit = -(vy_prev + frac * (st.velocity[0].y() - vy_prev));
                }
                t_prev = st.time;
                y_prev = y;
                vy_prev = st.velocity[0].y();
            });
            INFO(method_name(method) << " dt=" << dt);
            REQUIRE(t_hit > 0.0);
            err[k++] = std::abs(t_hit - t_exact);
            CHECK(v_hit == doctest::Approx(v_exact).epsilon(g * dt / v_exact));
            if (method == pb::Integrator::VelocityVerlet)
                CHECK(err[k - 1] <= dt * dt / (8.0 * t_exact) * 1.01 + 1e-12);
            else
                CHECK(err[k - 1] <= 0.5 * dt * 1.01 + dt * dt);
        }
        if (method != pb::Integrator::VelocityVerlet) check_order(err[0], err[1], 1, method_name(method));
    }
}

TEST_CASE("forces: terminal velocities (quadratic, Stokes-regime and Schiller-Naumann)") {
    // At steady state the exponential update v -> v e^{-beta h} + a h (1 - e^{-beta h})/(beta h)
    // has the fixed point v = a / beta(v), which is exactly the terminal
    // velocity, at any dt: so after many relaxation times the simulated speed
    // must equal the analytic (or bisected) terminal velocity to round-off
    // (we allow 1e-9 relative) at dt = 1e-3 and 1e-4 alike.
    SUBCASE("quadratic drag, glass r = 20 mm in water, C_D = 0.44, buoyancy") {
        // v_t = sqrt((8/3) r g (rho_p - rho_f) / (rho_f C_D)) = 1.3375 m/s
        const double rho_f = 998.2;
        const double vt = std::sqrt(8.0 / 3.0 * 0.02 * g * (kGlass - rho_f) / (rho_f * 0.44));
        CHECK(vt == doctest::Approx(1.338).epsilon(5e-4));
        for (double dt : {1e-3, 1e-4}) {
            pb::Simulation sim(falling_in("water", pb::DragModel::Quadratic, 0.02, dt));
            step_until(sim, 5.0, [](const pb::State&) {});  // g' t / v_t = 22
            CHECK(-sim.state().velocity[0].y() == doctest::Approx(vt).epsilon(1e-9));
            CHECK(sim.state().velocity[0].x() == 0.0);
        }
    }
    SUBCASE("Schiller-Naumann, glass r = 20 mm: water 1.338 m/s, glycerol 0.397 m/s (physics.md 5.8)") {
        struct Case { const char* preset; double quoted; };
        for (const Case c : {Case{"water", 1.338}, Case{"glycerol", 0.397}}) {
            const auto fl = *pb::find_fluid_preset(c.preset);
            const double vt = schiller_naumann_terminal(0.02, kGlass, fl.density, fl.viscosity);
            // the quoted values have three significant figures
            CHECK(vt == doctest::Approx(c.quoted).epsilon(0.5e-3 / c.quoted * 1.01));
            for (double dt : {1e-3, 1e-4}) {
                pb::Simulation sim(falling_in(c.preset, pb::DragModel::SchillerNaumann, 0.02, dt));
                step_until(sim, 5.0, [](const pb::State&) {});
                INFO(c.preset << " dt=" << dt);
                CHECK(-sim.state().velocity[0].y() == doctest::Approx(vt).epsilon(1e-9));
            }
        }
    }
    SUBCASE("Stokes regime: glass r = 1 mm in glycerol (Re ~ 3e-3, tau_p = 0.39 ms, also at dt >> tau_p)") {
        // Stokes: v_t = 2 r^2 g (rho_p - rho_f)/(9 mu) = 1.916 mm/s. Schiller-
        // Naumann adds the factor phi(Re) = 1 + 0.15 Re^0.687 to the drag, here
        // 1.003, so its terminal velocity lies between v_Stokes/phi(Re_Stokes)
        // and v_Stokes. dt = 1e-2 is 25 tau_p: explicit drag would blow up,
        // the exponential update must not.
        const auto fl = *pb::find_fluid_preset("glycerol");
        const double r = 1e-3;
        const double v_stokes = 2.0 * r * r * g * (kGlass - fl.density) / (9.0 * fl.viscosity);
        const double re_stokes = fl.density * v_stokes * 2.0 * r / fl.viscosity;
        const double vt = schiller_naumann_terminal(r, kGlass, fl.density, fl.viscosity);
        for (double dt : {1e-2, 1e-3, 1e-4}) {
            pb::Simulation sim(falling_in("glycerol", pb::DragModel::SchillerNaumann, r, dt));
            step_until(sim, 0.1, [](const pb::State&) {});  // 250 tau_p
            const double v = -sim.state().velocity[0].y();
            INFO("dt=" << dt);
            CHECK(v == doctest::Approx(vt).epsilon(1e-9));
            CHECK(v <= v_stokes);
            CHECK(v >= v_stokes / pb::schiller_naumann_phi(re_stokes));
            CHECK(v == doctest::Approx(v_stokes).epsilon(0.005));
        }
    }
}

TEST_CASE("forces: fall from rest with quadratic drag, v = v_t tanh(g' t / v_t); integrator orders") {
    // Glass r = 20 mm in water, C_D = 0.44, buoyancy: g' = g (1 - rho_f/rho_p)
    // = 5.89 m/s^2, v_t = 1.3375 m/s; distance (v_t^2/g') ln cosh(g' t/v_t).
    // Over the first second (4.4 relaxation times v_t/g') the largest error
    // in v and y is first order in dt for Euler and symplectic Euler (their
    // velocity updates are the same; only the drift differs) and second
    // order for velocity Verlet. The first-order velocity error is bounded
    // by the change of the drag rate over one step, ~ (g'/v_t) g' dt t
    // at most: we require |dv| < g' dt.
    const double rho_f = 998.2;
    const double gp = g * (1.0 - rho_f / kGlass);
    const double vt = std::sqrt(8.0 / 3.0 * 0.02 * g * (kGlass - rho_f) / (rho_f * 0.44));
    for (pb::Integrator method : kMethods) {
        double ev[2], ey[2];
        int k = 0;
        for (double dt : {1e-3, 1e-4}) {
            pb::Scene s = falling_in("water", pb::DragModel::Quadratic, 0.02, dt);
            s.integrator.method = method;
            pb::Simulation sim(s);
            double max_ev = 0.0, max_ey = 0.0;
            step_until(sim, 1.0, [&](const pb::State& st) {
                const double z = gp * st.time / vt;
                max_ev = std::max(max_ev, std::abs(-st.velocity[0].y() - vt * std::tanh(z)));
                max_ey = std::max(max_ey, std::abs(5000.0 - st.position[0].y() - vt * vt / gp * std::log(std::cosh(z))));
            });
            ev[k] = max_ev;
            ey[k] = max_ey;
            INFO(method_name(method) << " dt=" << dt);
            CHECK(max_ev < gp * dt);
            CHECK(max_ey < vt * dt);
            ++k;
        }
        const int order = method == pb::Integrator::VelocityVerlet ? 2 : 1;
        check_order(ev[0], ev[1], order, std::string(method_name(method)) + " velocity");
        check_order(ey[0], ey[1], order, std::string(method_name(method)) + " position");
    }
}

TEST_CASE("forces: horizontal deceleration by quadratic drag, v0/(1 + t/tau_q), Ubar = 0.2 at 4 tau_q") {
    // No gravity. Glass r = 20 mm in water, C_D = 0.5, v0 = 1 m/s:
    // tau_q = 8 rho_p r / (3 rho_f C_D v0) = 0.2671 s, so a single particle's
    // Ubar reaches 0.2 at 4 tau_q = 1.069 s (the same form as Haff's law).
    // The frozen-rate update e^{-k v h} differs from the exact one-step
    // 1/(1 + k v h) at second order per step: first order overall.
    const double rho_f = 998.2, v0 = 1.0;
    const double tau_q = 8.0 * kGlass * 0.02 / (3.0 * rho_f * 0.5 * v0);
    for (pb::Integrator method : kMethods) {
        double ev[2], etau[2];
        int k = 0;
        for (double dt : {1e-3, 1e-4}) {
            pb::Scene s = pbtest::single_particle_scene(0.02, kGlass, Vec2(5000.0, 5000.0), Vec2(v0, 0.0));
            pbtest::set_fluid(s, "water", pb::DragModel::Quadratic);
            s.fluid.drag_coefficient = 0.5;
            s.integrator.method = method;
            s.integrator.dt = dt;
            s.run.t_max = 3.0;
            s.run.stop_at_ubar = 0.0;
            pb::Simulation sim(s);
            double max_ev = 0.0;
            // drive it through run_simulation so tau comes from the run loop
            const pb::RunResult res = pb::run_simulation(sim, [&](const pb::Sample& smp) {
                max_ev = std::max(max_ev, std::abs(smp.u_avg - v0 / (1.0 + smp.t / tau_q)));
            });
            INFO(method_name(method) << " dt=" << dt);
            REQUIRE(res.tau.has_value());
            ev[k] = max_ev;
            etau[k] = std::abs(*res.tau - 4.0 * tau_q);
            // the error of tau is that of v near t = 4 tau_q divided by the slope
            // of Ubar there, 1/(25 tau_q): at most 25 tau_q times the velocity error bound
            CHECK(max_ev < v0 * dt / tau_q);
            CHECK(etau[k] < 25.0 * tau_q * v0 * dt / tau_q);
            CHECK(sim.state().velocity[0].y() == 0.0);
            ++k;
        }
        const int order = method == pb::Integrator::VelocityVerlet ? 2 : 1;
        check_order(ev[0], ev[1], order, std::string(method_name(method)) + " v(t)");
        check_order(etau[0], etau[1], order, std::string(method_name(method)) + " tau");
    }
}

TEST_CASE("forces: linear (Stokes) drag, v0 e^{-t/tau_p}, Ubar = 0.2 at tau_p ln 5") {
    // Glass r = 5 mm in glycerol, v0 = 1 um/s: Re = 9e-6, so Schiller-Naumann
    // is Stokes drag up to phi - 1 = 0.15 Re^0.687 = 5e-5; tau_p =
    // rho_p d^2 / (18 mu) = 9.85 ms. The exponential update is exact for
    // linear drag, so at any dt the speed lies between v0 e^{-phi0 t/tau_p}
    // (phi frozen at its initial, largest value) and v0 e^{-t/tau_p}, to
    // round-off: a bracket of relative width (phi0 - 1) t/tau_p. tau from
    // the run loop is linearly interpolated on a convex curve: late by at
    // most dt^2/(8 tau_p) in time, plus the bracket.
    const auto fl = *pb::find_fluid_preset("glycerol");
    const double r = 5e-3, v0 = 1e-6;
    const double tau_p = kGlass * 4.0 * r * r / (18.0 * fl.viscosity);
    const double phi0 = pb::schiller_naumann_phi(fl.density * v0 * 2.0 * r / fl.viscosity);
    CHECK(phi0 - 1.0 < 1e-4);
    for (double dt : {1e-3, 1e-4}) {
        pb::Scene s = pbtest::single_particle_scene(r, kGlass, Vec2(5000.0, 5000.0), Vec2(0.0, v0));
        pbtest::set_fluid(s, "glycerol", pb::DragModel::SchillerNaumann);
        s.integrator.dt = dt;
        s.run.t_max = 0.05;
        pb::Simulation sim(s);
        bool inside = true;
        const pb::RunResult res = pb::run_simulation(sim, [&](const pb::Sample& smp) {
            const double stokes = v0 * std::exp(-smp.t / tau_p);
            const double lower = stokes * std::exp(-(phi0 - 1.0) * smp.t / tau_p);
            if (smp.u_avg > stokes * (1.0 + 1e-12) || smp.u_avg < lower * (1.0 - 1e-12)) inside = false;
        });
        INFO("dt=" << dt);
        CHECK(inside);
        REQUIRE(res.tau.has_value());
        const double tau_expected = tau_p * std::log(5.0);
        CHECK(std::abs(*res.tau - tau_expected) <= dt * dt / (8.0 * tau_p) + (phi0 - 1.0) * tau_expected + 1e-12);
    }
}

TEST_CASE("forces: added mass slows the transient by (rho_p + C_A rho_f)/rho_p") {
    // With added mass the inertia is m + C_A rho_f V: terminal velocities are
    // unchanged, and the time scale of every transient grows by
    // (rho_p + C_A rho_f)/rho_p = 1.1996 for glass in water, 1.2522 in glycerol.
    SUBCASE("quadratic drag, glass in water: v = v_t tanh(g'' t / v_t)") {
        const double rho_f = 998.2;
        const double factor = (kGlass + 0.5 * rho_f) / kGlass;
        const double g2 = g * (kGlass - rho_f) / (kGlass + 0.5 * rho_f);
        const double vt = std::sqrt(8.0 / 3.0 * 0.02 * g * (kGlass - rho_f) / (rho_f * 0.44));
        double err[2];
        int k = 0;
        for (double dt : {1e-3, 1e-4}) {
            double t_half[2];
            for (int am = 0; am < 2; ++am) {
                pb::Simulation sim(falling_in("water", pb::DragModel::Quadratic, 0.02, dt, am == 1));
                double t_prev = 0.0, v_prev = 0.0, max_ev = 0.0;
                t_half[am] = -1.0;
                step_until(sim, 1.5, [&](const pb::State& st) {
                    const double v = -st.velocity[0].y();
                    if (am == 1) max_ev = std::max(max_ev, std::abs(v - vt * std::tanh(g2 * st.time / vt)));
                    if (t_half[am] < 0.0 && v >= 0.5 * vt)
                        t_half[am] = t_prev + (0.5 * vt - v_prev) / (v - v_prev) * (st.time - t_prev);
                    t_prev = st.time;
                    v_prev = v;
                });
                if (am == 1) {
                    err[k] = max_ev;
                    CHECK(max_ev < g2 * dt);
                    // not yet terminal at 1.5 s: 1 - tanh(z) = 2 e^{-2z}, z = g'' t / v_t = 5.5
                    const double z = g2 * 1.5 / vt;
                    CHECK(-sim.state().velocity[0].y() == doctest::Approx(vt).epsilon(2.0 * std::exp(-2.0 * z) + 2.0 * dt));
                }
            }
            INFO("dt=" << dt);
            // time to half the terminal velocity: (v_t/g') atanh(1/2), times the factor
            CHECK(t_half[1] / t_half[0] == doctest::Approx(factor).epsilon(20.0 * dt));
            CHECK(t_half[1] == doctest::Approx(vt / g2 * std::atanh(0.5)).epsilon(20.0 * dt));
            ++k;
        }
        check_order(err[0], err[1], 1, "added mass, quadratic v(t)");
    }
    SUBCASE("Stokes regime, glass r = 5 mm in glycerol: e-folding time tau_p (1 + C_A rho_f/rho_p)") {
        const auto fl = *pb::find_fluid_preset("glycerol");
        const double r = 5e-3, v0 = 1e-6;
        const double tau = kGlass * 4.0 * r * r / (18.0 * fl.viscosity) * (kGlass + 0.5 * fl.density) / kGlass;
        pb::Scene s = pbtest::single_particle_scene(r, kGlass, Vec2(5000.0, 5000.0), Vec2(v0, 0.0));
        pbtest::set_fluid(s, "glycerol", pb::DragModel::SchillerNaumann);
        s.fluid.added_mass = true;
        s.integrator.dt = 1e-4;
        pb::Simulation sim(s);
        step_until(sim, 0.02, [](const pb::State&) {});
        // as in the Stokes test: exact exponential up to phi - 1 < 1e-4 per tau
        CHECK(sim.state().velocity[0].x() / v0 == doctest::Approx(std::exp(-0.02 / tau)).epsilon(2e-4 * 0.02 / tau));
    }
}

TEST_CASE("forces: Magnus lift direction and magnitude (physics.md 5.4)") {
    // F_L = pi r^3 rho_f w (z x v) while the spin ratio d|w|/|v| is below
    // C_L,max = 0.4: an acceleration (3/4)(rho_f/rho_p) w v, 0.3 w v for glass
    // in water. Moving right with w > 0 (backspin) lifts up; w < 0 pushes
    // down; moving up with w > 0 pushes left. Above the cap the lift is
    // 1/2 rho_f A C_L,max |v|^2 / m.
    const double rho_f = 998.2, r = 0.02;
    pb::Scene s = pbtest::single_particle_scene(r, kGlass, Vec2(5000.0, 5000.0), Vec2(2.0, 0.0), 10.0);
    pbtest::set_fluid(s, "water", pb::DragModel::Off);
    s.fluid.lift = pb::LiftModel::Magnus;
    const pb::State st = pb::make_initial_state(s);
    pb::ForceModel fm;
    fm.build(s, st);
    const double k = 0.75 * rho_f / kGlass;
    struct Case { Vec2 v; double w; Vec2 expected; };
    const Case cases[] = {
        {Vec2(2.0, 0.0), 10.0, Vec2(0.0, k * 10.0 * 2.0)},    // right, backspin: up
        {Vec2(2.0, 0.0), -10.0, Vec2(0.0, -k * 10.0 * 2.0)},  // right, topspin: down
        {Vec2(0.0, 2.0), 10.0, Vec2(-k * 10.0 * 2.0, 0.0)},   // up, counter-clockwise: left
        {Vec2(-1.5, 1.5), 5.0, k * 5.0 * Vec2(-1.5, -1.5)},   // general: k w (z x v)
    };
    for (const Case& c : cases) {
        pb::State probe = st;
        probe.omega[0] = c.w;
        const Vec2 a = fm.other_acceleration(probe, 0, c.v);
        CHECK(pbtest::close(a, c.expected, c.expected.norm(), 1e-12));
    }
    CHECK(k * 10.0 * 2.0 == doctest::Approx(0.3 * 998.2 / 1000.0 * 20.0));
    // capped: spin ratio 0.04 * 100 / 2 = 2 > 0.4
    pb::State probe = st;
    probe.omega[0] = 100.0;
    const double capped = 3.0 * rho_f / (8.0 * kGlass * r) * 0.4 * 4.0;
    CHECK(pbtest::close(fm.other_acceleration(probe, 0, Vec2(2.0, 0.0)), Vec2(0.0, capped), capped, 1e-12));
    // at rest there is no lift and no NaN
    const Vec2 a0 = fm.other_acceleration(probe, 0, Vec2::Zero());
    CHECK(a0 == Vec2::Zero());
}

TEST_CASE("forces: Magnus lift alone turns the velocity at Omega = (3/4)(rho_f/rho_p) w") {
    // Without drag and spin drag the lift is perpendicular to v with magnitude
    // Omega |v|: the speed is constant and the velocity turns counter-clockwise
    // (w > 0) at the rate Omega, v(t) = v0 (cos Omega t, sin Omega t). Glass in
    // water, w = 10 rad/s, v0 = 2 m/s (spin ratio 0.2 < 0.4): Omega = 2.995 /s,
    // followed for 1 s. Euler kicks grow |v| by sqrt(1 + (Omega h)^2) per step:
    // first order, error ~ (1/2) Omega^2 dt t v0; velocity Verlet's midpoint
    // kicks are second order.
    const double rho_f = 998.2, w = 10.0, v0 = 2.0;
    const double Omega = 0.75 * rho_f / kGlass * w;
    for (pb::Integrator method : kMethods) {
        double err[2];
        int k = 0;
        for (double dt : {1e-3, 1e-4}) {
            pb::Scene s = pbtest::single_particle_scene(0.02, kGlass, Vec2(5000.0, 5000.0), Vec2(v0, 0.0), w);
            pbtest::set_fluid(s, "water", pb::DragModel::Off);
            s.fluid.lift = pb::LiftModel::Magnus;
            s.integrator.method = method;
            s.integrator.dt = dt;
            pb::Simulation sim(s);
            double max_err = 0.0;
            step_until(sim, 1.0, [&](const pb::State& st) {
                const Vec2 exact = v0 * Vec2(std::cos(Omega * st.time), std::sin(Omega * st.time));
                max_err = std::max(max_err, (st.velocity[0] - exact).norm());
            });
            err[k++] = max_err;
            INFO(method_name(method) << " dt=" << dt);
            CHECK(max_err < Omega * Omega * dt * v0);
            CHECK(sim.state().omega[0] == w);
        }
        check_order(err[0], err[1], method == pb::Integrator::VelocityVerlet ? 2 : 1,
                    std::string(method_name(method)) + " Magnus rotation");
    }
}

TEST_CASE("forces: spin drag decays the spin as w e^{-t/tau_w}, tau_w = rho_p r^2 / (15 mu)") {
    // The Stokes torque -8 pi mu r^3 w on I = (2/5) m r^2 gives
    // tau_w = rho_p r^2 / (15 mu): 47.3 ms for glass r = 20 mm in glycerol.
    // The update multiplies by e^{-h/tau_w} each step, exact, so at any dt the
    // spin agrees with the exponential to round-off (1e-12 relative after
    // 1000-10000 steps). A particle at rest feels no lift or drag.
    const auto fl = *pb::find_fluid_preset("glycerol");
    const double r = 0.02, w0 = 3.0;
    const double tau_w = kGlass * r * r / (15.0 * fl.viscosity);
    CHECK(tau_w == doctest::Approx(0.0473).epsilon(1e-3));
    for (double dt : {1e-3, 1e-4}) {
        // this one through a TOML scene, as a user would write it
        const std::string toml =
            "[box]\nwidth = 1000.0\nheight = 1000.0\n"
            "[fluid]\npreset = \"glycerol\"\ndrag = \"schiller-naumann\"\nlift = \"magnus\"\nspin_drag = true\n"
            "[integrator]\ndt = " + number(dt) + "\n"
            "[[particle]]\nx = 500.0\ny = 500.0\nomega = 3.0\nradius = 0.02\n";
        pb::Simulation sim(pb::parse_scene(toml, "test-spin-drag"));
        double max_rel = 0.0;
        step_until(sim, 0.2, [&](const pb::State& st) {
            max_rel = std::max(max_rel, std::abs(st.omega[0] / (w0 * std::exp(-st.time / tau_w)) - 1.0));
        });
        INFO("dt=" << dt);
        CHECK(max_rel < 1e-12);
        CHECK(sim.state().velocity[0] == Vec2::Zero());
    }
}

TEST_CASE("forces: bounce heights e_w^(2k) h0 and impact times of physics.md 5.8") {
    // The built-in `bounce` scene: glass r = 20 mm dropped from rest with its
    // centre h0 = 0.48 m above the resting height, wall e_w = 0.8, f = 0, real
    // gravity. Apex after the k-th impact: e_w^(2k) h0 = 0.307, 0.197, 0.126 m;
    // impacts at t_k = t_1 [1 + 2(e_w + ... + e_w^(k-1))], t_1 = sqrt(2 h0/g)
    // = 0.313 s. A time-stepped impact is resolved up to one step late and
    // the particle is put back at contact: the apex comes out low by ~ g dt
    // relative per bounce -- about 0.1 % per bounce at dt = 1e-4 and 0.01 %
    // at 1e-5 (physics.md 7.3) -- and each impact time is off by up to a
    // step, accumulated over the bounces.
    const double h0 = 0.48, e_w = 0.8, r = 0.02;
    const double t1 = std::sqrt(2.0 * h0 / g);
    double rel_err_apex[2][3];
    int k_dt = 0;
    for (double dt : {1e-4, 1e-5}) {
        pb::Scene s = pb::load_scene("bounce", {"integrator.dt=" + number(dt)});
        REQUIRE(s.integrator.dt == dt);
        pb::Simulation sim(s);
        std::vector<double> impacts, apexes;
        double vy_prev = 0.0, y_max = 0.0;
        step_until(sim, 1.8, [&](const pb::State& st) {
            const double vy = st.velocity[0].y(), y = st.position[0].y();
            if (vy_prev < 0.0 && vy > 0.0) {  // an impact in this step
                impacts.push_back(st.time);
                if (impacts.size() > 1) apexes.push_back(y_max - r);
                y_max = y;
            }
            y_max = std::max(y_max, y);
            vy_prev = vy;
            CHECK(y >= r);
        });
        apexes.push_back(y_max - r);  // the apex after the last impact in the window
        REQUIRE(impacts.size() >= 4);
        double t_expected = t1;
        for (int k = 1; k <= 3; ++k) {
            const double apex = apexes[k - 1];
            const double expected = std::pow(e_w, 2 * k) * h0;
            const double rel = std::abs(apex / expected - 1.0);
            rel_err_apex[k_dt][k - 1] = rel;
            MESSAGE("dt=" << dt << " bounce " << k << ": apex " << apex << " m (expected " << expected
                          << ", rel. error " << rel << "), impact at " << impacts[k - 1] << " s (expected "
                          << t_expected << ")");
            INFO("dt=" << dt << " k=" << k);
            // measured: 0.06-0.07 % per bounce at 1e-4; we allow 0.2 % per bounce, scaled with dt
            CHECK(rel < 2e-3 * k * (dt / 1e-4));
            // the impact is seen at the end of its step (up to dt late) and the lower
            // apexes shorten the flights (0.13 % on 0.4 s after two bounces = 2.6 dt):
            // we allow 2 k dt
            CHECK(std::abs(impacts[k - 1] - t_expected) <= 2.0 * k * dt);
            t_expected += 2.0 * std::pow(e_w, k) * t1;
        }
        ++k_dt;
    }
    // first order: ten times smaller at ten times smaller dt; where in its step
    // each impact falls scatters the ratio (measured 7.9 to 13.5), so 5 to 20
    for (int k = 0; k < 3; ++k) {
        const double ratio = rel_err_apex[0][k] / rel_err_apex[1][k];
        MESSAGE("bounce " << k + 1 << ": apex error ratio dt 1e-4 / 1e-5 = " << ratio);
        CHECK(ratio > 5.0);
        CHECK(ratio < 20.0);
    }
}
