// particlebox bench: particle-steps per second on the built-in benchmark
// scenes (the same `gas` and `pile` files the tests and the window use).
#include "commands.hpp"
#include "output_files.hpp"

#include "core/parallel.hpp"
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

#include <signal.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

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
    std::optional<State> start;  // every thread count starts from this state (else the scene's initial one)
    long warmup_steps = 0;
    // > 0: the timed steps are the span_steps after the warm-up, taken again
    // from the warmed-up state as often as the repeat's time asks (the clock
    // stopped while it is put back). A cooling gas is then timed in the same
    // stretch of its evolution at every N: a small N, cheap per step, would
    // otherwise run on for minutes of simulated time into a cold gas whose
    // list lasts many times longer.
    long span_steps = 0;
    bool samples = false;  // take a timeseries sample every output interval, as a run does
};

// Gas at area fraction 0.1: the gas scene, the box sized for N. The scene's
// defaults (dt = 1e-4 s, speeds up to 0.1 m/s) move a particle 1/2000 of its
// radius a step; `fast` is the gas a user runs for tau statistics (dt = 1e-3 s,
// docs/accuracy.md, speeds up to 1 m/s): 1/20 of a radius a step.
BenchCase gas_case(long n, bool fast = false) {
    Scene base = load_scene("gas");
    const double r = base.particles.radius;
    const double side = std::sqrt(double(n) * M_PI * r * r / 0.1);
    BenchCase c;
    c.label = format("%s N=%ld", fast ? "gas-dt1e-3" : "gas", n);
    std::vector<std::string> overrides = {format("particles.count=%ld", n), format("box.width=%.17g", side),
                                          format("box.height=%.17g", side), "particles.layout=\"random\""};
    if (fast) {
        overrides.push_back("integrator.dt=1e-3");
        overrides.push_back("particles.max_speed=1.0");
    }
    c.scene = load_scene("gas", overrides);
    c.warmup_steps = 10;
    // the gas's first 0.2 s: with speeds to 1 m/s its mean speed halves in 1.3 s (N = 10^3)
    c.span_steps = std::lround(0.2 / c.scene.integrator.dt);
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

// The same pile settled first (once, for every thread count alike): a bed at
// rest, whose work per step does not change with the bench's length -- the
// pile above times a bed while it settles. The state is taken after `settle`
// seconds and every thread count starts from it.
BenchCase settled_pile_case(long n, double settle = 1.0) {
    BenchCase c = pile_case(n);
    c.label = format("pile-settled N=%ld", n);
    Simulation sim(c.scene);
    sim.set_threads(hardware_threads());  // (the same state on any number)
    const long steps = std::lround(settle / c.scene.integrator.dt);
    for (long k = 0; k < steps; ++k) sim.step();
    sim.advance_angles();
    c.start = sim.state();
    c.warmup_steps = 10;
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

// A silo discharging in steady state (the silo scene: 2000 grains fed back in
// at the top), timed once the flow through the orifice is established.
BenchCase silo_case() {
    BenchCase c;
    c.label = "silo N=2000";
    c.scene = load_scene("silo");
    c.warmup_steps = std::lround(1.0 / c.scene.integrator.dt);  // filled at 0.5 s, flowing by 1 s
    return c;
}

// The silo made wider to hold n grains (2000 in the scene's 0.4 m): the same
// fill height, the same 6 cm orifice in the middle of the floor, the outlet
// and the inlet across the whole width, the inlet's rate in proportion (the
// silo fills in the same 0.5 s). Timed once it discharges, as above.
BenchCase silo_case(long n) {
    BenchCase c;
    c.label = format("silo N=%ld", n);
    c.scene = load_scene("silo");
    const double base_width = c.scene.box.width, k = double(n) / double(c.scene.inlets.at(0).count);
    const double width = base_width * k, centre = 0.5 * width;
    const double half_orifice = 0.5 * (c.scene.walls.at(1).points.at(0).x() - c.scene.walls.at(0).points.at(1).x());
    c.scene.box.width = width;
    c.scene.walls[0].points[1].x() = centre - half_orifice;
    c.scene.walls[1].points[0].x() = centre + half_orifice;
    c.scene.walls[1].points[1].x() = width;
    c.scene.outlets.at(0).b.x() = width;
    InletParams& inlet = c.scene.inlets[0];
    inlet.region_hi.x() = width - (base_width - inlet.region_hi.x());
    inlet.rate *= k;
    inlet.count = n;
    c.warmup_steps = std::lround(1.0 / c.scene.integrator.dt);
    return c;
}

// The vibrated bed (Gamma = 3) made n grains wide: the box widened in
// proportion, so the bed keeps its depth; timed after 0.5 s of shaking.
BenchCase vibrated_case(long n) {
    Scene base = load_scene("vibrated-bed");
    const double width = base.box.width * double(n) / double(base.particles.count);
    BenchCase c;
    c.label = format("vibrated N=%ld", n);
    c.scene = load_scene("vibrated-bed", {format("particles.count=%ld", n), format("box.width=%.17g", width)});
    c.warmup_steps = std::lround(0.5 / c.scene.integrator.dt);
    return c;
}

// The elastic, frictionless gas at area fraction 0.1 stepped event-driven:
// its figure is impacts (pair and wall) per second.
BenchCase event_driven_case(long n) {
    const double side = gas_case(n).scene.box.width;
    BenchCase c;
    c.label = format("event-driven N=%ld", n);
    c.scene = load_scene("gas", {format("particles.count=%ld", n), format("box.width=%.17g", side),
                                 format("box.height=%.17g", side), "particles.layout=\"random\"",
                                 "particles.max_speed=1.0", "integrator.method=\"event-driven\"",
                                 "integrator.dt=1e-3", "collision.restitution=1.0", "collision.friction=0.0",
                                 "collision.wall_restitution=1.0", "collision.wall_friction=0.0"});
    c.warmup_steps = 10;
    return c;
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


// A competing program that keeps one core busy (a spinning child process)
// while it is alive: the normal state of a research machine, where a sweep,
// a build or a second simulation holds a core.
class BusyCompetitor {
public:
    BusyCompetitor() {
        pid_ = fork();
        if (pid_ == 0) {
            volatile unsigned long spin = 0;
            for (;;) spin = spin + 1;
        }
    }
    ~BusyCompetitor() {
        if (pid_ <= 0) return;
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
    }
    BusyCompetitor(const BusyCompetitor&) = delete;
    BusyCompetitor& operator=(const BusyCompetitor&) = delete;

private:
    pid_t pid_ = -1;
};

struct BenchResult {
    double particle_steps = 0.0, impacts = 0.0;  // per second, medians of the repeats
    double steps_per_list = 0.0;                 // steps per neighbour-list build over the timed steps
};

// Seconds of the process's CPU time: with one thread on a busy machine, the
// cost of the steps whatever the scheduler did (bench --clock cpu).
double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The state a span starts from (BenchCase::span_steps), as a checkpoint has it.
struct SpanStart {
    State state;
    Counters counters;
    std::vector<std::uint64_t> report_contacts;
};

BenchResult time_case(const BenchCase& c, const BenchOptions& options, Simulation& sim) {
    using Clock = std::chrono::steady_clock;
    const bool cpu = options.clock == "cpu";
    const double n = double(sim.state().size());
    const long sample_every = std::max(1L, std::lround(c.scene.run.output_interval / c.scene.integrator.dt));
    TauTracker tracker(c.scene.run.tau_threshold);
    tracker.start(sim.state().time, mean_speed(sim.state()));
    sim.reset_interval();
    std::optional<FieldAccumulator> fields;  // [measure] fields: added up at every sample, as a run does
    if (c.scene.measure.has_fields())
        fields.emplace(int(c.scene.measure.fields.x()), int(c.scene.measure.fields.y()), c.scene.box.width,
                       c.scene.box.height);
    std::vector<double> rates, impact_rates;
    std::optional<SpanStart> span_start;
    if (c.span_steps > 0) span_start = SpanStart{sim.state(), sim.counters(), sim.report_contacts()};
    auto now = [&] { return cpu ? cpu_seconds() : std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); };
    const std::int64_t builds_before = sim.list_builds();
    std::int64_t timed_steps = 0;
    for (int rep = 0; rep < options.repeats; ++rep) {
        long steps = 0, in_span = 0;
        std::int64_t impacts = 0;
        std::int64_t impacts_before = sim.counters().collisions + sim.counters().wall_hits;
        const double start = now();
        double elapsed = 0.0, paused = 0.0;
        while (elapsed < options.seconds) {
            if (span_start && in_span == c.span_steps) {  // back to the span's start, off the clock
                const double stop = now();
                impacts += sim.counters().collisions + sim.counters().wall_hits - impacts_before;
                sim.restore(span_start->state, span_start->counters, span_start->report_contacts);
                impacts_before = sim.counters().collisions + sim.counters().wall_hits;
                in_span = 0;
                paused += now() - stop;
            }
            sim.step();
            ++steps;
            ++in_span;
            if (c.samples && sim.state().steps % sample_every == 0) {
                volatile double sink = take_sample(sim, tracker).pressure;
                (void)sink;
                if (fields)
                    fields->add(sim.state(), sim.counters().interval_impulses,
                                sim.state().time - sim.counters().interval_start);
                sim.reset_interval();
            }
            if (steps % 8 == 0 || n > 50000) elapsed = now() - start - paused;
        }
        impacts += sim.counters().collisions + sim.counters().wall_hits - impacts_before;
        timed_steps += steps;
        rates.push_back(n * double(steps) / elapsed);
        impact_rates.push_back(double(impacts) / elapsed);
    }
    const double builds = double(sim.list_builds() - builds_before);
    return {median(rates), median(impact_rates), builds > 0 ? double(timed_steps) / builds : 0.0};
}

}  // namespace

int bench_command(const BenchOptions& options) {
    std::vector<BenchCase> cases;
    for (long n : options.sizes) cases.push_back(gas_case(n));
    for (long n : options.fast_sizes) cases.push_back(gas_case(n, true));
    if (options.pile_size > 0) cases.push_back(pile_case(options.pile_size));
    if (options.settled_pile_size > 0) cases.push_back(settled_pile_case(options.settled_pile_size));
    if (options.silo) cases.push_back(silo_case());
    if (options.silo_size > 0) cases.push_back(silo_case(options.silo_size));
    if (options.vibrated_size > 0) cases.push_back(vibrated_case(options.vibrated_size));
    if (options.event_driven_size > 0) cases.push_back(event_driven_case(options.event_driven_size));
    if (options.flow_size > 0)
        for (auto& c : fluid_cases(options.flow_size)) cases.push_back(c);
    if (options.measure_size > 0)
        for (bool on : {false, true}) cases.push_back(measure_case(options.measure_size, on));

    const std::string machine = machine_description();
    std::printf("# particlebox bench on %s\n# median of %d repeats of ~%.2g s each (%s time); threads 0 = the default "
                "(the thread policy of run)\n",
                machine.c_str(), options.repeats, options.seconds, options.clock == "cpu" ? "CPU" : "wall");
    std::printf("%-20s %9s %7s %5s %12s %10s %12s %8s %9s %10s\n", "case", "particles", "threads", "busy",
                "p-steps/s", "ns/p-step", "impacts/s", "bytes/p", "contacts", "steps/list");
    std::string csv =
        "case,particles,threads,busy_competitor,particle_steps_per_second,ns_per_particle_step,impacts_per_second,"
        "bytes_per_particle,steps_per_list,repeats,machine\n";
    std::vector<bool> competitor = {false};
    if (options.contention) competitor.push_back(true);
    for (auto& c : cases) {
        for (bool busy : competitor) {
            for (int threads : options.threads) {
                Simulation sim = c.start ? Simulation(c.scene, *c.start) : Simulation(c.scene);
                sim.set_threads(threads);  // 0: kAutoThreads
                for (long k = 0; k < c.warmup_steps; ++k) sim.step();
                std::optional<BusyCompetitor> other;
                if (busy) other.emplace();
                const BenchResult r = time_case(c, options, sim);
                other.reset();
                const double n = double(sim.state().size());
                const double bytes = double(sim.memory_bytes()) / n;
                std::printf("%-20s %9.0f %7d %5s %12.4g %10.1f %12.4g %8.0f %9zu %10.1f\n", c.label.c_str(), n,
                            threads, busy ? "yes" : "no", r.particle_steps, 1e9 / r.particle_steps, r.impacts, bytes,
                            sim.pair_contacts().size(), r.steps_per_list);
                std::fflush(stdout);
                csv += format("%s,%.0f,%d,%d,%.6g,%.3f,%.6g,%.0f,%.1f,%d,\"%s\"\n", c.label.c_str(), n, threads,
                              int(busy), r.particle_steps, 1e9 / r.particle_steps, r.impacts, bytes, r.steps_per_list,
                              options.repeats, machine.c_str());
            }
        }
    }
    if (!options.csv_path.empty()) write_file_atomic(options.csv_path, csv);
    return 0;
}

}  // namespace pb
