// Particles in a flowing fluid (physics.md 12): the closed forms of uniform
// and shear flow, the tracer limit in Taylor-Green cells and in a Poiseuille
// channel, a file field against the analytic field it samples, the
// convergence order of each integrator in a smooth flow, and the still fluid
// untouched by all of it.

#include "test_helpers.hpp"

#include "core/flow_field.hpp"
#include "core/forces.hpp"
#include "core/rng.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using pb::Vec2;
using pbtest::kPi;

namespace {

// A viscous fluid (rho_f = 1000 kg/m^3, mu = 10 Pa s) with Schiller-Naumann
// drag: a 1 mm glass sphere at |w| <= 1e-4 m/s has Re <= 2e-5, so phi - 1 =
// 0.15 Re^0.687 <= 1e-4: Stokes drag to a tenth of the 0.1 % tolerance.
pb::Scene stokes_scene(const Vec2& x0, const Vec2& v0) {
    pb::Scene scene = pbtest::single_particle_scene(1e-3, 2500.0, x0, v0);
    scene.fluid.density = 1000.0;
    scene.fluid.viscosity = 10.0;
    scene.fluid.drag = pb::DragModel::SchillerNaumann;
    scene.run.t_max = 1.0;
    return scene;
}
double stokes_time(const pb::Scene& s) {
    const double d = 2.0 * s.particles.radius;
    return s.particles.density * d * d / (18.0 * s.fluid.viscosity);
}

void run_steps(pb::Simulation& sim, long n) {
    for (long i = 0; i < n; ++i) sim.step();
}


// Taylor-Green cells with kx = ky = k, written out here independently of core.
struct Cells {
    double u0, k;
    Vec2 u(const Vec2& x) const {
        return u0 * Vec2(std::sin(k * x.x()) * std::cos(k * x.y()), -std::cos(k * x.x()) * std::sin(k * x.y()));
    }
    // (u . grad) u = U0^2 k (sin kx cos kx, sin ky cos ky) for steady square cells
    Vec2 material_acceleration(const Vec2& x) const {
        return u0 * u0 * k *
               Vec2(std::sin(k * x.x()) * std::cos(k * x.x()), std::sin(k * x.y()) * std::cos(k * x.y()));
    }
    double stream(const Vec2& x) const { return u0 / k * std::sin(k * x.x()) * std::sin(k * x.y()); }
};

}  // namespace

TEST_CASE("flow: relaxation in uniform flow follows v = U (1 - e^-t/tau), x = U (t - tau (1 - e^-t/tau))") {
    // Stokes drag, no gravity, released at rest in u = (U, 0.4 U). The
    // exponential update is exact for a constant drag rate, so the velocity
    // matches at any dt, even 10 tau_p (stable, no overshoot); the position
    // integrates v with the step's error: velocity Verlet at tau/400 is
    // second order, (dt/tau)^2 ~ 1e-5 of the displacement. Tolerance 0.1 %.
    const double U = 1e-4;
    // near the origin, so that the round-off of x (ulp 1.4e-17 m) stays far
    // below 0.1 % of the 2e-8 m it moves
    const Vec2 flow(U, 0.4 * U), x0(0.1, 0.1);
    pb::Scene scene = stokes_scene(x0, Vec2::Zero());
    scene.fluid.flow = pb::FlowKind::Uniform;
    scene.fluid.flow_velocity = flow;
    const double tau = stokes_time(scene);
    for (const double dt_over_tau : {10.0, 0.5, 0.0025}) {
        pb::Scene s = scene;
        s.integrator.method = pb::Integrator::VelocityVerlet;
        s.integrator.dt = dt_over_tau * tau;
        pb::Simulation sim(s);
        const long n = std::lround(std::max(20.0, 5.0 / dt_over_tau));
        double worst_v = 0.0;
        for (long i = 0; i < n; ++i) {
            sim.step();
            const double t = sim.state().time;
            const Vec2 v_exact = flow * (1.0 - std::exp(-t / tau));
            worst_v = std::max(worst_v, (sim.state().velocity[0] - v_exact).norm() / flow.norm());
        }
        INFO("dt / tau_p = " << dt_over_tau);
        CHECK(worst_v <= 1e-3);
        if (dt_over_tau < 0.01) {
            const double t = sim.state().time;
            const Vec2 x_exact = x0 + flow * (t - tau * (1.0 - std::exp(-t / tau)));
            CHECK((sim.state().position[0] - x_exact).norm() <= 1e-3 * (x_exact - x0).norm());
        }
    }
}

TEST_CASE("flow: in linear shear the particle keeps its height, v_x relaxes to the local fluid, spin to -rate/2") {
    // u = (rate (y - H/2), 0), released at rest at y0 = H/2 + 1 m: u_y = 0
    // everywhere, so y stays y0 exactly (no lift), and v_x(t) = rate (y0 -
    // H/2) (1 - e^-t/tau_p) (physics.md 12). The spin drag relaxes omega
    // towards half the vorticity, -rate/2: omega(t) = -rate/2 (1 - e^-t/tau_w),
    // tau_w = I / (8 pi mu r^3), exact in the exponential update. 0.1 %.
    const double rate = 1e-4, y_offset = 1.0;
    pb::Scene scene = stokes_scene(Vec2(5000.0, 5000.0 + y_offset), Vec2::Zero());
    scene.fluid.flow = pb::FlowKind::Shear;
    scene.fluid.flow_shear_rate = rate;
    scene.fluid.spin_drag = true;
    const double tau = stokes_time(scene);
    const double r = scene.particles.radius, m = 2500.0 * 4.0 / 3.0 * kPi * r * r * r;
    const double tau_spin = 0.4 * m * r * r / (8.0 * kPi * scene.fluid.viscosity * r * r * r);
    scene.integrator.dt = tau / 50.0;
    pb::Simulation sim(scene);
    double worst_v = 0.0, worst_spin = 0.0;
    for (int i = 0; i < 250; ++i) {
        sim.step();
        const double t = sim.state().time;
        worst_v = std::max(worst_v, std::abs(sim.state().velocity[0].x() - rate * y_offset * (1.0 - std::exp(-t / tau))));
        worst_spin = std::max(worst_spin, std::abs(sim.state().omega[0] + 0.5 * rate * (1.0 - std::exp(-t / tau_spin))));
        REQUIRE(sim.state().position[0].y() == 5000.0 + y_offset);
        REQUIRE(sim.state().velocity[0].y() == 0.0);
    }
    CHECK(worst_v <= 1e-3 * rate * y_offset);
    CHECK(worst_spin <= 1e-3 * 0.5 * rate);
}

TEST_CASE("flow: the flow field of each kind has the velocity, vorticity and Du/Dt of its formula") {
    pb::Scene scene;
    scene.box.width = 2.0;
    scene.box.height = 1.0;
    const Vec2 x(0.3, 0.7);
    scene.fluid.flow = pb::FlowKind::TaylorGreen;
    scene.fluid.flow_speed = 0.2;
    scene.fluid.flow_cells = Vec2(2.0, 1.0);  // kx = ky = 2 pi
    {
        const pb::FlowPoint p = pb::FlowField(scene).at(x, 0.0);
        const Cells cells{0.2, 2.0 * kPi};
        CHECK(pbtest::close(p.u, cells.u(x), 0.2, 1e-14));
        CHECK(pbtest::close(p.material_acceleration(), cells.material_acceleration(x), 0.04 * 2 * kPi, 1e-13));
        // omega_f = 2 U0 k sin kx sin ky; divergence-free
        CHECK(p.vorticity() == doctest::Approx(2.0 * 0.2 * 2 * kPi * std::sin(2 * kPi * 0.3) * std::sin(2 * kPi * 0.7)));
        CHECK(std::abs(p.du_dx.x() + p.du_dy.y()) <= 1e-14);
    }
    scene.fluid.flow = pb::FlowKind::Poiseuille;
    scene.fluid.flow_speed = 0.5;
    {
        const pb::FlowPoint p = pb::FlowField(scene).at(x, 0.0);
        const double eta = 2.0 * 0.7 - 1.0;
        CHECK(p.u.x() == doctest::Approx(0.5 * (1.0 - eta * eta)));
        CHECK(p.vorticity() == doctest::Approx(4.0 * 0.5 * eta));  // -du_x/dy
        CHECK(p.material_acceleration().norm() == 0.0);
        CHECK(pb::FlowField(scene).at(Vec2(1.0, 0.0), 0.0).u.norm() == 0.0);  // no slip at the walls
    }
    scene.fluid.flow = pb::FlowKind::Shear;
    scene.fluid.flow_shear_rate = 3.0;
    {
        const pb::FlowPoint p = pb::FlowField(scene).at(x, 0.0);
        CHECK(p.u.x() == doctest::Approx(3.0 * 0.2));
        CHECK(p.vorticity() == -3.0);
        CHECK(p.okubo_weiss() == 0.0);  // simple shear: strain and rotation balance
    }
}

TEST_CASE("flow: sample gives at()'s velocity, vorticity and Du/Dt at every point, for every flow") {
    // Taylor-Green's sample takes the closed forms omega_f = U0 (kx^2/ky + ky)
    // sx sy and Du/Dt = U0^2 kx (sx cx, (kx/ky) sy cy): the same numbers as the
    // gradient gives, to rounding (a few ulps of the largest term)
    pb::Scene scene;
    scene.box.width = 2.0;
    scene.box.height = 1.0;
    scene.fluid.flow_speed = 0.2;
    scene.fluid.flow_cells = Vec2(3.0, 2.0);  // kx != ky
    scene.fluid.flow_velocity = Vec2(0.1, -0.2);
    scene.fluid.flow_shear_rate = 3.0;
    pb::Rng rng(3);
    std::vector<Vec2> x(37);  // more than one of sample's chunks of 16, not a multiple
    for (auto& p : x) p = Vec2(2.0 * rng.uniform(), rng.uniform());
    for (pb::FlowKind kind : {pb::FlowKind::Still, pb::FlowKind::Uniform, pb::FlowKind::Shear,
                              pb::FlowKind::TaylorGreen, pb::FlowKind::Poiseuille}) {
        scene.fluid.flow = kind;
        const pb::FlowField field(scene);
        std::vector<pb::FlowSample> out(x.size());
        field.sample(x.data(), x.size(), 0.0, out.data());
        double worst_u = 0.0, worst_w = 0.0, worst_a = 0.0;
        for (std::size_t k = 0; k < x.size(); ++k) {
            const pb::FlowPoint p = field.at(x[k], 0.0);
            worst_u = std::max(worst_u, (out[k].u - p.u).norm());
            worst_w = std::max(worst_w, std::abs(out[k].vorticity - p.vorticity()));
            worst_a = std::max(worst_a, (out[k].material_acceleration - p.material_acceleration()).norm());
        }
        CAPTURE(int(kind));
        CHECK(worst_u == 0.0);  // the same formula
        // scales: U0 k ~ 4 1/s, U0^2 k ~ 0.25 m/s^2
        CHECK(worst_w <= 4e-15);
        CHECK(worst_a <= 4e-16);
    }
}

TEST_CASE("flow: tracer limit: a small heavy particle moves with the local fluid velocity to O(St)") {
    // Heavy particle (2500 kg/m^3) in air-like fluid with a very small
    // response time in Taylor-Green cells: v = u - tau_p Du/Dt + O(tau_p^2),
    // and |Du/Dt| <= U0^2 k, so |v - u| <= St U0 (St = tau_p U0 k). Released
    // with the local fluid velocity; checked over five cell turnover times
    // (1.2: room for the O(St^2) terms and the finite-Re drag, which only
    // shortens the lag).
    const double u0 = 0.01, k = 2.0 * kPi / 0.2;  // 0.2 m cells pairs in a 2 m box: k = 31.4 1/m
    const Cells cells{u0, k};
    const Vec2 x0(1.03, 1.07);
    pb::Scene scene = pbtest::single_particle_scene(1e-4, 2500.0, x0, cells.u(x0), 0.0, 2.0);
    scene.fluid.density = 1.2;
    scene.fluid.viscosity = 1.8e-3;  // 100x air: tau_p = 3.1e-4 s
    scene.fluid.drag = pb::DragModel::SchillerNaumann;
    scene.fluid.flow = pb::FlowKind::TaylorGreen;
    scene.fluid.flow_speed = u0;
    scene.fluid.flow_cells = Vec2(10.0, 10.0);
    scene.integrator.method = pb::Integrator::VelocityVerlet;
    const double st = *pb::stokes_number(scene);
    REQUIRE(st == doctest::Approx(stokes_time(scene) * u0 * k));
    REQUIRE(st < 0.02);
    scene.integrator.dt = stokes_time(scene) / 4.0;
    pb::Simulation sim(scene);
    const double turnover = 1.0 / (u0 * k);
    double worst = 0.0;
    const long n = std::lround(5.0 * turnover / scene.integrator.dt);
    for (long i = 0; i < n; ++i) {
        sim.step();
        worst = std::max(worst, (sim.state().velocity[0] - cells.u(sim.state().position[0])).norm());
    }
    MESSAGE("St = " << st << ", max |v - u| / U0 = " << worst / u0);
    CHECK(worst <= 1.2 * st * u0);
    CHECK(worst >= 0.2 * st * u0);  // the lag is there: the particle is not pinned to the fluid
}

TEST_CASE("flow: a neutrally buoyant particle with added mass is a tracer: it keeps its Taylor-Green streamline") {
    // rho_p = rho_f with buoyancy and added mass: (m + C_A m_f) dv/dt = F_D +
    // (1 + C_A) m_f Du/Dt has the solution v = u(x(t)) exactly (physics.md
    // 12), so a particle released with the fluid velocity stays on its
    // streamline psi = (U0/k) sin kx sin ky. Velocity Verlet at 1/200 of the
    // turnover time 1/(U0 k) over two turnovers: the drift off the streamline
    // is the integration error, second order, ~1e-5 of the stream function's
    // range; we accept 1e-3. Without the fluid-acceleration term it would
    // lag (the second run shows it drifts more than 10x further).
    const double u0 = 0.05, k = 2.0 * kPi / 0.2;
    const Cells cells{u0, k};
    const Vec2 x0(0.03, 0.05);
    auto drift_off_streamline = [&](bool fluid_acceleration) {
        pb::Scene scene = pbtest::single_particle_scene(1e-3, 1000.0, x0, cells.u(x0), 0.0, 0.2);
        pbtest::set_fluid(scene, "water", pb::DragModel::SchillerNaumann);
        scene.particles.density = scene.fluid.density;
        scene.explicit_particles[0].density = scene.fluid.density;
        scene.fluid.buoyancy = fluid_acceleration;
        scene.fluid.added_mass = fluid_acceleration;
        scene.fluid.flow = pb::FlowKind::TaylorGreen;
        scene.fluid.flow_speed = u0;
        scene.integrator.method = pb::Integrator::VelocityVerlet;
        const double turnover = 1.0 / (u0 * k);
        scene.integrator.dt = turnover / 200.0;
        pb::Simulation sim(scene);
        double worst = 0.0;
        for (int i = 0; i < 400; ++i) {
            sim.step();
            worst = std::max(worst, std::abs(cells.stream(sim.state().position[0]) - cells.stream(x0)));
        }
        return worst / (u0 / k);
    };
    const double tracer = drift_off_streamline(true), inertial = drift_off_streamline(false);
    MESSAGE("streamline drift / (U0/k): tracer " << tracer << ", without Du/Dt " << inertial);
    CHECK(tracer <= 1e-3);
    CHECK(inertial >= 10.0 * tracer);
}

TEST_CASE("flow: a tracer in a Poiseuille channel keeps its streamline and its speed u_x(y)") {
    // Du/Dt = 0 in the channel and a particle released with v = u(y0) feels
    // no drag: it keeps y0 and u_x(y0) = Uc (1 - (2 y0/H - 1)^2) exactly, for
    // every integrator, heavy or neutrally buoyant.
    for (const auto method : {pb::Integrator::Euler, pb::Integrator::SymplecticEuler, pb::Integrator::VelocityVerlet}) {
        const double uc = 0.02, H = 0.1, y0 = 0.03;
        const double ux = uc * (1.0 - std::pow(2.0 * y0 / H - 1.0, 2));
        pb::Scene scene = pbtest::single_particle_scene(2e-3, 1100.0, Vec2(0.05, y0), Vec2(ux, 0.0), 0.0, H);
        scene.box.width = 10.0;
        pbtest::set_fluid(scene, "water", pb::DragModel::SchillerNaumann);
        scene.fluid.buoyancy = scene.fluid.added_mass = true;
        scene.fluid.flow = pb::FlowKind::Poiseuille;
        scene.fluid.flow_speed = uc;
        scene.integrator.method = method;
        scene.integrator.dt = 1e-3;
        pb::Simulation sim(scene);
        run_steps(sim, 2000);
        INFO(pb::to_string(method));
        CHECK(sim.state().position[0].y() == y0);
        CHECK(std::abs(sim.state().velocity[0].x() - ux) <= 1e-15);
        CHECK(sim.state().position[0].x() == doctest::Approx(0.05 + ux * 2.0).epsilon(1e-12));
    }
}

TEST_CASE("flow: a file field reproduces the analytic field it samples, to the bilinear interpolation error") {
    // Taylor-Green cells written on an n x n grid over a 1 m box. Bilinear
    // interpolation errs by at most h^2/8 (|u_xx| + |u_yy|) <= U0 (k h)^2 / 4;
    // the nodes are exact; halving h divides the error by about 4 (2nd order).
    const double u0 = 0.1, k = 2.0 * kPi;
    const Cells cells{u0, k};
    const auto dir = std::filesystem::temp_directory_path() / "pbtest_flow_file";
    std::filesystem::create_directories(dir);
    pb::Scene scene;
    scene.box.width = scene.box.height = 1.0;
    scene.fluid.flow = pb::FlowKind::File;
    pb::Rng rng(7);
    std::vector<double> errors;
    for (const int n : {33, 65}) {
        const auto path = (dir / ("tg" + std::to_string(n) + ".csv")).string();
        {
            std::ofstream out(path);
            out.precision(17);
            out << "x,y,ux,uy\n";
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const Vec2 x(double(i) / (n - 1), double(j) / (n - 1));
                    out << x.x() << "," << x.y() << "," << cells.u(x).x() << "," << cells.u(x).y() << "\n";
                }
        }
        scene.fluid.flow_grid = pb::read_flow_grid(path, "test");
        const pb::FlowField field(scene);
        const double h = 1.0 / (n - 1);
        CHECK(pbtest::close(field.at(Vec2(3 * h, 5 * h), 0.0).u, cells.u(Vec2(3 * h, 5 * h)), u0, 1e-15));
        double worst = 0.0;
        for (int s = 0; s < 2000; ++s) {
            const Vec2 x(rng.uniform(), rng.uniform());
            worst = std::max(worst, (field.at(x, 0.0).u - cells.u(x)).norm());
        }
        MESSAGE("n = " << n << ": max |u_file - u| / U0 = " << worst / u0 << ", bound " << std::pow(k * h, 2) / 4.0);
        CHECK(worst <= u0 * std::pow(k * h, 2) / 4.0);
        errors.push_back(worst);
    }
    CHECK(errors[0] / errors[1] == doctest::Approx(4.0).epsilon(0.15));

    // two frames, u at t = 0 and 3u at t = 2: linear in time, held outside
    const auto path = (dir / "frames.csv").string();
    {
        std::ofstream out(path);
        out << "# a comment\nt,x,y,ux,uy\n";
        for (const double t : {0.0, 2.0})
            for (const double y : {0.0, 1.0})
                for (const double x : {0.0, 1.0}) out << t << "," << x << "," << y << "," << (t + 1) * 0.1 << ",0\n";
    }
    scene.fluid.flow_grid = pb::read_flow_grid(path, "test");
    const pb::FlowField frames(scene);
    CHECK(frames.at(Vec2(0.4, 0.6), 0.5).u.x() == doctest::Approx(0.15));
    CHECK(frames.at(Vec2(0.4, 0.6), 0.5).du_dt.x() == doctest::Approx(0.1));
    CHECK(frames.at(Vec2(0.4, 0.6), 5.0).u.x() == doctest::Approx(0.3));
    CHECK(frames.at(Vec2(0.4, 0.6), -1.0).u.x() == doctest::Approx(0.1));
    std::filesystem::remove_all(dir);
}

TEST_CASE("flow: each integrator keeps its order in smooth Taylor-Green cells with gravity, buoyancy and added mass") {
    // A glass sphere (r = 0.5 mm) in water, Schiller-Naumann drag (Re ~ 10-100,
    // strongly nonlinear), gravity, buoyancy and added mass (so the Du/Dt
    // term is on), in cells with U0 = 0.1 m/s, k = 62.8 1/m (St ~ 1); T =
    // 0.3 s, far from every wall. Reference: RK4 of the Maxey-Riley equation
    // of physics.md 12 written out here, at 1e5 steps. Order from the
    // least-squares slope of the error at dt = 4e-3 ... 2.5e-4 s; accepted
    // within 0.3 of 1, 1, 2.
    const double r = 5e-4, rho_p = 2500.0, T = 0.3, u0 = 0.1, k = 2.0 * kPi / 0.1;
    const Cells cells{u0, k};
    const Vec2 x0(0.512, 0.537), v0(0.0, 0.0), g(0.0, -9.81);
    pb::Scene scene = pbtest::single_particle_scene(r, rho_p, x0, v0, 0.0, 1.0);
    pbtest::set_fluid(scene, "water", pb::DragModel::SchillerNaumann);
    scene.fluid.buoyancy = scene.fluid.added_mass = true;
    scene.forces.gravity = g;
    scene.fluid.flow = pb::FlowKind::TaylorGreen;
    scene.fluid.flow_speed = u0;
    scene.fluid.flow_cells = Vec2(10.0, 10.0);
    const double rho_f = scene.fluid.density, mu = scene.fluid.viscosity, d = 2.0 * r;
    const double V = 4.0 / 3.0 * kPi * r * r * r, m = rho_p * V, mf = rho_f * V, m_eff = m + 0.5 * mf;
    auto acc = [&](const Vec2& x, const Vec2& v) -> Vec2 {
        const Vec2 w = v - cells.u(x);
        const double re = rho_f * w.norm() * d / mu;
        const double phi = 1.0 + 0.15 * std::pow(re, 0.687);
        return ((m - mf) * g + 1.5 * mf * cells.material_acceleration(x) - 3.0 * kPi * mu * d * phi * w) / m_eff;
    };
    Vec2 x_ref = x0, v_ref = v0;
    {
        const long n = 100000;
        const double h = T / double(n);
        for (long s = 0; s < n; ++s) {
            const Vec2 k1v = acc(x_ref, v_ref), k1x = v_ref;
            const Vec2 k2v = acc(x_ref + 0.5 * h * k1x, v_ref + 0.5 * h * k1v), k2x = v_ref + 0.5 * h * k1v;
            const Vec2 k3v = acc(x_ref + 0.5 * h * k2x, v_ref + 0.5 * h * k2v), k3x = v_ref + 0.5 * h * k2v;
            const Vec2 k4v = acc(x_ref + h * k3x, v_ref + h * k3v), k4x = v_ref + h * k3v;
            v_ref += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            x_ref += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        }
    }
    REQUIRE((x_ref - x0).norm() > 0.005);  // it went somewhere
    const std::vector<double> dts = {4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4};
    const struct {
        pb::Integrator method;
        double order;
    } cases[] = {{pb::Integrator::Euler, 1.0}, {pb::Integrator::SymplecticEuler, 1.0},
                 {pb::Integrator::VelocityVerlet, 2.0}};
    for (const auto& c : cases) {
        std::vector<double> ex, ev;
        for (const double dt : dts) {
            pb::Scene s = scene;
            s.integrator.method = c.method;
            s.integrator.dt = dt;
            pb::Simulation sim(s);
            run_steps(sim, std::lround(T / dt));
            REQUIRE(sim.counters().wall_hits == 0);
            ex.push_back((sim.state().position[0] - x_ref).norm());
            ev.push_back((sim.state().velocity[0] - v_ref).norm());
        }
        const double px = pbtest::fitted_order(dts, ex), pv = pbtest::fitted_order(dts, ev);
        MESSAGE(std::string(pb::to_string(c.method)) << ": |dx(T)| " << ex.front() << " ... " << ex.back() << " m, order x " << px
                                        << ", v " << pv);
        INFO(pb::to_string(c.method));
        CHECK(std::abs(px - c.order) <= 0.3);
        CHECK(std::abs(pv - c.order) <= 0.3);
    }
}

TEST_CASE("flow: the exponential drag update stays stable in a flow at any dt") {
    // dt = 1000 tau_p in shear: the velocity lands on the local fluid velocity
    // (no overshoot, no growth), as the still fluid's update does.
    pb::Scene scene = stokes_scene(Vec2(5000.0, 5001.0), Vec2(0.0, 0.0));
    scene.fluid.flow = pb::FlowKind::Shear;
    scene.fluid.flow_shear_rate = 1e-4;
    scene.integrator.dt = 1000.0 * stokes_time(scene);
    for (const auto method : {pb::Integrator::Euler, pb::Integrator::SymplecticEuler, pb::Integrator::VelocityVerlet}) {
        pb::Scene s = scene;
        s.integrator.method = method;
        pb::Simulation sim(s);
        for (int i = 0; i < 50; ++i) {
            sim.step();
            REQUIRE(std::abs(sim.state().velocity[0].x() - 1e-4) <= 1e-4 * 1e-9);
        }
    }
}

TEST_CASE("flow: a still fluid is untouched, and the flow keys round-trip through scene.toml") {
    // fluid.flow = "still" with the other flow keys set: the same state bit for
    // bit as a scene without them (the still fluid's own code path)
    pb::Scene a = pb::load_scene("fluid");
    pb::Scene b = a;
    b.fluid.flow_velocity = Vec2(3.0, 4.0);
    b.fluid.flow_speed = 9.0;
    pb::Simulation sa(a), sb(b);
    for (int i = 0; i < 200; ++i) {
        sa.step();
        sb.step();
    }
    CHECK(pbtest::state_hash(sa.state()) == pbtest::state_hash(sb.state()));

    pb::Scene c = pb::load_scene("fluid", {"fluid.flow=taylor-green", "fluid.flow_cells=[2,3]", "fluid.flow_speed=0.3"});
    const pb::Scene back = pb::parse_scene(pb::scene_to_toml(c), "round-trip");
    CHECK(back.fluid.flow == pb::FlowKind::TaylorGreen);
    CHECK(back.fluid.flow_cells == Vec2(2.0, 3.0));
    CHECK(back.fluid.flow_speed == 0.3);
}

TEST_CASE("flow: Stokes number and terminal speed follow their definitions") {
    pb::Scene s = pb::load_scene("fluid", {"fluid.flow=shear", "fluid.flow_shear_rate=2"});
    const double d = 2.0 * s.particles.radius;
    const double rho = s.particles.density + (s.fluid.added_mass ? s.fluid.added_mass_coefficient * s.fluid.density : 0.0);
    CHECK(*pb::stokes_number(s) == doctest::Approx(rho * d * d / (18.0 * s.fluid.viscosity) * 2.0));
    // terminal speed: the drag of physics.md 5.1 at it balances weight minus buoyancy
    s.forces.gravity = Vec2(0.0, -9.81);
    s.fluid.drag = pb::DragModel::SchillerNaumann;
    const double vt = *pb::terminal_speed(s);
    const double r = s.particles.radius, V = s.volume(r);
    const double re = s.fluid.density * vt * d / s.fluid.viscosity;
    const double drag = 3.0 * kPi * s.fluid.viscosity * d * pb::schiller_naumann_phi(re) * vt;
    const double weight = (s.particles.density - (s.fluid.buoyancy ? s.fluid.density : 0.0)) * V * 9.81;
    CHECK(drag == doctest::Approx(weight).epsilon(1e-9));
}

TEST_CASE("flow: heavy particles gather on the strain lines of Taylor-Green cells, tracers stay spread") {
    // physics.md 12.4 (Maxey 1987): the clustering index strain_fraction is
    // 1/2 for particles spread uniformly over square cells; heavy particles
    // with St ~ 0.5 are flung out of the vortex cores onto the strain lines,
    // neutrally buoyant tracers (buoyancy + added mass) follow the flow, which
    // keeps a uniform spread uniform. 300 particles (r = 0.2 mm) in an
    // air-like gas, dilute (area fraction 0.4 %), 30 flow times. Accepted:
    // heavy >= 0.8 (scripts/flow-study measures ~1.0 at this St), tracers
    // within 0.1 of 1/2 (binomial sd of 300 draws: 0.03).
    pb::Scene base = pb::load_scene("taylor-green", {"particles.count=300", "particles.radius=0.0002",
                                                     "fluid.preset=none", "fluid.density=1.2", "fluid.viscosity=1.8e-5",
                                                     "fluid.spin_drag=false", "run.t_max=12"});
    auto index_after = [](pb::Scene scene) {
        pb::Simulation sim(scene);
        const long n = std::lround(scene.run.t_max / scene.integrator.dt);
        for (long i = 0; i < n; ++i) sim.step();
        return *pb::strain_fraction(sim.state(), sim.forces().flow());
    };
    pb::Scene heavy = base;
    heavy.particles.density = 400.0;  // St = 0.5
    REQUIRE(*pb::stokes_number(heavy) == doctest::Approx(0.5).epsilon(0.01));
    pb::Scene tracer = base;
    tracer.particles.density = tracer.fluid.density;
    const double h = index_after(heavy), t = index_after(tracer);
    MESSAGE("strain_fraction after 30 flow times: heavy (St 0.5) " << h << ", tracers " << t);
    CHECK(h >= 0.8);
    CHECK(std::abs(t - 0.5) <= 0.1);
}

TEST_CASE("flow: the Taylor-Green field (its sin and cos from det_math's phase in turns) is exact to a few 1e-16") {
    // against the field in long double at the same (double) position: over
    // many cells, both signs; the phase cells * x / L in turns carries the
    // rounding of one product (2^-53 of it), the rest about an ulp of 1
    pb::Scene scene;
    scene.box.width = scene.box.height = 1.0;
    scene.fluid.flow = pb::FlowKind::TaylorGreen;
    scene.fluid.flow_speed = 1.0;
    for (const double cells : {2.0, 16.0, 1000.0}) {
        scene.fluid.flow_cells = Vec2(cells, 1.0);
        const pb::FlowField field(scene);
        const long double two_pi = 6.283185307179586476925286766559L;
        pb::Rng rng(3);
        double worst = 0.0;
        for (int i = 0; i < 100000; ++i) {
            const Vec2 x(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
            const pb::FlowPoint p = field.at(x, 0.0);
            const long double ax = two_pi * static_cast<long double>(cells) * x.x(), ay = two_pi * x.y();
            const long double ux = sinl(ax) * cosl(ay), uy = -static_cast<long double>(cells) * cosl(ax) * sinl(ay);
            worst = std::max({worst, double(std::fabs(p.u.x() - ux)), double(std::fabs(p.u.y() - uy) / cells)});
        }
        MESSAGE(cells << " cells: largest difference " << worst);
        // the phase's rounding, 2 pi |phase| 2^-53, plus ten ulps of 1
        CHECK(worst <= 2.0 * kPi * cells * 0x1p-53 + 2.2e-15);
    }
}
