// particlebox run: a headless run writing timeseries.csv, final_state.csv and
// summary.json (design.md, "The command line").
#include "commands.hpp"
#include "export.hpp"
#include "output_files.hpp"

#include "core/checkpoint.hpp"
#include "core/parallel.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

namespace pb {

namespace fs = std::filesystem;

namespace {

std::string timeseries_row(const Sample& s) {
    // Ubar's column is empty when U(0) = 0 (design.md)
    const std::string ubar = s.ubar ? format("%.9g", *s.ubar) : "";
    return format("%.9g,%s,%.9g,%.9g,%.9g,%.9g,%lld,%.6g,%lld,%.9g\n", s.t, ubar.c_str(), s.u_avg,
                  s.kinetic.translational, s.kinetic.rotational, s.kinetic.total(),
                  static_cast<long long>(s.collisions), s.max_overlap, static_cast<long long>(s.wall_hits),
                  s.potential);
}

std::string final_state_csv(const State& s) {
    std::vector<std::size_t> order(s.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });
    std::string out = "id,x,y,vx,vy,angle,omega,radius,mass\n";
    for (std::size_t i : order)
        out += format("%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.id[i], s.position[i].x(),
                      s.position[i].y(), s.velocity[i].x(), s.velocity[i].y(), angle_at(s, i), s.omega[i],
                      s.radius[i], s.mass[i]);
    return out;
}

// Energy is conserved only by elastic, frictionless contacts without
// dissipative forces; then the relative drift of KE + PE is a check of the run.
bool conserves_energy(const Scene& sc) {
    const auto& c = sc.collision;
    const bool walls_elastic = sc.box.boundary == Boundary::Periodic ||
                               (c.wall_restitution == 1.0 && c.wall_friction == 0.0 &&
                                sc.box.wall_model == WallModel::Crowe);
    const bool fluid_off = !sc.has_fluid() || (sc.fluid.drag == DragModel::Off && !sc.fluid.spin_drag);
    return c.model == CollisionModel::Crowe && c.restitution == 1.0 && c.friction == 0.0 &&
           walls_elastic && fluid_off && sc.resolved_rest_velocity() == 0.0;
}

}  // namespace

namespace {

// SIGINT / SIGTERM: the run finishes its step, checkpoints and stops.
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

struct SignalGuard {
    SignalGuard() {
        g_signal = 0;
        previous_int_ = std::signal(SIGINT, on_signal);
        previous_term_ = std::signal(SIGTERM, on_signal);
    }
    ~SignalGuard() {
        std::signal(SIGINT, previous_int_);
        std::signal(SIGTERM, previous_term_);
    }
    void (*previous_int_)(int);
    void (*previous_term_)(int);
};

const char* kCheckpointFile = "checkpoint.txt";

std::string read_text_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw SceneError(p.string() + ": cannot read it");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool directory_has_entries(const fs::path& dir) {
    std::error_code ec;
    return fs::is_directory(dir, ec) && fs::directory_iterator(dir, ec) != fs::directory_iterator();
}

}  // namespace

int run_command(const RunOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    const bool resuming = !options.resume_dir.empty();

    // everything that can be wrong with the input is found before anything is written
    std::optional<Checkpoint> checkpoint;
    Scene scene;
    fs::path out;
    if (resuming) {
        if (options.exports.any())
            throw SceneError("--resume: --frames, --plot, --video and --vtk cannot be resumed; run again without them");
        if (!options.overrides.empty())
            throw SceneError("--resume: the scene is the one saved in " + options.resume_dir +
                             "/scene.toml; --set, --seed and --tmax are not accepted");
        out = options.resume_dir;
        if (!fs::exists(out / kCheckpointFile))
            throw SceneError("--resume " + out.string() + ": no " + kCheckpointFile +
                             " there (a run writes one with --checkpoint-every, or when interrupted)");
        scene = load_scene_file((out / "scene.toml").string());
        checkpoint = checkpoint_from_text(read_text_file(out / kCheckpointFile), (out / kCheckpointFile).string());
    } else {
        scene = load_scene(options.scene, options.overrides);
        out = options.out_dir.empty() ? fs::path("out") / scene.name : fs::path(options.out_dir);
        if (directory_has_entries(out) && !options.force)
            throw SceneError("--out " + out.string() +
                             " is not empty: add --force to overwrite it, or --resume it to continue a run saved there");
    }
    Simulation sim = checkpoint ? Simulation(scene, checkpoint->state) : Simulation(scene);
    sim.set_threads(options.threads > 0 ? options.threads : hardware_threads());
    std::unique_ptr<Exporter> exporter;  // validates --size, --frame-every, ffmpeg before anything is written
    if (options.exports.any()) exporter = std::make_unique<Exporter>(options.exports, scene, out);

    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
        throw SceneError("--out " + out.string() + ": cannot create the output directory (" + ec.message() + ")");
    // summary.json marks a complete run: an old one must not vouch for this run's files
    fs::remove(out / "summary.json", ec);

    AtomicFile timeseries((out / "timeseries.csv").string());
    RunProgress* resume_progress = nullptr;
    if (checkpoint) {
        // the rows up to the checkpoint, from the file as it was left
        const fs::path previous = fs::exists(out / "timeseries.csv") ? out / "timeseries.csv"
                                                                      : out / "timeseries.csv.tmp";
        const std::string rows = read_text_file(previous);
        if (static_cast<std::int64_t>(rows.size()) < checkpoint->timeseries_bytes)
            throw SceneError(previous.string() + ": shorter than the checkpoint says; cannot resume");
        timeseries.write(rows.substr(0, checkpoint->timeseries_bytes));
        restore_checkpoint(sim, *checkpoint);
        resume_progress = &checkpoint->progress;
    } else {
        timeseries.write("t,ubar,u_avg,ke_trans,ke_rot,ke_total,collisions,max_overlap,wall_hits,pe_gravity\n");
        write_file_atomic((out / "scene.toml").string(), scene_to_toml(scene));
    }

    const double energy_start = checkpoint ? checkpoint->progress.initial_energy
                                           : kinetic_energy(sim.state()).total() + sim.potential_energy();
    auto save_checkpoint = [&](const Simulation& s, RunProgress progress) {
        progress.initial_energy = energy_start;
        write_file_atomic((out / kCheckpointFile).string(),
                          checkpoint_to_text(s, progress, timeseries.flushed_size()));
    };

    RunHooks hooks;
    hooks.on_sample = [&](const Sample& s) {
        timeseries.write(timeseries_row(s));
        if (exporter) exporter->on_sample(sim, s);
    };
    hooks.should_stop = [] { return g_signal != 0; };
    hooks.checkpoint_interval = options.checkpoint_every;
    hooks.on_checkpoint = save_checkpoint;

    SignalGuard signals;
    if (exporter) exporter->start(sim);
    const RunResult result = run_simulation_with_hooks(sim, hooks, resume_progress);
    const bool complete = !result.interrupted && result.failure.empty();
    if (exporter && complete) exporter->finish(sim, result);
    const double energy_end = kinetic_energy(sim.state()).total() + sim.potential_energy();

    // what was written stays; the state is written only if it is valid
    if (result.interrupted) save_checkpoint(sim, result.progress);
    timeseries.commit();
    if (result.failure.empty()) write_file_atomic((out / "final_state.csv").string(), final_state_csv(sim.state()));
    if (complete) fs::remove(out / kCheckpointFile, ec);

    const Counters& counters = sim.counters();
    const double n = double(sim.state().size());
    const double wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    std::optional<double> energy_drift;
    if (conserves_energy(scene) && energy_start > 0.0)
        energy_drift = (energy_end - energy_start) / energy_start;
    const int signal_number = g_signal;

    JsonObject summary;
    summary.add("scene", scene.name)
        .add("description", scene.description)
        .add("complete", complete);
    if (result.interrupted)
        summary.add("interrupted_by", signal_number == SIGTERM ? "SIGTERM" : "SIGINT")
            .add("resume", "particlebox run --resume " + out.string());
    if (!result.failure.empty()) summary.add("error", result.failure);
    summary.add("particles", static_cast<long long>(sim.state().size()))
        .add("shape", to_string(scene.particles.shape))
        .add("integrator", to_string(scene.integrator.method))
        .add("pair_search", to_string(sim.last_pair_search()))
        .add("threads", sim.threads())
        .add("tau", result.tau)
        .add("u_initial", result.u_initial)
        .add("stopped_at_ubar", result.stopped_at_ubar)
        .add("t_end", result.t_end)
        .add("steps", static_cast<long long>(result.steps))
        .add("wall_seconds", wall_seconds)
        .add("stepping_seconds", result.stepping_seconds)
        .add("particle_steps_per_second",
             result.stepping_seconds > 0.0 ? n * double(result.steps) / result.stepping_seconds : 0.0)
        .add("collisions", static_cast<long long>(counters.collisions))
        .add("wall_hits", static_cast<long long>(counters.wall_hits))
        .add("max_overlap", counters.max_overlap)
        .add("fast_steps", static_cast<long long>(counters.fast_steps))
        .add("energy_drift", energy_drift)
        .raw("parameters", scene_to_json(scene));
    write_file_atomic((out / "summary.json").string(), summary.str() + "\n");

    if (!result.failure.empty()) {
        std::fprintf(stderr, "particlebox: run failed: %s; outputs up to the previous interval are in %s/\n",
                     result.failure.c_str(), out.string().c_str());
        return 1;
    }
    if (result.interrupted) {
        std::fprintf(stderr, "particlebox: interrupted at t = %.6g s; continue with: particlebox run --resume %s\n",
                     result.t_end, out.string().c_str());
        return 128 + signal_number;
    }
    if (counters.fast_steps > 0)
        std::fprintf(stderr,
                     "particlebox: warning: in %lld steps a particle moved more than the smallest radius "
                     "(collisions may be missed); use a smaller integrator.dt\n",
                     static_cast<long long>(counters.fast_steps));
    if (!options.quiet) {
        if (result.tau)
            std::printf("tau = %.6g s (Ubar first reached %.2g)\n", *result.tau, scene.run.tau_threshold);
        else if (result.u_initial > 0.0)
            std::printf("tau not reached: Ubar stayed above %.2g until t = %.6g s\n", scene.run.tau_threshold,
                        result.t_end);
        else
            std::printf("tau undefined: the scene starts at rest (U(0) = 0)\n");
        std::printf("%zu particles, %lld steps to t = %.6g s, %.3g s wall, %.3g particle-steps/s\n",
                    sim.state().size(), static_cast<long long>(result.steps), result.t_end, wall_seconds,
                    result.stepping_seconds > 0.0 ? n * double(result.steps) / result.stepping_seconds : 0.0);
        std::printf("outputs in %s/ (timeseries.csv, final_state.csv, summary.json, scene.toml)\n",
                    out.string().c_str());
        if (exporter) {
            for (const auto& line : exporter->written()) std::printf("%s\n", line.c_str());
            std::printf("export: %.3g s wall\n", exporter->seconds());
        }
    }
    return 0;
}

}  // namespace pb
