// [measure] (physics.md 11.2): the virial pressure, the wall pressures and
// the granular temperature against closed forms and exact identities.
#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// An elastic, frictionless disk gas of n disks of radius r at area fraction
// phi in a square box, stepped event by event (exact impacts).
pb::Scene disk_gas(int n, double r, double phi, pb::Boundary boundary) {
    pb::Scene s;
    const double side = std::sqrt(n * kPi * r * r / phi);
    s.box.width = s.box.height = side;
    s.box.set_boundary(boundary);
    s.particles.count = n;
    s.particles.radius = r;
    s.particles.shape = pb::Shape::Disk;
    s.particles.layout = phi > 0.45 ? pb::Layout::Grid : pb::Layout::Random;
    s.particles.max_speed = 0.1;
    s.particles.max_omega = 0.0;
    s.collision.restitution = s.collision.wall_restitution = 1.0;
    s.collision.friction = s.collision.wall_friction = 0.0;
    s.integrator.method = pb::Integrator::EventDriven;
    s.integrator.dt = 0.01;
    s.run.stop_at_ubar = 0.0;
    s.run.output_interval = 0.5;
    s.measure.pressure = s.measure.temperature = true;
    return s;
}

// The samples of a run to t_max after the first `skip` seconds.
std::vector<pb::Sample> samples_after(const pb::Scene& scene, double t_max, double skip, pb::Simulation* keep = nullptr) {
    pb::Scene s = scene;
    s.run.t_max = t_max;
    pb::Simulation local(s);
    pb::Simulation& sim = keep ? *keep : local;
    if (keep) sim.set_scene(s);
    std::vector<pb::Sample> out;
    pb::run_simulation(sim, [&](const pb::Sample& x) {
        if (x.t > skip + 1e-9) out.push_back(x);
    });
    return out;
}

}  // namespace

TEST_CASE("measure: an ideal (non-colliding) gas has P A = N kT exactly, and kT is the fluctuation energy") {
    // 50 disks of radius 1e-5 m in a periodic 1 m box: the mean free path
    // 1 / (n 4 r) = 500 m, so in 0.5 s at 0.1 m/s no pair ever meets and the
    // virial term is zero; P must then be N kT / A to rounding.
    pb::Scene s = disk_gas(50, 1e-5, 50 * kPi * 1e-10, pb::Boundary::Periodic);
    s.integrator.method = pb::Integrator::SymplecticEuler;
    s.integrator.dt = 1e-3;
    s.run.output_interval = 0.1;
    s.particles.velocity_distribution = pb::VelocityDistribution::Maxwell;
    pb::Simulation sim(s);
    const auto rows = samples_after(s, 0.5, 0.0, &sim);
    REQUIRE(sim.counters().collisions == 0);
    REQUIRE(rows.size() == 5);
    // kT from its definition, with the centre-of-mass velocity removed
    const pb::State& st = sim.state();
    pb::Vec2 p = pb::Vec2::Zero();
    double m = 0.0;
    for (std::size_t i = 0; i < st.size(); ++i) p += st.mass[i] * st.velocity[i], m += st.mass[i];
    double kT = 0.0;
    for (std::size_t i = 0; i < st.size(); ++i) kT += 0.5 * st.mass[i] * (st.velocity[i] - p / m).squaredNorm();
    kT /= double(st.size());
    CHECK(rows.back().kT == doctest::Approx(kT).epsilon(1e-12));
    for (const auto& row : rows) CHECK(row.pressure == doctest::Approx(50 * row.kT / 1.0).epsilon(1e-12));
    // off, nothing is measured
    pb::Scene off = s;
    off.measure = {};
    const auto plain = samples_after(off, 0.2, 0.0);
    CHECK(plain.back().pressure == 0.0);
    CHECK(plain.back().wall_pressure.empty());
}

TEST_CASE("measure: the hard-disk equation of state, Z = P A / (N kT), against Henderson (1975) for phi 0.1-0.6") {
    // 400 elastic disks in a periodic box, event-driven: P from the impulses
    // (physics.md 11.2). Henderson's Z = (1 + phi^2/8) / (1 - phi)^2 is good to
    // about 1 % up to phi = 0.6 for N -> infinity. The run: 10 s to forget the
    // start, then 40 s of 0.5 s windows (80 of them). The spread of the window
    // means, measured here, is about 1-2 % of Z per window, so the 80-window
    // mean has a standard error of 0.2 %; finite-N corrections at N = 400 are
    // O(1/N) = 0.25 %. A tolerance of 3 % covers Henderson's 1 % plus these
    // several times over and still fails a virial off by a factor (a missing
    // 1/2, a missing radius) or a pressure without the impulse term (Z = 1).
    for (const double phi : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}) {
        CAPTURE(phi);
        const pb::Scene s = disk_gas(400, 0.01, phi, pb::Boundary::Periodic);
        const auto rows = samples_after(s, 50.0, 10.0);
        const double area = s.box.width * s.box.height;
        double z = 0.0;
        for (const auto& row : rows) z += row.pressure * area / (400 * row.kT);
        z /= double(rows.size());
        const double henderson = (1.0 + phi * phi / 8.0) / ((1.0 - phi) * (1.0 - phi));
        MESSAGE("phi = " << phi << ": Z = " << z << ", Henderson " << henderson);
        CHECK(z == doctest::Approx(henderson).epsilon(0.03));
    }
}

TEST_CASE("measure: an elastic 2D gas relaxes to Maxwell-Boltzmann, <v^4>/<v^2>^2 -> 2") {
    // The start is speeds uniform in [0, v_max] (ratio 9/5 = 1.8). In 2D
    // equilibrium v^2 is exponential, so the ratio is 2. From 20 snapshots of
    // 400 disks after 10 s (hundreds of collisions per disk): 8000 speeds,
    // the estimate's standard error about sqrt(20 / 8000) / 2 x 2 = 0.05 if
    // independent; 0.12 is more than twice that and far from 1.8.
    pb::Scene s = disk_gas(400, 0.01, 0.2, pb::Boundary::Periodic);
    s.run.output_interval = 1.0;
    s.run.t_max = 10.0;
    pb::Simulation sim(s);
    pb::run_simulation(sim, nullptr);
    double v2 = 0.0, v4 = 0.0;
    long n = 0;
    for (int snapshot = 0; snapshot < 20; ++snapshot) {
        for (int k = 0; k < 100; ++k) sim.step();  // 1 s apart
        for (const auto& v : sim.state().velocity) {
            const double x = v.squaredNorm();
            v2 += x;
            v4 += x * x;
            ++n;
        }
    }
    v2 /= double(n);
    v4 /= double(n);
    MESSAGE("<v^4>/<v^2>^2 = " << v4 / (v2 * v2));
    CHECK(v4 / (v2 * v2) == doctest::Approx(2.0).epsilon(0.06));
}

TEST_CASE("measure: in a walled equilibrium gas the wall pressure matches the bulk virial") {
    // The virial theorem for hard disks in a hard rectangle (elastic,
    // frictionless): the centres reach the walls at r from them, so
    // 2 P_wall (W - 2r)(H - 2r) = <sum m v^2> + <sum r_ij . J_ij> / dt, i.e.
    // P_wall (W - 2r)(H - 2r) = P_virial W H on average. Over 40 s (about
    // 4 x 10^4 wall impacts at phi = 0.2 with 400 disks) the relative error
    // of the mean wall pressure is about 1 %, the virial's less; 4 %.
    const pb::Scene s = disk_gas(400, 0.01, 0.2, pb::Boundary::Walls);
    const auto rows = samples_after(s, 50.0, 10.0);
    double p_wall = 0.0, p_virial = 0.0;
    for (const auto& row : rows) {
        REQUIRE(row.wall_pressure.size() == 4);
        for (int k = 0; k < 4; ++k) p_wall += row.wall_pressure[k] / 4.0;
        p_virial += row.pressure;
    }
    const double W = s.box.width, H = s.box.height, r = 0.01;
    const double ratio = p_wall * (W - 2 * r) * (H - 2 * r) / (p_virial * W * H);
    MESSAGE("wall / bulk virial pressure (area-corrected): " << ratio);
    CHECK(ratio == doctest::Approx(1.0).epsilon(0.04));
}
