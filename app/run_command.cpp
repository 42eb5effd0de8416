// particlebox run: a headless run writing timeseries.csv, final_state.csv and
// summary.json (design.md, "The command line").
#include "commands.hpp"
#include "export.hpp"
#include "output_files.hpp"

#include "core/parallel.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>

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
                      s.position[i].y(), s.velocity[i].x(), s.velocity[i].y(), s.angle[i], s.omega[i],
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

int run_command(const RunOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    // everything that can be wrong with the input is found before anything is written
    Scene scene = load_scene(options.scene, options.overrides);
    Simulation sim(scene);
    sim.set_threads(options.threads > 0 ? options.threads : hardware_threads());
    const fs::path out_planned = options.out_dir.empty() ? fs::path("out") / scene.name : fs::path(options.out_dir);
    std::unique_ptr<Exporter> exporter;  // validates --size, --frame-every, ffmpeg before anything is written
    if (options.exports.any()) exporter = std::make_unique<Exporter>(options.exports, scene, out_planned);

    const fs::path& out = out_planned;
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
        throw SceneError("--out " + out.string() + ": cannot create the output directory (" + ec.message() + ")");
    // summary.json marks a complete run: an old one must not vouch for this run's files
    fs::remove(out / "summary.json", ec);

    AtomicFile timeseries((out / "timeseries.csv").string());
    timeseries.write("t,ubar,u_avg,ke_trans,ke_rot,ke_total,collisions,max_overlap,wall_hits,pe_gravity\n");

    const double energy_start = kinetic_energy(sim.state()).total() + sim.potential_energy();
    if (exporter) exporter->start(sim);
    const RunResult result = run_simulation(sim, [&](const Sample& s) {
        timeseries.write(timeseries_row(s));
        if (exporter) exporter->on_sample(sim, s);
    });
    if (exporter) exporter->finish(sim, result);
    const double energy_end = kinetic_energy(sim.state()).total() + sim.potential_energy();

    timeseries.commit();
    write_file_atomic((out / "final_state.csv").string(), final_state_csv(sim.state()));
    write_file_atomic((out / "scene.toml").string(), scene_to_toml(scene));

    const Counters& counters = sim.counters();
    const double n = double(sim.state().size());
    const double wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    std::optional<double> energy_drift;
    if (conserves_energy(scene) && energy_start > 0.0)
        energy_drift = (energy_end - energy_start) / energy_start;

    JsonObject summary;
    summary.add("scene", scene.name)
        .add("description", scene.description)
        .add("complete", true)
        .add("particles", static_cast<long long>(sim.state().size()))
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
