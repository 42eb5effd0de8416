// particlebox: the command line (design.md, "The command line").
#include "commands.hpp"

#include "core/scene.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>

namespace {

bool display_available() {
    const char* x = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    return (x && *x) || (wayland && *wayland);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"particlebox: particles colliding in a fluid-filled box"};
    app.require_subcommand(0, 1);

    pb::RunOptions run;
    std::string seed, tmax;
    auto* run_cmd = app.add_subcommand("run", "a headless run of a scene");
    run_cmd->add_option("scene", run.scene, "a .toml scene file or a built-in scene name")->required();
    run_cmd->add_option("--out", run.out_dir, "output directory (default out/<scene name>)");
    run_cmd->add_option("--set", run.overrides, "override a scene key: --set collision.restitution=0.9")
        ->take_all()
        ->allow_extra_args(false);
    run_cmd->add_option("--seed", seed, "random seed (particles.seed)");
    run_cmd->add_option("--tmax", tmax, "simulated seconds (run.t_max)");
    run_cmd->add_flag("--quiet,-q", run.quiet, "print nothing on success");

    auto* scenes_cmd = app.add_subcommand("scenes", "list the built-in scenes");

    pb::BenchOptions bench;
    auto* bench_cmd = app.add_subcommand("bench", "particle-steps per second on the benchmark scenes");
    bench_cmd->add_option("--sizes", bench.sizes, "gas sizes N (area fraction 0.1)")->delimiter(',');
    bench_cmd->add_option("--pile", bench.pile_size, "particles in the settling pile (0: skip)");
    bench_cmd->add_option("--repeats", bench.repeats, "repeats per case (the median is reported)")
        ->check(CLI::Range(1, 1000));
    bench_cmd->add_option("--seconds", bench.seconds, "wall time per repeat")->check(CLI::Range(0.01, 600.0));
    bench_cmd->add_option("--csv", bench.csv_path, "also write the table as CSV");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // CLI11's own codes are 100-127; the contract says 2 for bad usage
        app.exit(e);
        return 2;
    }

    try {
        if (*run_cmd) {
            if (!seed.empty()) run.overrides.push_back("particles.seed=" + seed);
            if (!tmax.empty()) run.overrides.push_back("run.t_max=" + tmax);
            return pb::run_command(run);
        }
        if (*scenes_cmd) return pb::scenes_command();
        if (*bench_cmd) return pb::bench_command(bench);
    } catch (const pb::SceneError& e) {
        std::fprintf(stderr, "particlebox: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "particlebox: error: %s\n", e.what());
        return 1;
    }

    // no subcommand: the window when there is a display (not built yet), else help
    std::fputs(app.help().c_str(), stdout);
    if (!display_available())
        std::fputs("\nno display: use 'particlebox run SCENE' for a headless run\n", stderr);
    return 2;
}
