// particlebox bench: particle-steps per second on the built-in benchmark
// scenes (the same `gas` and `pile` files the tests and the window use).
#include "commands.hpp"
#include "output_files.hpp"

#include "core/measure_fields.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <thread>

namespace pb {

namespace {

std::string machine_description() {
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line, model = "unknown CPU";
    while (std::getline(cpuinfo, line))
        if (line.rfind("model name", 0) == 0) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    return format("%s, %u hardware threads, g++ %s", model.c_str(), std::thread::hardware_concurrency(),
                  __VERSION__);
}

struct BenchCase {
    std::string label;
    Scene scene;
    int warmup_steps = 0;
    bool samples = false;  // take a timeseries sample every output interval, as a run does
};

// Gas at area fraction 0.1: the gas scene, the box sized for N.
BenchCase gas_case(long n) {
    Scene base = load_scene("gas");
    const double r = base.particles.radius;
    const double side = std::sqrt(double(n) * M_PI * r * r / 0.1);
    BenchCase c;
    c.label = format("gas N=%ld", n);
    c.scene = load_scene("gas", {format("particles.count=%ld", n), format("box.width=%.17g", side),
                                 format("box.height=%.17g", side), "particles.layout=\"random\""});
    c.warmup_steps = 10;
    return c;
}

// A pile: the pile scene's grid packed close (gaps of 5 % of r), so that it is
// in contact within a few hundred steps; timed while it settles.
BenchCase pile_case(long n) {
    Scene base = load_scene("pile");
    const double r = base.particles.radius;
    const double side = 4.0 * r + 2.1 * r * std::ceil(std::sqrt(double(n)));
    BenchCase c;
    c.label = format("pile N=%ld", n);
    c.scene = load_scene("pile", {format("particles.count=%ld", n), format("box.width=%.17g", side),
                                  format("box.height=%.17g", side), "particles.layout=\"grid\"",
                                  "particles.max_speed=0.0", "particles.max_omega=0.0"});
    c.warmup_steps = 300;
    return c;
}

// The cost of a flowing fluid: the settling-cells scene scaled to N at the
// same area fraction (cells of the same size), and the same scene in still
// water. The particles settle in both, so both move and evaluate the same
// drag (at Re > 0), buoyancy, added mass and spin drag; the difference is the
// flow (physics.md 12).
std::vector<BenchCase> fluid_cases(long n) {
    Scene base = load_scene("settling-cells");
    const double scale = std::sqrt(double(n) / double(base.particles.count));
    const double side = base.box.width * scale;
    const double cells = std::max(1.0, std::round(base.fluid.flow_cells.x() * scale));
    std::vector<BenchCase> out;
    for (const char* flow : {"still", "taylor-green"}) {  // still: the same keys, the fluid at rest
        BenchCase c;
        c.label = format("%s N=%ld", std::string(flow) == "still" ? "still-fluid" : "flowing-fluid", n);
        c.scene = load_scene("settling-cells", {format("particles.count=%ld", n), format("box.width=%.17g", side),
                                              format("box.height=%.17g", side), format("fluid.flow=\"%s\"", flow),
                                              format("fluid.flow_cells=[%.17g,%.17g]", cells, cells)});
        c.warmup_steps = 1000;  // settled to their terminal speed (tau_p = 0.09 s = 190 steps)
        out.push_back(c);
    }
    return out;
}

// The gas with [measure] on or off, sampled every output interval as a run
// is: the cost of measuring is the difference of the pair.
BenchCase measure_case(long n, bool on) {
    BenchCase c = gas_case(n);
    c.label = format("gas-%s N=%ld", on ? "measure" : "sampled", n);
    c.scene.measure.pressure = c.scene.measure.temperature = on;
    if (on) c.scene.measure.fields = Vec2(32.0, 32.0);  // 32 x 32 cells, added up at every sample
    c.samples = true;
    return c;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

int bench_command(const BenchOptions& options) {
    using Clock = std::chrono::steady_clock;
    std::vector<BenchCase> cases;
    for (long n : options.sizes) cases.push_back(gas_case(n));
    if (options.pile_size > 0) cases.push_back(pile_case(options.pile_size));
    if (options.flow_size > 0)
        for (auto& c : fluid_cases(options.flow_size)) cases.push_back(c);
    if (options.measure_size > 0)
        for (bool on : {false, true}) cases.push_back(measure_case(options.measure_size, on));

    const std::string machine = machine_description();
    std::printf("# particlebox bench on %s\n# median of %d repeats of ~%.2g s each\n", machine.c_str(),
                options.repeats, options.seconds);
    std::printf("%-16s %10s %8s %14s %10s %10s %10s\n", "case", "particles", "threads", "p-steps/s", "ns/p-step",
                "bytes/p", "contacts");
    std::string csv =
        "case,particles,threads,particle_steps_per_second,ns_per_particle_step,bytes_per_particle,repeats,machine\n";
    for (auto& c : cases) {
        for (int threads : options.threads) {
            Simulation sim(c.scene);
            sim.set_threads(threads);
            for (int k = 0; k < c.warmup_steps; ++k) sim.step();
            const double n = double(sim.state().size());
            const long sample_every = std::max(1L, std::lround(c.scene.run.output_interval / c.scene.integrator.dt));
            TauTracker tracker(c.scene.run.tau_threshold);
            tracker.start(sim.state().time, mean_speed(sim.state()));
            sim.reset_interval();
            std::optional<FieldAccumulator> fields;
            if (c.scene.measure.has_fields())
                fields.emplace(int(c.scene.measure.fields.x()), int(c.scene.measure.fields.y()), c.scene.box.width,
                               c.scene.box.height);
            std::vector<double> rates;
            for (int rep = 0; rep < options.repeats; ++rep) {
                long steps = 0;
                const auto start = Clock::now();
                double elapsed = 0.0;
                while (elapsed < options.seconds) {
                    sim.step();
                    ++steps;
                    if (c.samples && sim.state().steps % sample_every == 0) {
                        volatile double sink = take_sample(sim, tracker).pressure;
                        (void)sink;
                        if (fields)
                            fields->add(sim.state(), sim.counters().interval_impulses,
                                        sim.state().time - sim.counters().interval_start);
                        sim.reset_interval();
                    }
                    if (steps % 8 == 0 || n > 50000)
                        elapsed = std::chrono::duration<double>(Clock::now() - start).count();
                }
                rates.push_back(n * double(steps) / elapsed);
            }
            const double rate = median(rates);
            const double bytes = double(sim.memory_bytes()) / n;
            std::printf("%-16s %10.0f %8d %14.4g %10.1f %10.0f %10zu\n", c.label.c_str(), n, threads, rate,
                        1e9 / rate, bytes, sim.pair_contacts().size());
            std::fflush(stdout);
            csv += format("%s,%.0f,%d,%.6g,%.3f,%.0f,%d,\"%s\"\n", c.label.c_str(), n, threads, rate, 1e9 / rate,
                          bytes, options.repeats, machine.c_str());
        }
    }
    if (!options.csv_path.empty()) write_file_atomic(options.csv_path, csv);
    return 0;
}

}  // namespace pb
