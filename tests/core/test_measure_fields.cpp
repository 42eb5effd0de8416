// [measure] fields and speed_histogram (physics.md 11.2): the coarse-grained
// fields against sums they must reproduce exactly, the per-cell stress against
// the bulk virial pressure, and the histogram against the Maxwell-Boltzmann
// density it is drawn from.
#include "core/measure_fields.hpp"
#include "core/metrics.hpp"
#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// An elastic, frictionless disk gas in a periodic square box, event-driven,
// with fields on nx x nx cells.
pb::Scene disk_gas(int n, double r, double phi, int cells) {
    pb::Scene s;
    const double side = std::sqrt(n * kPi * r * r / phi);
    s.box.width = s.box.height = side;
    s.box.set_boundary(pb::Boundary::Periodic);
    s.particles.count = n;
    s.particles.radius = r;
    s.particles.shape = pb::Shape::Disk;
    s.particles.max_speed = 0.1;
    s.particles.max_omega = 0.0;
    s.collision.restitution = 1.0;
    s.collision.friction = 0.0;
    s.integrator.method = pb::Integrator::EventDriven;
    s.integrator.dt = 0.01;
    s.run.stop_at_ubar = 0.0;
    s.run.output_interval = 0.5;
    s.measure.pressure = s.measure.temperature = true;
    s.measure.fields = pb::Vec2(cells, cells);
    return s;
}

}  // namespace

TEST_CASE("fields: number density and area fraction sum to N and to the disks' area; a drift is every cell's velocity") {
    pb::Scene s = disk_gas(300, 0.01, 0.2, 7);  // 7 x 7: cells that do not divide anything evenly
    s.integrator.method = pb::Integrator::SymplecticEuler;
    s.integrator.dt = 1e-3;
    pb::Simulation sim(s);
    pb::FieldAccumulator acc(7, 7, s.box.width, s.box.height);
    const int samples = 5;
    for (int k = 0; k < samples; ++k) {
        for (int step = 0; step < 20; ++step) sim.step();
        acc.add(sim.state(), sim.counters().interval_impulses, 0.0);
    }
    const pb::FieldFrame f = acc.take_frame(sim.state().time);
    REQUIRE(f.cells() == 49u);
    CHECK(f.samples == samples);
    const double cell_area = f.cell_width * f.cell_height;
    double n = 0.0, covered = 0.0;
    for (std::size_t c = 0; c < f.cells(); ++c) {
        n += f.number_density[c] * cell_area;
        covered += f.area_fraction[c] * cell_area;
    }
    // (each cell's average of whole counts: exact up to the rounding of a sum of 49)
    CHECK(n == doctest::Approx(300.0).epsilon(1e-12));
    double disks = 0.0;
    for (double r : sim.state().radius) disks += kPi * r * r;
    CHECK(covered == doctest::Approx(disks).epsilon(1e-12));
    CHECK(acc.empty());  // take_frame starts again

    // every particle moving with the same velocity: each occupied cell has it, and kT = 0
    pb::State& st = sim.edit_state();
    for (auto& v : st.velocity) v = pb::Vec2(0.3, -0.2);
    sim.state_changed();
    acc.add(sim.state(), sim.counters().interval_impulses, 0.0);
    const pb::FieldFrame drift = acc.take_frame(sim.state().time);
    for (std::size_t c = 0; c < drift.cells(); ++c) {
        if (drift.number_density[c] == 0.0) continue;
        CHECK(drift.vx[c] == doctest::Approx(0.3).epsilon(1e-12));
        CHECK(drift.vy[c] == doctest::Approx(-0.2).epsilon(1e-12));
        CHECK(drift.kT[c] <= 1e-12 * 0.5 * st.mass[0] * 0.13);
    }
}

TEST_CASE("fields: the cells' stress adds up to the bulk virial pressure of an elastic disk gas") {
    // The pair virial summed over the cells is the bulk virial (each impulse
    // goes to exactly one cell, and tr(r (x) J) = |r| J_n): equal to rounding.
    // The kinetic parts differ: a cell's is about its own mean velocity
    // (pooled over the samples), so the cells' mean kinetic pressure is lower,
    // at most by about cells / N = 16/400 = 4 % of the kinetic term (one
    // sample), which is 1/Z = 0.4 of P at phi = 0.3: 1.6 % (measured: 0.3 %).
    // Tolerance 3 %.
    const pb::Scene s = disk_gas(400, 0.01, 0.3, 4);
    pb::Simulation sim(s);
    pb::FieldAccumulator acc(4, 4, s.box.width, s.box.height);
    double pressure_sum = 0.0;
    int rows = 0;
    pb::Scene run = s;
    run.run.t_max = 10.0;
    sim.set_scene(run);
    pb::run_simulation(sim, [&](const pb::Sample& x) {
        const pb::ImpulseTally& tally = sim.counters().interval_impulses;
        double trace = 0.0;
        for (std::size_t c = 0; c < 16; ++c) trace += tally.cells[3 * c] + tally.cells[3 * c + 2];
        CHECK(trace == doctest::Approx(tally.virial).epsilon(1e-12));
        if (x.t < 2.0) return;  // the start forgotten
        acc.add(sim.state(), tally, x.t - sim.counters().interval_start);
        pressure_sum += x.pressure;
        ++rows;
    });
    const pb::FieldFrame f = acc.take_frame(sim.state().time);
    double cells_pressure = 0.0;
    for (std::size_t c = 0; c < f.cells(); ++c) cells_pressure += 0.5 * (f.p_xx[c] + f.p_yy[c]);
    cells_pressure /= double(f.cells());
    const double bulk = pressure_sum / rows;
    MESSAGE("cells' mean pressure " << cells_pressure << " N/m, bulk " << bulk << " N/m");
    CHECK(cells_pressure == doctest::Approx(bulk).epsilon(0.03));
    CHECK(cells_pressure < bulk);  // the cells' kinetic part is about their own mean velocity
}

TEST_CASE("speed histogram: a sample drawn from 2D Maxwell-Boltzmann reproduces its density") {
    // speeds at the quantiles of p(v) = (m v/kT) exp(-m v^2/(2 kT)):
    // v = sqrt(-(2 kT/m) ln(1 - u)) for u on a regular grid in (0, 1)
    const double kT = 2e-5, m = 0.01;
    std::vector<double> speeds;
    const int n = 200000;
    for (int k = 0; k < n; ++k) speeds.push_back(std::sqrt(-2.0 * kT / m * std::log(1.0 - (k + 0.5) / n)));
    const pb::SpeedHistogram h = pb::speed_histogram(speeds, kT, m, 40);
    REQUIRE(h.count.size() == 40u);
    CHECK(std::accumulate(h.count.begin(), h.count.end(), 0LL) == n);
    double integral = 0.0, l1 = 0.0;
    for (std::size_t k = 0; k < h.count.size(); ++k) {
        const double width = h.upper[k] - h.lower[k];
        integral += h.density[k] * width;
        l1 += std::abs(h.density[k] - h.maxwell_boltzmann[k]) * width;
    }
    CHECK(integral == doctest::Approx(1.0).epsilon(1e-12));
    // a bin's mean density against the density at its centre differs by
    // (width^2/24) p'' -- with 40 bins over ~5.5 thermal speeds, below 1e-3 in all
    MESSAGE("L1 distance " << l1);
    CHECK(l1 < 5e-3);
    // and a uniform sample does not pass for it
    std::vector<double> uniform;
    for (int k = 0; k < n; ++k) uniform.push_back(speeds.back() * (k + 0.5) / n);
    const pb::SpeedHistogram u = pb::speed_histogram(uniform, kT, m, 40);
    double l1_uniform = 0.0;
    for (std::size_t k = 0; k < u.count.size(); ++k)
        l1_uniform += std::abs(u.density[k] - u.maxwell_boltzmann[k]) * (u.upper[k] - u.lower[k]);
    CHECK(l1_uniform > 0.5);
}
