// particlebox run: a headless run writing timeseries.csv, final_state.csv and
// summary.json (README, "Command line") through the studies library's
// run-directory writer; here: the options, the exports and the messages.
#include "commands.hpp"
#include "export.hpp"
#include "measure_figures.hpp"
#include "signals.hpp"

#include "studies/run_directory.hpp"

#include "core/parallel.hpp"
#include "core/scene_file.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace pb {

namespace fs = std::filesystem;

int run_command(const RunOptions& options) {
    const bool resuming = !options.resume_dir.empty();

    // everything that can be wrong with the input is found before anything is written
    std::optional<studies::SavedRun> saved;
    Scene scene;
    fs::path out;
    if (resuming) {
        if (options.exports.any())
            throw SceneError("--resume: --frames, --plot, --video and --vtk cannot be resumed; run again without them");
        if (!options.overrides.empty())
            throw SceneError("--resume: the scene is the one saved in " + options.resume_dir +
                             "/scene.toml; --set, --seed and --tmax are not accepted");
        out = options.resume_dir;
        saved = studies::load_saved_run(out);
        scene = saved->scene;
    } else {
        scene = load_scene(options.scene, options.overrides);
        out = options.out_dir.empty() ? studies::default_run_dir(scene) : fs::path(options.out_dir);
        studies::check_run_dir_free(out, options.force);
    }
    std::unique_ptr<Exporter> exporter;  // validates --size, --frame-every, ffmpeg before anything is written
    if (options.exports.any()) exporter = std::make_unique<Exporter>(options.exports, scene, out);

    studies::Cancellation cancel;
    studies::RunDirectoryOptions run;
    run.threads = options.threads > 0 ? options.threads : hardware_threads();
    run.checkpoint_every = options.checkpoint_every;
    run.cancel = &cancel;
    if (exporter) {
        run.on_start = [&](const Simulation& sim) { exporter->start(sim); };
        run.on_sample = [&](const Simulation& sim, const Sample& s) { exporter->on_sample(sim, s); };
        run.on_complete = [&](const Simulation& sim, const RunResult& r) { exporter->finish(sim, r); };
    }
    // SIGINT / SIGTERM: the run finishes its step, checkpoints and stops
    const CancelOnSignal signals(cancel);
    const studies::RunDirectoryResult done = saved ? studies::resume_run_directory(std::move(*saved), out, run)
                                                   : studies::write_run_directory(scene, out, run);
    const RunResult& result = done.result;
    const Counters& counters = done.counters;
    const double n = double(done.particles);
    const double wall_seconds = done.wall_seconds;

    if (!result.failure.empty()) {
        std::fprintf(stderr, "particlebox: run failed: %s; outputs up to the previous interval are in %s/\n",
                     result.failure.c_str(), out.string().c_str());
        return 1;
    }
    if (result.interrupted) {
        std::fprintf(stderr, "particlebox: interrupted at t = %.6g s; continue with: particlebox run --resume %s\n",
                     result.t_end, out.string().c_str());
        return exit_code_for_signal(cancel.reason());
    }
    if (counters.fast_steps > 0)
        std::fprintf(stderr,
                     "particlebox: warning: in %lld steps a particle moved more than the smallest radius "
                     "(collisions may be missed); use a smaller integrator.dt\n",
                     static_cast<long long>(counters.fast_steps));
    // [measure]'s figures, from the files just written
    const std::vector<std::string> measure_figures =
        options.exports.plot ? write_measure_figures(scene, out) : std::vector<std::string>();
    if (!options.quiet) {
        if (result.tau)
            std::printf("tau = %.6g s (Ubar first reached %.2g)\n", *result.tau, scene.run.tau_threshold);
        else if (result.u_initial > 0.0)
            std::printf("tau not reached: Ubar stayed above %.2g until t = %.6g s\n", scene.run.tau_threshold,
                        result.t_end);
        else
            std::printf("tau undefined: the scene starts at rest (U(0) = 0)\n");
        std::printf("%s, %s to t = %.6g s, %.3g s wall, %.3g particle-steps/s\n",
                    count_of(static_cast<long long>(done.particles), "particle").c_str(),
                    count_of(result.steps, "step").c_str(), result.t_end, wall_seconds,
                    result.stepping_seconds > 0.0 ? n * double(result.steps) / result.stepping_seconds : 0.0);
        std::printf("outputs in %s/ (timeseries.csv, final_state.csv, summary.json, scene.toml)\n",
                    out.string().c_str());
        for (const auto& path : measure_figures) std::printf("plots: %s\n", path.c_str());
        if (exporter) {
            for (const auto& line : exporter->written()) std::printf("%s\n", line.c_str());
            std::printf("export: %.3g s wall\n", exporter->seconds());
        }
    }
    return 0;
}

}  // namespace pb
