// particlebox plot DIR: the figures of a finished run, drawn again from its
// files with other figure options (log axes, colours) by the same code the run
// draws them with (Exporter, export.cpp): ubar.png and energy.png from
// timeseries.csv and summary.json, and with --frames final_frame.png from
// final_state.csv (a run directory keeps no other states, except the .vtp
// series of --vtk).
#include "commands.hpp"
#include "export.hpp"

#include "studies/json_reader.hpp"
#include "studies/output_files.hpp"

#include "core/scene_file.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace pb {

namespace fs = std::filesystem;

namespace {

std::string read_run_file(const fs::path& dir, const char* name, const char* why) {
    const auto text = read_text_file((dir / name).string());
    if (!text)
        throw SceneError("plot " + dir.string() + ": no " + name + " there (" + why +
                         "; give the --out directory of a particlebox run)");
    return *text;
}

// final_state.csv back into a State (its columns: id,x,y,vx,vy,angle,omega,radius,mass[,group]).
State read_final_state(const std::string& text, const std::string& source, const Scene& scene, double t) {
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    if (line.rfind("id,x,y,vx,vy,angle,omega,radius,mass", 0) != 0)
        throw SceneError(source + ": not a particlebox final_state.csv (its header is '" + line + "')");
    State s;
    long row = 1;
    while (std::getline(lines, line)) {
        ++row;
        if (line.empty()) continue;
        double v[10] = {0};
        int k = 0;
        const char* p = line.c_str();
        for (; k < 10 && *p; ++k) {
            char* end = nullptr;
            v[k] = std::strtod(p, &end);
            if (end == p) break;
            p = *end == ',' ? end + 1 : end;
        }
        if (k < 9) throw SceneError(source + ": line " + std::to_string(row) + " has fewer than 9 numbers");
        s.add({v[1], v[2]}, {v[3], v[4]}, v[7], v[8], scene.inertia_factor(), v[5], v[6],
              k > 9 ? static_cast<std::int32_t>(v[9]) : 0);
        s.id.back() = static_cast<std::int32_t>(v[0]);
        s.next_id = std::max(s.next_id, s.id.back() + 1);
    }
    s.time = s.angle_time = t;
    return s;
}

}  // namespace

int plot_command(const PlotOptions& options) {
    const fs::path dir = options.dir;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw SceneError("plot " + dir.string() + ": no such directory");
    const std::string summary_text = read_run_file(dir, "summary.json", "a run writes it last, when it ends");
    const studies::Json summary = studies::parse_json(summary_text, (dir / "summary.json").string());
    const Scene scene = load_scene_file((dir / "scene.toml").string());
    const RunSeries series = read_timeseries(read_run_file(dir, "timeseries.csv", "the run's rows"),
                                             (dir / "timeseries.csv").string());
    if (series.t.empty()) throw SceneError("plot " + dir.string() + ": timeseries.csv has no rows");
    std::optional<double> tau;
    if (const studies::Json* t = summary.find("tau"); t && t->type == studies::Json::Number) tau = t->num;

    ExportOptions figures = options.exports;
    figures.plot = true;
    figures.frames = figures.video = figures.vtk = false;
    Exporter exporter(figures, scene, dir);  // checks the options before anything is drawn
    exporter.plot_finished(series, tau);
    if (options.frames) {
        const State state = read_final_state(read_run_file(dir, "final_state.csv", "the state a run ends with"),
                                             (dir / "final_state.csv").string(), scene, series.t.back());
        Simulation sim(scene, state);
        exporter.frame_of_final_state(sim, dir / "final_frame.png");
    }
    if (!options.quiet) {
        for (const auto& line : exporter.written()) std::printf("%s\n", line.c_str());
        if (options.frames) std::printf("frame: %s (the final state, t = %.6g s)\n",
                                        (dir / "final_frame.png").string().c_str(), series.t.back());
    }
    return 0;
}

}  // namespace pb
