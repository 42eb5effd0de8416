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

// final_state.csv back into columns (its columns: id,x,y,vx,vy,angle,omega,radius,mass[,group]).
VtpParticles read_final_state(const std::string& text, const std::string& source) {
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    if (line.rfind("id,x,y,vx,vy,angle,omega,radius,mass", 0) != 0)
        throw SceneError(source + ": not a particlebox final_state.csv (its header is '" + line + "')");
    VtpParticles p;
    long row = 1;
    while (std::getline(lines, line)) {
        ++row;
        if (line.empty()) continue;
        double v[10] = {0};
        int k = 0;
        const char* c = line.c_str();
        for (; k < 10 && *c; ++k) {
            char* end = nullptr;
            v[k] = std::strtod(c, &end);
            if (end == c) break;
            c = *end == ',' ? end + 1 : end;
        }
        if (k < 9) throw SceneError(source + ": line " + std::to_string(row) + " has fewer than 9 numbers");
        p.id.push_back(v[0]);
        p.x.push_back(v[1]);
        p.y.push_back(v[2]);
        p.vx.push_back(v[3]);
        p.vy.push_back(v[4]);
        p.angle.push_back(v[5]);
        p.omega.push_back(v[6]);
        p.radius.push_back(v[7]);
        p.mass.push_back(v[8]);
        p.group.push_back(k > 9 ? v[9] : 0.0);
    }
    return p;
}

// The state of such columns (a --vtk file, vtk_writer.hpp, or
// final_state.csv) at time t. Files written before .vtp had the mass array:
// the mass from the population's density.
State state_of_columns(const VtpParticles& p, const Scene& scene, double t) {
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
        Simulation sim(scene, state_of_columns(read_vtp_particles(*vtp_text, vtp.string()), scene, t));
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
        const VtpParticles last = read_final_state(read_run_file(dir, "final_state.csv", "the state a run ends with"),
                                                   (dir / "final_state.csv").string());
        Simulation sim(scene, state_of_columns(last, scene, series.t.back()));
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
