// particlebox plot DIR: the figures of a finished run, drawn again from its
// files with other figure options (log axes, colours) by the same code the run
// draws them with (Exporter, export.cpp): ubar.png and energy.png from
// timeseries.csv and summary.json, and with --frames final_frame.png from
// final_state.csv and, when the run kept a --vtk series, every state of it
// again as frames/frame_NNNNN.png (the only states a run directory keeps).
#include "commands.hpp"
#include "export.hpp"
#include "vtk_writer.hpp"

#include "studies/json_reader.hpp"
#include "studies/output_files.hpp"

#include "core/init.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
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

// A state of the --vtk series (vtk_writer.hpp) at time t. Files written
// before the mass array was added: the mass from the population's density.
State state_of_vtp(const VtpParticles& p, const Scene& scene, double t) {
    State s;
    for (std::size_t i = 0; i < p.x.size(); ++i) {
        const auto group = static_cast<std::int32_t>(p.group.empty() ? 0.0 : p.group[i]);
        const int population = std::clamp<int>(group, 0, scene.population_count() - 1);
        const double density = scene.population(population).density;
        const double mass = p.mass.empty() ? particle_mass(scene, p.radius[i], density) : p.mass[i];
        s.add({p.x[i], p.y[i]}, {p.vx[i], p.vy[i]}, p.radius[i], mass, scene.inertia_factor(), p.angle[i], p.omega[i],
              group);
        s.id.back() = static_cast<std::int32_t>(p.id[i]);
        s.next_id = std::max(s.next_id, s.id.back() + 1);
    }
    s.time = s.angle_time = t;
    return s;
}

// Every state of the run's --vtk series drawn again into frames/ (the old
// frames are replaced); the number of frames drawn, 0 without a series.
long frames_of_vtk_series(const fs::path& dir, const Scene& scene, Exporter& exporter) {
    const fs::path pvd = dir / "vtk" / "particles.pvd";
    const auto text = read_text_file(pvd.string());
    if (!text) return 0;
    const auto entries = read_pvd_particles(*text, pvd.string());
    std::error_code ec;
    fs::create_directories(dir / "frames", ec);
    for (const auto& file : fs::directory_iterator(dir / "frames", ec))
        if (file.path().filename().string().rfind("frame_", 0) == 0) fs::remove(file.path(), ec);
    long k = 0;
    for (const auto& [t, name] : entries) {
        const fs::path vtp = dir / "vtk" / name;
        const auto vtp_text = read_text_file(vtp.string());
        if (!vtp_text) throw SceneError("plot " + dir.string() + ": " + pvd.string() + " lists " + name + ", which is missing");
        Simulation sim(scene, state_of_vtp(read_vtp_particles(*vtp_text, vtp.string()), scene, t));
        char file[32];
        std::snprintf(file, sizeof file, "frame_%05ld.png", k++);
        exporter.frame_of_state(sim, dir / "frames" / file);
    }
    return k;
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
    long series_frames = 0;
    if (options.frames) {
        // the --vtk series first: the colour scale follows the run as it did
        series_frames = frames_of_vtk_series(dir, scene, exporter);
        const State state = read_final_state(read_run_file(dir, "final_state.csv", "the state a run ends with"),
                                             (dir / "final_state.csv").string(), scene, series.t.back());
        Simulation sim(scene, state);
        exporter.frame_of_state(sim, dir / "final_frame.png");
    }
    if (!options.quiet) {
        for (const auto& line : exporter.written()) std::printf("%s\n", line.c_str());
        if (options.frames) {
            std::printf("frame: %s (the final state, t = %.6g s)\n", (dir / "final_frame.png").string().c_str(),
                        series.t.back());
            if (series_frames > 0)
                std::printf("frames: %s/frame_00000.png .. frame_%05ld.png (%ld, the states of the run's vtk series)\n",
                            (dir / "frames").string().c_str(), series_frames - 1, series_frames);
            else
                std::printf("frames: only the final state (the run kept no vtk series: run it with --vtk to draw "
                            "every frame again)\n");
        }
    }
    return 0;
}

}  // namespace pb
