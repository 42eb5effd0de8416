// Convergence of the time-stepped integrators (physics.md 7.1, 7.3):
//   * the observed order of each integrator on a smooth problem (gravity and
//     quadratic drag, no contacts) against an independent RK4 solution;
//   * tau of a friction-like scene converging, seed by seed and in the mean,
//     towards the event-driven (exact) value as dt shrinks.
// docs/accuracy.md quotes the orders measured here.

#include "test_helpers.hpp"

#include "core/run_loop.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using pb::Vec2;
using pbtest::kPi;

namespace {

std::string number(double x) {
    std::ostringstream out;
    out.precision(17);
    out << x;
    return out.str();
}

// dv/dt = g - k |v| v, dx/dt = v by classical RK4 (fourth order), for the reference.
void rk4_quadratic_drag(Vec2& x, Vec2& v, const Vec2& g, double k, double T, long n) {
    const double h = T / double(n);
    auto acc = [&](const Vec2& u) -> Vec2 { return g - k * u.norm() * u; };
    for (long s = 0; s < n; ++s) {
        const Vec2 k1v = acc(v), k1x = v;
        const Vec2 v2 = v + 0.5 * h * k1v;
        const Vec2 k2v = acc(v2), k2x = v2;
        const Vec2 v3 = v + 0.5 * h * k2v;
        const Vec2 k3v = acc(v3), k3x = v3;
        const Vec2 v4 = v + h * k3v;
        const Vec2 k4v = acc(v4), k4x = v4;
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    }
}


}  // namespace

TEST_CASE("convergence: observed order on a smooth problem (gravity + quadratic drag) is 1, 1, 2") {
    // One glass sphere (r = 5 mm, 2500 kg/m^3) in water with quadratic drag
    // (C_D = 0.5, no buoyancy or added mass) and gravity (0, -9.81) m/s^2,
    // thrown at v0 = (2, 3) m/s far from every wall; T = 0.5 s. Drag rate
    // k |v| = 15 1/s x |v|: about 50 1/s at the start, so the problem is far
    // from the free parabola (terminal speed 0.81 m/s), and smooth (no
    // contacts). Reference: classical RK4 of dv/dt = g - k|v|v at 2e5 steps
    // (error ~1e-18, far below everything measured), an independent
    // implementation. The drag constant k = rho_f C_D pi r^2 / (2 m) is
    // computed here and checked against the force model.
    //
    // Measured: the error of x(T) and v(T) at dt = 4e-3 ... 2.5e-4 s (five
    // rungs, factor 2), the order the least-squares slope of log error
    // against log dt. Criterion: within 0.3 of the theoretical order (Euler 1,
    // symplectic Euler 1, velocity Verlet 2) for both x and v, and also for
    // the finest pair alone (no luck of the fit).
    const double r = 0.005, rho_p = 2500.0, T = 0.5;
    const Vec2 x0(5000.0, 5000.0), v0(2.0, 3.0), g(0.0, -9.81);
    pb::Scene scene = pbtest::single_particle_scene(r, rho_p, x0, v0);
    pbtest::set_fluid(scene, "water", pb::DragModel::Quadratic);
    scene.fluid.drag_coefficient = 0.5;
    scene.forces.gravity = g;
    const double m = rho_p * 4.0 / 3.0 * kPi * r * r * r;
    const double k = scene.fluid.density * 0.5 * kPi * r * r / (2.0 * m);
    {
        pb::Simulation probe(scene);
        REQUIRE(probe.forces().drag_rate(0, v0) == doctest::Approx(k * v0.norm()).epsilon(1e-12));
    }
    Vec2 x_ref = x0, v_ref = v0;
    rk4_quadratic_drag(x_ref, v_ref, g, k, T, 200000);

    const std::vector<double> dts = {4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4};
    const struct {
        pb::Integrator method;
        double order;
    } cases[] = {{pb::Integrator::Euler, 1.0}, {pb::Integrator::SymplecticEuler, 1.0},
                 {pb::Integrator::VelocityVerlet, 2.0}};
    for (const auto& c : cases) {
        std::vector<double> ex, ev;
        for (double dt : dts) {
            pb::Scene s = scene;
            s.integrator.method = c.method;
            s.integrator.dt = dt;
            pb::Simulation sim(s);
            const long n = std::lround(T / dt);
            for (long i = 0; i < n; ++i) sim.step();
            REQUIRE(sim.counters().wall_hits == 0);
            ex.push_back((sim.state().position[0] - x_ref).norm());
            ev.push_back((sim.state().velocity[0] - v_ref).norm());
        }
        const double px = pbtest::fitted_order(dts, ex), pv = pbtest::fitted_order(dts, ev);
        const double px_last = std::log2(ex[ex.size() - 2] / ex.back());
        const double pv_last = std::log2(ev[ev.size() - 2] / ev.back());
        MESSAGE(std::string(pb::to_string(c.method)) << ": |dx(T)| = " << ex.front() << " ... " << ex.back() << " m, |dv(T)| = "
                                        << ev.front() << " ... " << ev.back() << " m/s; observed order x " << px
                                        << " (finest pair " << px_last << "), v " << pv << " (" << pv_last << ")");
        INFO(pb::to_string(c.method));
        CHECK(std::abs(px - c.order) <= 0.3);
        CHECK(std::abs(pv - c.order) <= 0.3);
        CHECK(std::abs(px_last - c.order) <= 0.3);
        CHECK(std::abs(pv_last - c.order) <= 0.3);
    }
}

TEST_CASE("convergence: tau of a friction-like scene converges to the event-driven value as dt shrinks") {
    // The friction scene (e = 0.8 -> 0.5 here, walls likewise, f = 0.5, spins)
    // with 12 particles at up to 1 m/s: tau ~ 5.6 s after ~10 impacts, no
    // forces, so the event-driven integrator is exact (time steps of 1 ms only
    // set where tau is read off; Ubar is constant between impacts). 32 seeds.
    //
    // Why statistics. Hard-disk dynamics is chaotic: an O(dt) error in an
    // impact (physics.md 7.3) is amplified by every later impact, so for a
    // given seed tau(dt) converges only once dt is small enough for the
    // amplified error to stay small -- at dt = 4e-3 few seeds agree with the
    // exact run, at 6.25e-5 about half do to 1 %. And tau itself jumps when
    // Ubar crosses 0.2 at a different impact. So the criteria are:
    //   * the median over the seeds of |tau(dt)/tau_ED - 1| decreases down
    //     the ladder dt = 4e-3, 1e-3, 2.5e-4, 6.25e-5 s (monotone-ish: no rung
    //     more than 1.25 x the one before), and the finest is at least 4 x
    //     smaller than the coarsest (measured 0.101, 0.056, 0.024, 0.013);
    //   * the number of seeds within 1 % of the exact tau grows from the
    //     coarsest to the finest rung, to at least a third of them (measured
    //     2, 5, 13, 16 of 32);
    //   * the mean tau agrees with the exact mean at every rung within
    //     3 standard errors of the mean per-seed ratio + 1 % (no bias).
    const int K = 32;
    const std::vector<double> dts = {4e-3, 1e-3, 2.5e-4, 6.25e-5};
    const std::vector<std::string> base = {"particles.count=12", "particles.max_speed=1", "collision.restitution=0.5",
                                           "collision.wall_restitution=0.5"};
    std::vector<double> tau_ed(K);
    std::vector<std::vector<double>> ratio(dts.size(), std::vector<double>(K));
    for (int seed = 1; seed <= K; ++seed) {
        auto overrides = base;
        overrides.push_back("particles.seed=" + std::to_string(seed));
        auto ed_overrides = overrides;
        ed_overrides.push_back("integrator.method=\"event-driven\"");
        ed_overrides.push_back("integrator.dt=1e-3");
        pb::Simulation ed(pb::load_scene("friction", ed_overrides));
        const auto exact = pb::run_simulation(ed, nullptr);
        REQUIRE(exact.tau.has_value());
        tau_ed[seed - 1] = *exact.tau;
        for (std::size_t k = 0; k < dts.size(); ++k) {
            auto ts_overrides = overrides;
            ts_overrides.push_back("integrator.dt=" + number(dts[k]));
            pb::Simulation ts(pb::load_scene("friction", ts_overrides));
            REQUIRE(ts.scene().integrator.method == pb::Integrator::SymplecticEuler);
            const auto res = pb::run_simulation(ts, nullptr);
            REQUIRE(res.tau.has_value());
            ratio[k][seed - 1] = *res.tau / *exact.tau;
        }
    }
    std::vector<double> median(dts.size());
    std::vector<int> within(dts.size());
    for (std::size_t k = 0; k < dts.size(); ++k) {
        std::vector<double> dev;
        double mean = 0.0, var = 0.0;
        for (double q : ratio[k]) dev.push_back(std::abs(q - 1.0)), mean += q / K;
        for (double q : ratio[k]) var += (q - mean) * (q - mean) / (K - 1);
        const double se = std::sqrt(var / K);
        std::sort(dev.begin(), dev.end());
        median[k] = 0.5 * (dev[K / 2 - 1] + dev[K / 2]);
        within[k] = int(std::count_if(dev.begin(), dev.end(), [](double d) { return d < 0.01; }));
        MESSAGE("dt = " << dts[k] << ": median |tau/tau_ED - 1| = " << median[k] << ", within 1 %: " << within[k]
                        << "/" << K << ", mean ratio " << mean << " +- " << se);
        CAPTURE(dts[k]);
        CHECK(std::abs(mean - 1.0) <= 3.0 * se + 0.01);
        if (k > 0) CHECK(median[k] <= 1.25 * median[k - 1]);
    }
    CHECK(median.back() <= median.front() / 4.0);
    CHECK(within.back() > within.front());
    CHECK(within.back() >= K / 3);
}
