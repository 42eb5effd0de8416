#include "run_loop.hpp"

#include "flow_field.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace pb {

namespace {

// [measure] (physics.md 11.2) over the output interval that ends now: the
// virial pressure P = (1/(2A)) [sum m |v - u|^2 + (1/dt) sum |r_ij| |J_n|]
// (the kinetic term at the end of the interval; the impulses over it), and
// the pressure on each box side and obstacle, sum |J_n| / (L dt).
void measure(const Simulation& sim, Sample& out) {
    const Scene& scene = sim.scene();
    const State& s = sim.state();
    const Counters& c = sim.counters();
    const double kT = granular_temperature(s);
    if (scene.measure.temperature) out.kT = kT;
    if (!scene.measure.pressure) return;
    const double area = scene.box.width * scene.box.height;
    const double span = s.time - c.interval_start;
    // (the first row, at the start: the kinetic term alone)
    const double per_time = span > 0.0 ? 1.0 / span : 0.0;
    out.pressure = (2.0 * double(s.size()) * kT + c.interval_impulses.virial * per_time) / (2.0 * area);
    out.wall_pressure.assign(BoxParams::kSides + scene.walls.size(), 0.0);
    std::vector<double> length(out.wall_pressure.size(), 0.0);
    for (int side = 0; side < BoxParams::kSides; ++side) length[side] = side < 2 ? scene.box.height : scene.box.width;
    const auto& elements = sim.boundary().walls();
    for (std::size_t k = 0; k < elements.size() && k < c.interval_impulses.wall.size(); ++k) {
        const WallElement& w = elements[k];
        const bool side = w.kind == WallElement::Kind::BoxSide;
        const std::size_t slot = side ? static_cast<std::size_t>(w.side) : BoxParams::kSides + std::size_t(w.obstacle);
        out.wall_pressure[slot] += c.interval_impulses.wall[k] * per_time;
        if (!side) length[slot] += (w.b - w.a).norm();
    }
    for (std::size_t k = 0; k < out.wall_pressure.size(); ++k)
        out.wall_pressure[k] = length[k] > 0.0 ? out.wall_pressure[k] / length[k] : 0.0;
}

}  // namespace

Sample take_sample(const Simulation& sim, const TauTracker& tracker) {
    const State& s = sim.state();
    Sample out;
    out.t = s.time;
    out.u_avg = mean_speed(s, sim.threads());
    out.ubar = tracker.ubar(out.u_avg);
    out.kinetic = kinetic_energy(s);
    out.potential = sim.potential_energy();
    out.collisions = sim.counters().collisions;
    out.wall_hits = sim.counters().wall_hits;
    out.max_overlap = sim.counters().interval_max_overlap;
    out.wall_work = sim.counters().total_wall_work();
    out.n = static_cast<std::int64_t>(s.size());
    out.outflow = sim.open_boundaries().state().discharged;
    out.inflow = sim.open_boundaries().state().inserted;
    if (sim.forces().has_flow()) {
        out.strain_fraction = strain_fraction(s, sim.forces().flow());
        out.settling_speed = mean_settling_speed(s, sim.scene().forces.gravity);
    }
    if (sim.scene().measure.any()) measure(sim, out);
    if (const EnergyBudget* budget = sim.energy_budget()) out.energy_budget = budget->terms(s, sim.forces());
    return out;
}

std::string find_invalid_particle(const Simulation& sim) {
    const State& s = sim.state();
    const BoundaryModel& boundary = sim.boundary();
    auto finite = [](const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); };
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& x = s.position[i];
        const char* what = nullptr;
        if (!finite(x) || !finite(s.velocity[i]) || !std::isfinite(s.omega[i]) || !std::isfinite(angle_at(s, i)))
            what = "a value is not finite";
        else if (!boundary.inside(x) && !sim.open_boundaries().beyond_open_side(x))  // leaving: removed this step
            what = "its centre left the box";
        if (!what) continue;
        std::ostringstream msg;
        msg.precision(9);
        msg << "particle " << s.id[i] << " at t = " << s.time << " s (step " << s.steps << "): " << what
            << "; x = (" << x.x() << ", " << x.y() << ") m, v = (" << s.velocity[i].x() << ", "
            << s.velocity[i].y() << ") m/s, omega = " << s.omega[i] << " rad/s, r = " << s.radius[i] << " m";
        return msg.str();
    }
    return {};
}

RunResult run_simulation(Simulation& sim, const std::function<void(const Sample&)>& on_sample,
                         const std::function<bool()>& should_stop) {
    RunHooks hooks;
    hooks.on_sample = on_sample;
    hooks.should_stop = should_stop;
    return run_simulation_with_hooks(sim, hooks);
}

RunResult run_simulation_with_hooks(Simulation& sim, const RunHooks& hooks, const RunProgress* resume) {
    using Clock = std::chrono::steady_clock;
    const RunParams& run = sim.scene().run;
    const double interval = run.output_interval;
    RunResult result;
    TauTracker tracker(run);
    RunProgress progress;
    if (resume) {
        progress = *resume;
        tracker.restore(progress.tracker);
    } else {
        tracker.start(sim.state().time, mean_speed(sim.state(), sim.threads()));
        progress.last_output = sim.state().time;
        progress.next_output = sim.state().time + interval;
    }
    result.u_initial = tracker.u_initial();

    auto emit = [&]() {
        if (hooks.on_sample) hooks.on_sample(take_sample(sim, tracker));
        sim.reset_interval();
    };
    auto valid = [&]() {
        result.failure = find_invalid_particle(sim);
        return result.failure.empty();
    };
    if (!resume) {
        if (!valid()) return result;
        emit();
    }

    const double dt = sim.scene().integrator.dt;
    const double t_stop = run.t_max - 0.5 * dt;  // no extra step for round-off
    // (a peak reference is defined from the first motion on)
    auto stop_early = [&] { return run.stop_at_ubar > 0.0 && tracker.defined(); };
    // checkpoints fall due on output intervals, counted from t = 0
    const long checkpoint_every =
        hooks.checkpoint_interval > 0.0 && hooks.on_checkpoint
            ? std::max(1L, std::lround(std::ceil(hooks.checkpoint_interval / interval - 1e-9)))
            : 0;
    auto started = Clock::now();
    auto stepping_so_far = [&]() {
        return progress.stepping_seconds + std::chrono::duration<double>(Clock::now() - started).count();
    };

    while (sim.state().time < t_stop) {
        if (hooks.should_stop && hooks.should_stop()) {
            result.interrupted = true;
            break;
        }
        sim.step();
        sim.advance_angles();
        if (hooks.on_step) hooks.on_step(sim);
        const double t = sim.state().time;
        // the mean speed is needed every step only until tau (and the stop) are known
        if (!tracker.reached() || stop_early() || tracker.follows_peak()) {
            const double u = mean_speed(sim.state(), sim.threads());
            tracker.update(t, u);
            if (stop_early() && u / tracker.u_initial() <= run.stop_at_ubar) {
                result.stopped_at_ubar = true;
                break;
            }
        }
        if (t >= progress.next_output - 1e-9 * interval) {
            progress.stepping_seconds = stepping_so_far();
            // the guard: nothing invalid is ever written; what was written stays
            if (!valid()) break;
            emit();
            progress.last_output = t;
            const double k = std::floor(t / interval + 1e-9);
            progress.next_output = interval * (k + 1.0);
            if (checkpoint_every > 0 && std::lround(k) % checkpoint_every == 0) {
                progress.tracker = tracker.save();
                hooks.on_checkpoint(sim, progress);
            }
            started = Clock::now();
        }
    }
    progress.stepping_seconds = stepping_so_far();
    // the last row of a finished run; an interrupted one continues later from
    // its last output interval, so as not to write a row twice
    if (!result.interrupted && result.failure.empty() && sim.state().time != progress.last_output) {
        if (valid()) emit();
    }

    progress.tracker = tracker.save();
    result.progress = progress;
    result.tau = tracker.tau();
    result.u_reference = tracker.u_initial();
    result.t_end = sim.state().time;
    result.steps = sim.state().steps;
    result.stepping_seconds = progress.stepping_seconds;
    return result;
}

}  // namespace pb
