#include "measure_figures.hpp"

#include "studies/output_files.hpp"

#ifdef PARTICLEBOX_HAVE_RENDER
#include "render/offscreen_renderer.hpp"
#include "render/plot.hpp"
#endif

#include <cstdlib>
#include <map>
#include <sstream>

namespace pb {

namespace fs = std::filesystem;

namespace {

// A CSV file with a header row, as columns of numbers (text cells kept aside).
struct Table {
    std::vector<std::string> names;
    std::vector<std::vector<double>> columns;
    std::vector<std::vector<std::string>> text;
    const std::vector<double>* column(const std::string& name) const {
        for (std::size_t k = 0; k < names.size(); ++k)
            if (names[k] == name) return &columns[k];
        return nullptr;
    }
    int index(const std::string& name) const {
        for (std::size_t k = 0; k < names.size(); ++k)
            if (names[k] == name) return int(k);
        return -1;
    }
};

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    return cells;
}

Table read_table(const fs::path& path) {
    Table t;
    const auto text = read_text_file(path.string());
    if (!text) return t;
    std::istringstream lines(*text);
    std::string line;
    if (!std::getline(lines, line)) return t;
    t.names = split(line);
    t.columns.resize(t.names.size());
    t.text.resize(t.names.size());
    while (std::getline(lines, line)) {
        const auto cells = split(line);
        for (std::size_t k = 0; k < t.names.size(); ++k) {
            const std::string cell = k < cells.size() ? cells[k] : "";
            t.columns[k].push_back(cell.empty() ? NAN : std::strtod(cell.c_str(), nullptr));
            t.text[k].push_back(cell);
        }
    }
    return t;
}

}  // namespace

std::vector<std::string> write_measure_figures(const Scene& scene, const fs::path& dir) {
    std::vector<std::string> written;
#ifdef PARTICLEBOX_HAVE_RENDER
    const MeasureParams& m = scene.measure;
    if (!m.pressure && !m.temperature && !m.speed_histogram && !m.groups) return written;
    const int pw = 1200, ph = 800;
    render::OffscreenRenderer renderer(pw, ph);
    auto save = [&](const render::PlotSpec& spec, const char* name) {
        renderer.render_plot_png(spec, pw, ph, (dir / name).string());
        written.push_back((dir / name).string());
    };
    auto curve = [](const std::string& name, const std::vector<double>& x, const std::vector<double>& y) {
        render::PlotCurve c;
        c.name = name;
        c.x = x;
        c.y = y;
        return c;
    };
    const Table series = read_table(dir / "timeseries.csv");
    const std::vector<double>* t = series.column("t");
    // the first row has no interval behind it (the kinetic term alone): from the second
    auto from_second = [](std::vector<double> v) {
        if (!v.empty()) v.erase(v.begin());
        return v;
    };
    if (m.pressure && t) {
        render::PlotSpec spec;
        spec.title = scene.name + ": pressure";
        spec.x.label = "t (s)";
        spec.y.label = "pressure (N/m)";
        if (const auto* p = series.column("pressure")) spec.curves.push_back(curve("virial (bulk)", from_second(*t), from_second(*p)));
        for (const char* side : {"p_left", "p_right", "p_floor", "p_ceiling"}) {
            const auto* p = series.column(side);
            bool any = false;
            if (p)
                for (double x : *p) any |= x != 0.0 && std::isfinite(x);
            if (any) spec.curves.push_back(curve(side + 2, from_second(*t), from_second(*p)));
        }
        save(spec, "pressure.png");
    }
    if (m.temperature && t) {
        if (const auto* kT = series.column("kT")) {
            render::PlotSpec spec;
            spec.title = scene.name + ": granular temperature";
            spec.x.label = "t (s)";
            spec.y.label = "kT (J)";
            spec.curves.push_back(curve("kT", *t, *kT));
            spec.legend = false;
            save(spec, "kT.png");
        }
    }
    if (m.speed_histogram) {
        const Table h = read_table(dir / "speed_histogram.csv");
        const auto *v = h.column("v"), *density = h.column("density"), *mb = h.column("maxwell_boltzmann");
        if (v && density && mb && !v->empty()) {
            render::PlotSpec spec;
            spec.title = scene.name + ": speed distribution (second half of the run)";
            spec.x.label = "|v \xE2\x88\x92 u| (m/s)";
            spec.y.label = "p(v) (s/m)";
            render::PlotCurve measured = curve("measured", *v, *density);
            measured.point_radius = 4.0f;
            measured.line = false;
            spec.curves.push_back(measured);
            render::PlotCurve theory = curve("2D Maxwell\xE2\x80\x93" "Boltzmann at the measured kT", *v, *mb);
            theory.dashed = true;
            spec.curves.push_back(theory);
            spec.x.min = 0.0;
            spec.y.min = 0.0;
            save(spec, "speed.png");
        }
    }
    if (m.groups) {
        const Table g = read_table(dir / "groups.csv");
        const int name_col = g.index("group");
        const auto *gt = g.column("t"), *height = g.column("mean_height");
        if (name_col >= 0 && gt && height) {
            std::map<std::string, render::PlotCurve> by_group;
            std::vector<std::string> order;
            for (std::size_t r = 0; r < gt->size(); ++r) {
                const std::string& name = g.text[name_col][r];
                if (!by_group.count(name)) {
                    order.push_back(name);
                    by_group[name].name = name;
                }
                by_group[name].x.push_back((*gt)[r]);
                by_group[name].y.push_back((*height)[r]);
            }
            render::PlotSpec spec;
            spec.title = scene.name + ": mean height of each group";
            spec.x.label = "t (s)";
            spec.y.label = "mean height (m)";
            for (const auto& name : order) spec.curves.push_back(by_group[name]);
            save(spec, "groups.png");
        }
    }
#else
    (void)scene;
    (void)dir;
#endif
    return written;
}

}  // namespace pb
