// particlebox run: a headless run writing timeseries.csv, final_state.csv and
// summary.json (README, "Command line") through the studies library's
// run-directory writer; here: the options, the exports and the messages.
#include "commands.hpp"
#include "export.hpp"
#include "measure_figures.hpp"
#include "signals.hpp"

#include "studies/output_files.hpp"
#include "studies/run_directory.hpp"

#include "core/parallel.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
    RunSeries earlier;    // a resumed run's rows before the checkpoint (its plots)
    long frames_so_far = 0;
    if (resuming) {
        if (options.exports.video)
            throw SceneError("--resume --video: an MP4 cannot be continued; use --frames (numbered on from the "
                             "frames there) and join them with ffmpeg, or run the scene again with --video");
        if (options.exports.vtk)
            throw SceneError("--resume --vtk: the .vtp series and particles.pvd are not continued; run the scene "
                             "again with --vtk, or use --frames");
        if (!options.overrides.empty())
            throw SceneError("--resume: the scene is the one saved in " + options.resume_dir +
                             "/scene.toml; --set and --seed are not accepted (--tmax T extends the run to T)");
        std::optional<double> t_max;
        if (!options.resume_tmax.empty()) {
            char* end = nullptr;
            const double t = std::strtod(options.resume_tmax.c_str(), &end);
            if (options.resume_tmax.empty() || *end || !std::isfinite(t) || t <= 0)
                throw SceneError("--tmax " + options.resume_tmax + ": accepted a time in seconds > 0, e.g. 100");
            t_max = t;
        }
        out = options.resume_dir;
        saved = studies::load_saved_run(out, t_max);
        scene = saved->scene;
        if (const std::string warning = studies::resume_warning(*saved); !warning.empty())
            std::fprintf(stderr, "particlebox: warning: --resume %s: %s\n", options.resume_dir.c_str(), warning.c_str());
        if (options.exports.plot) {
            // the plots are of the whole run: the rows up to the checkpoint come from the file
            const fs::path ts = fs::exists(out / "timeseries.csv") ? out / "timeseries.csv" : out / "timeseries.csv.tmp";
            const auto text = read_text_file(ts.string());
            if (!text) throw SceneError(ts.string() + ": cannot read it");
            earlier = read_timeseries(text->substr(0, std::size_t(saved->checkpoint.timeseries_bytes)), ts.string());
        }
        std::error_code ec;
        if (options.exports.frames && fs::is_directory(out / "frames", ec))
            for (const auto& e : fs::directory_iterator(out / "frames", ec))
                frames_so_far += e.path().filename().string().rfind("frame_", 0) == 0;
        if (!options.exports.plot) {
            // the PNG cadence counts rows from t = 0
            const auto text = read_text_file((out / "timeseries.csv").string());
            if (text) earlier.t.resize(std::size_t(std::max<long>(0, std::count(text->begin(), text->begin() +
                                                   std::min<std::size_t>(text->size(), saved->checkpoint.timeseries_bytes), '\n') - 1)));
        }
    } else {
        scene = load_scene(options.scene, options.overrides);
        out = options.out_dir.empty() ? studies::default_run_dir(scene) : fs::path(options.out_dir);
        studies::check_run_dir_free(out, options.force);
    }
    std::unique_ptr<Exporter> exporter;  // validates --size, --frame-every, ffmpeg before anything is written
    if (options.exports.any()) exporter = std::make_unique<Exporter>(options.exports, scene, out);
    if (exporter && resuming) exporter->resume_after(earlier, frames_so_far);
    if (exporter && !exporter->cadence_warning().empty())
        std::fprintf(stderr, "particlebox: warning: %s\n", exporter->cadence_warning().c_str());

    studies::Cancellation cancel;
    studies::RunDirectoryOptions run;
    run.threads = options.threads > 0 ? options.threads : kAutoThreads;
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
        else if (result.u_reference > 0.0)
            std::printf("tau not reached: Ubar stayed above %.2g until t = %.6g s\n", scene.run.tau_threshold,
                        result.t_end);
        else
            std::printf("tau undefined: the scene starts at rest (U(0) = 0; run.ubar_reference = \"peak\" measures Ubar from the peak speed)\n");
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
