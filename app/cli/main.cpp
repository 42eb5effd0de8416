// particlebox: the command line (README, "Command line").
#include "commands.hpp"
#include "app/gui/gui.hpp"

#include "core/format.hpp"
#include "core/scene.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <unistd.h>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef PARTICLEBOX_HAVE_GUI
namespace pb {
bool display_available() {
    const char* x = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    return (x && *x) || (wayland && *wayland);
}
}  // namespace pb
#endif

namespace {

// Runs a command and maps what it throws to the exit codes of the contract:
// bad input (SceneError) 2, anything else that fails while running 1.
template <class Command>
int exit_code_of(Command&& command) {
    try {
        return command();
    } catch (const pb::SceneError& e) {
        std::fprintf(stderr, "particlebox: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "particlebox: error: %s\n", e.what());
        return 1;
    }
}

// The closest of the candidates to `word`, if it is close (a typo), else "".
std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
    for (const auto& c : candidates) {
        const std::size_t d = pb::edit_distance(word, c);
        if (d < best_distance) {
            best_distance = d;
            best = c;
        }
    }
    return best;
}

// A parse error as the one line of the contract: what was wrong, a
// suggestion when the word looks like a typo, and where the help is.
std::string usage_error(const CLI::App& app, const CLI::ParseError& e, const char* first_argument) {
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : app.get_subcommands()) sub = s;
    const std::string help = sub ? "particlebox " + sub->get_name() + " --help" : "particlebox --help";
    std::string what = e.what();
    for (char& c : what)
        if (c == '\n') c = ' ';
    // CLI11 names the words it could not place, the unknown one last
    const std::string unexpected = "The following argument was not expected: ";
    const std::string unexpected_many = "The following arguments were not expected: ";
    const bool one = what.rfind(unexpected, 0) == 0, many = what.rfind(unexpected_many, 0) == 0;
    if (one || many) {
        std::string word = what.substr((one ? unexpected : unexpected_many).size());
        while (!word.empty() && word.back() == ' ') word.pop_back();
        if (many) {
            // the culprit: without a command, the first word that is not an
            // option (an unknown command); in a command, its first unknown option
            std::vector<std::string> list;
            std::istringstream words(word);
            for (std::string w; words >> w;) list.push_back(w);
            word = list.front();
            for (const auto& w : list)
                if ((w[0] == '-') == (sub != nullptr)) {
                    word = w;
                    break;
                }
            // (CLI11 lists them out of order: an unknown command is the first argument)
            if (!sub && first_argument && first_argument[0] != '-') word = first_argument;
        }
        std::vector<std::string> candidates;
        std::string message;
        if (!word.empty() && word[0] == '-') {
            for (const CLI::Option* opt : (sub ? sub : &app)->get_options()) {
                for (const auto& n : opt->get_lnames()) candidates.push_back("--" + n);
                for (const auto& n : opt->get_snames()) candidates.push_back("-" + n);
            }
            message = "unknown option " + word + (sub ? " for " + sub->get_name() : std::string());
        } else if (!sub) {
            std::string names;
            for (const CLI::App* s : app.get_subcommands({})) {
                candidates.push_back(s->get_name());
                names += (names.empty() ? "" : " | ") + s->get_name();
            }
            message = "unknown command " + word + ": accepted " + names;
        } else {
            message = "unexpected argument " + word + " for " + sub->get_name();
        }
        const std::string guess = nearest(word, candidates);
        return message + (guess.empty() ? "" : " (did you mean " + guess + "?)") + "; see " + help;
    }
    return what + "; see " + help;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"particlebox: particles colliding in a fluid-filled box", "particlebox"};
    app.require_subcommand(0, 1);
    app.set_version_flag("--version", std::string("particlebox ") + PARTICLEBOX_VERSION);

    pb::RunOptions run;
    std::string seed, tmax;
    auto* run_cmd = app.add_subcommand("run", "a headless run of a scene");
    run_cmd->add_option("scene", run.scene, "a .toml scene file or a built-in scene name");
    run_cmd->add_option("--out", run.out_dir, "output directory (default out/<scene name>)");
    run_cmd->add_option("--set", run.overrides, "override a scene key: --set collision.restitution=0.9")
        ->take_all()
        ->allow_extra_args(false);
    run_cmd->add_option("--seed", seed, "random seed (particles.seed)");
    run_cmd->add_option("--tmax", tmax, "simulated seconds (run.t_max)");
    run_cmd->add_flag("--quiet,-q", run.quiet, "print nothing on success");
    run_cmd->add_flag("--force", run.force, "write into a non-empty --out directory");
    run_cmd->add_option("--checkpoint-every", run.checkpoint_every,
                        "write checkpoint.txt every DT of simulated time (also written on SIGINT/SIGTERM)")
        ->check(CLI::PositiveNumber);
    run_cmd->add_option("--resume", run.resume_dir,
                        "continue the run saved in DIR (its scene.toml and checkpoint.txt); with --tmax T go on to T, "
                        "a finished run too (from its final_checkpoint.txt); --plot and --frames go on, --video and "
                        "--vtk are refused");
    run_cmd->add_option("--threads", run.threads, "threads for the particle loops (default: chosen as it runs, all cores unless one is busy)")
        ->check(CLI::Range(1, 1024));
    auto& ex = run.exports;
    run_cmd->add_flag("--frames", ex.frames, "write frames/frame_00000.png ... (off-screen rendering)");
    run_cmd->add_option("--frame-every", ex.frame_every,
                        "cadence of PNG frames and .vtp files: K (steps) or T with a decimal point or 's' "
                        "(simulated seconds); default 1/30 s; rounded to a whole number of run.output_interval "
                        "(the video follows --fps and --speed instead)");
    run_cmd->add_option("--size", ex.size, "frame size WxH (default 1280x720; 16..8192)");
    run_cmd->add_flag("--plot", ex.plot, "write ubar.png and energy.png (1200x800)");
    run_cmd->add_flag("--video", ex.video, "write video.mp4 through ffmpeg (needs ffmpeg on PATH)");
    run_cmd->add_option("--video-file", ex.video_file,
                        "video path (default video.mp4; relative to --out unless absolute); implies --video");
    run_cmd->add_option("--fps", ex.fps, "video frames per second (default 30)");
    run_cmd->add_option("--speed", ex.speed, "video playback speed: simulated seconds per video second (default 1: real time)");
    run_cmd->add_option("--overlay", ex.overlay, "frame info panel: auto (beside the box if room, else above) | side | top | bottom | off");
    run_cmd->add_option("--color", ex.color, "particle colour on frames and video: speed (default) | spin | flat | group (a scene's [[group]] populations, with a legend)");
    run_cmd->add_option("--color-range", ex.color_range, "colour scale: auto (follows the run) | MIN:MAX (m/s or rad/s)");
    run_cmd->add_option("--plot-log", ex.plot_log, "log axes in ubar.png, energy.png: auto (log-log for Haff-type cooling) | none | x | y | xy");
    run_cmd->add_flag("--vtk", ex.vtk, "write vtk/particles_00000.vtp ... and vtk/particles.pvd (ParaView)");
    std::string trajectories, trajectory_every;
    run_cmd->add_option("--trajectories", trajectories,
                        "particle ids, e.g. 0,5,17: trajectories.csv (t,id,x,y,vx,vy,omega) while they are in the box "
                        "(measure.trajectories)");
    run_cmd->add_option("--trajectory-every", trajectory_every,
                        "simulated seconds between trajectories.csv rows, e.g. 0.01 (measure.trajectory_interval; "
                        "default run.output_interval)");

    std::string scene_name;
    auto* scenes_cmd = app.add_subcommand("scenes", "list the built-in scenes; with a NAME, print its TOML (a template)");
    scenes_cmd->add_option("name", scene_name, "a built-in scene: its TOML goes to stdout");
    std::string help_on;
    auto* help_cmd = app.add_subcommand("help", "this help, or a command's: particlebox help run");
    help_cmd->add_option("command", help_on, "run | plot | scenes | sweep | gui | bench | tradeoff");

    pb::SweepOptions sweep;  // app/cli/sweep_command.cpp, README.md "Sweeps"
    auto* sweep_cmd = app.add_subcommand("sweep", "many headless runs: a grid of --vary values x K seeds, in parallel");
    sweep_cmd->add_option("scene", sweep.scene, "a .toml scene file or a built-in scene name");
    sweep_cmd->add_option("--vary", sweep.vary,
                          "KEY=V1,V2,... or KEY=START:STOP:STEP (STOP included); K1+K2=V1,V2 sets linked keys to each "
                          "value; commas inside brackets belong to a value: 'forces.gravity=[0,0],[0,-9.81]'; "
                          "repeatable (the grid is the product)")
        ->take_all()
        ->allow_extra_args(false);
    sweep_cmd->add_option("--seeds", sweep.seeds, "seeds 1..K per combination (particles.seed; default 1)")
        ->check(CLI::Range(1, 1000000));
    sweep_cmd->add_option("--jobs,-j", sweep.jobs, "runs at a time (default: all cores)")->check(CLI::Range(1, 4096));
    sweep_cmd->add_option("--out", sweep.out_dir, "sweep directory (default out/sweep-<scene name>)");
    sweep_cmd->add_option("--set", sweep.overrides, "override a scene key for every run")
        ->take_all()
        ->allow_extra_args(false);
    sweep_cmd->add_option("--tmax", sweep.tmax, "simulated seconds per run (run.t_max)");
    sweep_cmd->add_flag("--resume", sweep.resume, "continue the sweep in --out: runs with a summary.json are kept");
    sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "print nothing on stdout");
    sweep_cmd->add_option("--emit-jobs", sweep.emit_jobs,
                          "write one 'particlebox run ...' command per run to FILE (and --out/sweep.json) instead of running");
    sweep_cmd->add_option("--collect", sweep.collect, "build the tables and figures of the sweep in DIR from its run directories");

    pb::PlotOptions plot;  // app/cli/plot_command.cpp
    auto* plot_cmd = app.add_subcommand("plot", "the figures of a finished run from its directory: ubar.png, energy.png");
    plot_cmd->add_option("dir", plot.dir, "a run directory (the --out of particlebox run)")->required();
    plot_cmd->add_flag("--frames", plot.frames,
                       "also final_frame.png (final_state.csv) and, when the run kept a --vtk series, frames/ "
                       "again: every state of it");
    plot_cmd->add_option("--plot-log", plot.exports.plot_log, "log axes: auto (log-log for Haff-type cooling) | none | x | y | xy")
        ->capture_default_str();
    plot_cmd->add_option("--size", plot.exports.size, "frame size WxH (default 1280x720)");
    plot_cmd->add_option("--overlay", plot.exports.overlay, "frame info panel: auto | side | top | bottom | off")
        ->capture_default_str();
    plot_cmd->add_option("--color", plot.exports.color, "particle colour of the frame: speed | spin | flat | group")
        ->capture_default_str();
    plot_cmd->add_option("--color-range", plot.exports.color_range, "colour scale of the frame: auto | MIN:MAX")
        ->capture_default_str();
    plot_cmd->add_flag("--quiet,-q", plot.quiet, "print nothing on success");

    pb::GuiOptions gui;
    std::string gui_seed;
    std::vector<std::string> gui_shot, gui_count;
    auto* gui_cmd = app.add_subcommand("gui", "the interactive window (SDL2 + Dear ImGui)");
    gui_cmd->add_option("scene", gui.scene, "a .toml scene file or a built-in scene name (default: the last one, else friction)");
    gui_cmd->add_option("--set", gui.overrides, "override a scene key: --set collision.restitution=0.9")
        ->take_all()
        ->allow_extra_args(false);
    gui_cmd->add_option("--seed", gui_seed, "random seed (particles.seed)");
    gui_cmd->add_option("--size", gui.size, "window size WxH (default: the last one, else 1280x800)");
    gui_cmd->add_option("--speed", gui.speed, "simulated seconds per real second (0: as fast as possible)")
        ->check(CLI::Range(0.0, 1e6));
    gui_cmd->add_option("--max-fps", gui.max_fps, "frame-rate cap on top of vsync (0: none; default 120)")
        ->check(CLI::Range(0.0, 10000.0));
    gui_cmd->add_flag("--paused", gui.start_paused, "start paused");
    gui_cmd->add_flag("--no-config", gui.no_config, "neither read nor write the remembered window settings");
    gui_cmd->add_option("--log-events", gui.log_events, "testing: one JSON line per applied change, pause, step, reset ...");
    gui_cmd->add_option("--exit-after-frames", gui.exit_after_frames, "testing: quit after N frames")
        ->check(CLI::NonNegativeNumber);
    gui_cmd->add_option("--screenshot-after", gui_shot, "testing: FRAME FILE, write the window to a PNG after that frame")
        ->expected(2);
    gui_cmd->add_option("--set-count-after", gui_count, "testing: FRAME N, set the particle count as the N slider does")
        ->expected(2);
    gui_cmd->add_option("--dump-state", gui.dump_state, "testing: write the final state (final_state.csv columns) on exit");
    gui_cmd->add_option("--panel-layout", gui.panel_layout, "default | test (fixed 1280x800 layout, nothing remembered)");

    pb::BenchOptions bench;
    auto* bench_cmd = app.add_subcommand("bench", "particle-steps per second on the benchmark scenes");
    bench_cmd
        ->add_option("--sizes", bench.sizes,
                     "gas sizes N (area fraction 0.1), each >= 1; every gas is timed over its first 0.2 s of "
                     "simulated time, taken again as often as the repeat's time asks")
        ->delimiter(',')
        ->check(CLI::Range(1L, 100000000L))
        ->capture_default_str();
    bench_cmd->add_option("--fast-sizes", bench.fast_sizes,
                          "sizes N of the gas a user runs: dt = 1e-3 s, speeds to 1 m/s (area fraction 0.1)")
        ->delimiter(',')
        ->check(CLI::Range(1L, 100000000L))
        ->capture_default_str();
    bench_cmd->add_option("--pile", bench.pile_size, "particles in the settling pile (0: skip)")
        ->check(CLI::Range(0L, 100000000L))
        ->capture_default_str();
    bench_cmd->add_option("--pile-settled", bench.settled_pile_size,
                          "particles in the settled pile, timed from one fixed settled state (0: skip)")
        ->check(CLI::Range(0L, 100000000L));
    bench_cmd->add_flag("--silo", bench.silo, "the silo discharging in steady state (2000 grains)");
    bench_cmd->add_option("--silo-size", bench.silo_size,
                          "grains of a silo widened to hold them, at least the scene's 2000 (same fill height and "
                          "orifice; 0: skip)")
        ->check(CLI::Range(0L, 100000000L) &
                CLI::Validator([](std::string& v) {
                    char* end = nullptr;
                    const long n = std::strtol(v.c_str(), &end, 10);
                    return end != v.c_str() && *end == '\0' && (n == 0 || n >= 2000) ? std::string()
                                                                                      : std::string("at least 2000, or 0");
                }, "", "silo size"));
    bench_cmd->add_option("--vibrated", bench.vibrated_size, "grains in the vibrated bed, Gamma = 3 (0: skip)")
        ->check(CLI::Range(0L, 100000000L));
    bench_cmd->add_option("--event-driven", bench.event_driven_size,
                          "particles of the elastic gas stepped event-driven; impacts/s (0: skip)")
        ->check(CLI::Range(0L, 100000000L));
    bench_cmd->add_option("--clock", bench.clock,
                          "wall: rates per wall-clock second; cpu: per second of the process's CPU time "
                          "(one thread's cost on a busy machine)")
        ->check(CLI::IsMember({"wall", "cpu"}))
        ->capture_default_str();
    bench_cmd->add_flag("--contention", bench.contention,
                        "run each case again while a competing process keeps one core busy");
    bench_cmd->add_option("--flow", bench.flow_size,
                          "particles in the fluid pair: taylor-green cells against the same scene in still water (0: skip)")
        ->check(CLI::Range(0L, 100000000L))
        ->capture_default_str();
    bench_cmd->add_option("--measure", bench.measure_size,
                          "the gas of N particles sampled every output interval with [measure] pressure, temperature and "
                          "32 x 32 fields off, then on (0: skip)")
        ->check(CLI::Range(0L, 100000000L))
        ->capture_default_str();
    bench_cmd->add_option("--repeats", bench.repeats, "repeats per case (the median is reported)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    bench_cmd->add_option("--seconds", bench.seconds, "wall time per repeat")
        ->check(CLI::Range(0.01, 600.0))
        ->capture_default_str();
    bench_cmd->add_option("--csv", bench.csv_path, "also write the table as CSV (its directory must exist)");
    bench_cmd->add_option("--threads", bench.threads, "thread counts to run each case with (0: the default policy)")
        ->delimiter(',')
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();

    pb::TradeoffOptions trade;
    std::string trade_tmax;
    auto* trade_cmd = app.add_subcommand("tradeoff", "accuracy against cost over dt, integrators and contact passes");
    trade_cmd->add_option("scene", trade.scene, "a .toml scene file or a built-in scene name")->required();
    trade_cmd->add_option("--set", trade.overrides, "override a scene key: --set collision.restitution=0.9")
        ->take_all()
        ->allow_extra_args(false);
    trade_cmd->add_option("--seeds", trade.seeds, "seeds per setting (default 4)")->check(CLI::Range(1, 1000));
    trade_cmd->add_option("--tmax", trade_tmax, "simulated seconds (run.t_max)");
    trade_cmd->add_option("--dt", trade.dts, "dt ladder, e.g. 1e-3,2.5e-4 (default 4e-3 down by 4x within --budget)")
        ->delimiter(',');
    trade_cmd->add_option("--methods", trade.methods, "integrators (default euler,symplectic-euler,velocity-verlet)")
        ->delimiter(',');
    trade_cmd->add_option("--iterations", trade.iterations, "collision.iterations values (default 1,10)")
        ->delimiter(',');
    trade_cmd->add_option("--out", trade.out_dir, "output directory (default out/tradeoff-<scene name>)");
    trade_cmd->add_flag("--force", trade.force, "write into a non-empty --out directory");
    trade_cmd->add_option("--jobs", trade.jobs, "runs in parallel (default: all cores)")->check(CLI::Range(1, 1024));
    trade_cmd->add_option("--budget", trade.budget, "wall seconds the default dt ladder aims at (default 40)")
        ->check(CLI::Range(0.0, 1e6));
    trade_cmd->add_option("--reference", trade.reference, "auto | event-driven | finest (default auto)");
    trade_cmd->add_option("--reference-seeds", trade.reference_seeds, "seeds of an event-driven reference (default 4 x --seeds)")
        ->check(CLI::Range(1, 100000));

    // (after a parse, app.help() is the selected command's)
    const std::string main_help = app.help();
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::Success& e) {  // --version
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // CLI11's own codes are 100-127; the contract says 2 for bad usage, in one line
        std::fprintf(stderr, "particlebox: %s\n", usage_error(app, e, argc > 1 ? argv[1] : nullptr).c_str());
        return 2;
    }
    if (*help_cmd) {
        if (help_on.empty()) {
            std::fputs(main_help.c_str(), stdout);
            return 0;
        }
        for (const CLI::App* sub : app.get_subcommands({}))
            if (sub->get_name() == help_on && sub != help_cmd) {
                std::fputs(sub->help().c_str(), stdout);
                return 0;
            }
        std::fprintf(stderr, "particlebox: help %s: no such command: accepted run | plot | scenes | sweep | gui | bench | "
                     "tradeoff\n", help_on.c_str());
        return 2;
    }

    const int code = exit_code_of([&]() -> int {
        if (*run_cmd) {
            if (!run.scene.empty() && !run.resume_dir.empty())
                throw pb::SceneError("run " + run.scene + " --resume " + run.resume_dir + ": --resume takes its scene "
                                     "from DIR/scene.toml: give SCENE or --resume DIR, not both");
            if (run.scene.empty() && run.resume_dir.empty())
                throw pb::SceneError("run: a scene is required: SCENE (a .toml file or a built-in name), or --resume DIR");
            if (!run.resume_dir.empty() && !run.out_dir.empty())
                throw pb::SceneError("run: --resume DIR writes into DIR; --out is not accepted with it");
            if (!seed.empty()) run.overrides.push_back("particles.seed=" + seed);
            if (!tmax.empty() && !run.resume_dir.empty()) run.resume_tmax = tmax;  // extends the saved run
            else if (!tmax.empty()) run.overrides.push_back("run.t_max=" + tmax);
            if (!trajectories.empty()) run.overrides.push_back("measure.trajectories=[" + trajectories + "]");
            if (!trajectory_every.empty()) {
                std::string t = trajectory_every;
                if (t.size() > 1 && t.back() == 's') t.pop_back();  // 0.01s as --frame-every takes it
                run.overrides.push_back("measure.trajectory_interval=" + t);
            }
            if (!run.exports.frame_every.empty() && !run.exports.frames && !run.exports.vtk)
                throw pb::SceneError("run: --frame-every " + run.exports.frame_every +
                                     " sets the cadence of --frames and --vtk; add one of them (the video follows "
                                     "--fps and --speed)");
            if (!run.exports.video_file.empty()) run.exports.video = true;
            return pb::run_command(run);
        }
        if (*scenes_cmd) return pb::scenes_command(scene_name);
        if (*plot_cmd) return pb::plot_command(plot);
        if (*sweep_cmd) return pb::sweep_command(sweep);
        if (*gui_cmd) {
            if (!gui_seed.empty()) gui.overrides.push_back("particles.seed=" + gui_seed);
            auto frame_and = [](const std::vector<std::string>& v, const char* what, long& frame) {
                try {
                    std::size_t used = 0;
                    frame = std::stol(v.at(0), &used);
                    if (used != v[0].size() || frame < 0) throw std::invalid_argument(v[0]);
                } catch (const std::exception&) {
                    throw pb::SceneError(std::string(what) + ": FRAME must be a whole number >= 0, got '" + v.at(0) + "'");
                }
                return v.at(1);
            };
            if (!gui_shot.empty()) gui.screenshot_file = frame_and(gui_shot, "--screenshot-after", gui.screenshot_frame);
            if (!gui_count.empty()) {
                const std::string n = frame_and(gui_count, "--set-count-after", gui.set_count_frame);
                try {
                    std::size_t used = 0;
                    gui.set_count_value = std::stol(n, &used);
                    if (used != n.size() || gui.set_count_value < 1) throw std::invalid_argument(n);
                } catch (const std::exception&) {
                    throw pb::SceneError("--set-count-after: N must be a whole number >= 1, got '" + n + "'");
                }
            }
#ifdef PARTICLEBOX_HAVE_GUI
            return pb::gui_command(gui);
#else
            std::fputs("particlebox gui: this build has no window (SDL2 was not found); "
                       "render frames off-screen with 'particlebox run --frames SCENE'\n", stderr);
            return 2;
#endif
        }
        if (*bench_cmd) {
            if (!bench.csv_path.empty()) {
                // before minutes of timing, not after
                namespace fs = std::filesystem;
                const fs::path parent = fs::absolute(fs::path(bench.csv_path)).parent_path();
                std::error_code ec;
                if (!fs::is_directory(parent, ec))
                    throw pb::SceneError("bench --csv " + bench.csv_path + ": the directory " + parent.string() +
                                         " does not exist: accepted a file in an existing directory");
                if (::access(parent.c_str(), W_OK) != 0)
                    throw pb::SceneError("bench --csv " + bench.csv_path + ": the directory " + parent.string() +
                                         " is not writable");
            }
            return pb::bench_command(bench);
        }
        if (*trade_cmd) {
            if (!trade_tmax.empty()) trade.overrides.push_back("run.t_max=" + trade_tmax);
            return pb::tradeoff_command(trade);
        }
        return -1;  // no subcommand
    });
    if (code >= 0) return code;

    // no subcommand: the window when there is a display, else help
#ifdef PARTICLEBOX_HAVE_GUI
    if (pb::display_available()) {
        return exit_code_of([] { return pb::gui_command(pb::GuiOptions{}); });
    }
#endif
    std::fputs(app.help().c_str(), stdout);
    if (!pb::display_available())
        std::fputs("\nno display: use 'particlebox run SCENE' for a headless run\n", stderr);
    return 2;
}
