// The figures of the studies, drawn with render/ from the library's result
// structs: a sweep's ubar.png and tau.png, the trade-off's tradeoff.png.
#include "study_figures.hpp"

#include "core/format.hpp"

#ifdef PARTICLEBOX_HAVE_RENDER
#include "render/offscreen_renderer.hpp"
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

namespace pb {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

#ifdef PARTICLEBOX_HAVE_RENDER
// matplotlib's tab10, as the plots use
constexpr ImU32 kColors[] = {
    IM_COL32(31, 119, 180, 255), IM_COL32(255, 127, 14, 255), IM_COL32(44, 160, 44, 255),
    IM_COL32(214, 39, 40, 255),  IM_COL32(148, 103, 189, 255), IM_COL32(140, 86, 75, 255),
    IM_COL32(227, 119, 194, 255), IM_COL32(127, 127, 127, 255), IM_COL32(188, 189, 34, 255),
    IM_COL32(23, 190, 207, 255)};
#endif

}  // namespace

std::vector<std::string> write_sweep_figures(const studies::Sweep& sw, const studies::SweepTables& tables,
                                             const std::vector<studies::MeanCurve>& curves, const fs::path& dir) {
    std::vector<std::string> written;
#ifdef PARTICLEBOX_HAVE_RENDER
    std::unique_ptr<render::OffscreenRenderer> renderer;
    try {
        renderer = std::make_unique<render::OffscreenRenderer>(1200, 800);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "particlebox sweep: no figures (%s)\n", e.what());
        return written;
    }
    const int pw = 1200, ph = 800;
    const std::string thr = format("Ubar = %g", sw.tau_threshold);
    {
        render::PlotSpec spec;
        spec.title = sw.scene_name + format(": mean Ubar over %d seed%s (band: +-1 sd)", sw.seeds, sw.seeds > 1 ? "s" : "");
        spec.x.label = "t (s)";
        spec.y.label = "Ubar";
        spec.y.min = 0.0;
        double t_last = 0.0;
        for (std::size_t c = 0; c < sw.combos(); ++c) {
            const studies::MeanCurve& m = curves.at(c);
            if (!m.t.empty()) t_last = std::max(t_last, m.t.back());
            render::PlotCurve curve;
            curve.name = sw.axes.empty() ? "mean" : sw.combo_label(sw.combo_values(c));
            curve.color = kColors[c % 10];
            curve.x = m.t;
            curve.y = m.mean;
            if (sw.seeds > 1) curve.lower = m.lo, curve.upper = m.hi;
            spec.curves.push_back(std::move(curve));
        }
        if (t_last > 0.0) spec.x.min = 0.0, spec.x.max = 1.05 * t_last;
        spec.ref_lines.push_back({sw.tau_threshold, thr, 0});
        renderer->render_plot_png(spec, pw, ph, (dir / "ubar.png").string());
        written.push_back("ubar.png");
    }
    {
        // x: the first varied key (categories at 0..n-1 unless every value is a number);
        // one curve per combination of the other keys
        render::PlotSpec spec;
        spec.title = sw.scene_name + ": tau (mean +- 1 sd over seeds; small dots: single runs)";
        spec.y.label = "tau (s)";
        spec.y.min = 0.0;
        const std::vector<std::string> xs = sw.axes.empty() ? std::vector<std::string>{"all"} : sw.axes[0].values;
        std::vector<double> xv(xs.size());
        bool numeric = !sw.axes.empty();
        for (std::size_t i = 0; i < xs.size(); ++i) numeric = numeric && studies::number_from_text(xs[i], xv[i]);
        if (!numeric)
            for (std::size_t i = 0; i < xs.size(); ++i) xv[i] = double(i);
        const double xmin = *std::min_element(xv.begin(), xv.end()), xmax = *std::max_element(xv.begin(), xv.end());
        const bool logx = numeric && xmin > 0 && xmax / xmin >= 20.0;
        spec.x.label = sw.axes.empty() ? "" : sw.axes[0].key;
        spec.x.log = logx;
        if (!numeric) {
            spec.x_ticks.at = xv;
            spec.x_ticks.labels = xs;
            spec.x.min = -0.5;
            spec.x.max = double(xs.size()) - 0.5;
        } else if (xs.size() == 1) {
            spec.x.min = xv[0] - 1.0, spec.x.max = xv[0] + 1.0;
        } else if (logx) {
            spec.x.min = xmin / std::pow(xmax / xmin, 0.04), spec.x.max = xmax * std::pow(xmax / xmin, 0.04);
        } else {
            spec.x.min = xmin - 0.04 * (xmax - xmin), spec.x.max = xmax + 0.04 * (xmax - xmin);
        }
        {  // taus spanning a decade or more: a log axis
            double lo = kNaN, hi = kNaN;
            for (const auto& x : tables.combos)
                if (x.tau.n > 0 && x.tau.mean > 0)
                    lo = std::isfinite(lo) ? std::min(lo, x.tau.min) : x.tau.min,
                    hi = std::isfinite(hi) ? std::max(hi, x.tau.max) : x.tau.max;
            if (std::isfinite(lo) && lo > 0 && hi / lo >= 10.0) spec.y.log = true, spec.y.min = NAN;
        }
        const std::size_t per_x = xs.size();
        const std::size_t groups = sw.combos() / std::max<std::size_t>(1, per_x);
        int not_reached_combos = 0;
        bool beyond_named = false;
        for (std::size_t g = 0; g < groups; ++g) {
            // a small sideways offset per group keeps the bars apart
            const double off = groups > 1 ? (double(g) - 0.5 * double(groups - 1)) * 0.1 / double(groups) : 0.0;
            auto shifted = [&](double x) {
                if (!numeric) return x + off * 2.0;
                if (logx) return x * std::pow(xmax / xmin, off * 0.15);
                return x + off * 0.3 * (xs.size() > 1 ? (xmax - xmin) / double(xs.size() - 1) : 1.0);
            };
            render::PlotCurve mean, dots, beyond;
            mean.color = kColors[g % 10];
            dots.color = (mean.color & ~IM_COL32_A_MASK) | (IM_COL32(0, 0, 0, 110) & IM_COL32_A_MASK);
            mean.point_radius = 6.0f;
            mean.line = numeric;
            dots.point_radius = 3.0f;
            dots.line = false;
            if (sw.axes.size() > 1) mean.name = sw.combo_label(sw.combo_values(g), 1);
            else mean.name = "mean +- 1 sd";
            // runs that never reached the threshold: a hollow-looking grey dot at their end, tau > t_end
            beyond.point_radius = 5.0f;
            beyond.line = false;
            beyond.color = IM_COL32(120, 120, 120, 200);

            for (std::size_t i = 0; i < per_x; ++i) {
                const std::size_t c = i * groups + g;  // first axis outermost
                const studies::ComboStats& s = tables.combos[c];
                const double x = shifted(xv[i]);
                for (double t : s.not_reached_t_end) beyond.x.push_back(x), beyond.y.push_back(t);
                if (s.tau.n == 0) {
                    ++not_reached_combos;
                    continue;
                }
                mean.x.push_back(x);
                mean.y.push_back(s.tau.mean);
                mean.err_low.push_back(s.tau.n >= 2 ? s.tau.mean - s.tau.sd : kNaN);
                mean.err_high.push_back(s.tau.n >= 2 ? s.tau.mean + s.tau.sd : kNaN);
                for (double t : s.taus) dots.x.push_back(x), dots.y.push_back(t);
            }
            spec.curves.push_back(std::move(dots));
            spec.curves.push_back(std::move(mean));
            if (!beyond.x.empty()) {
                if (!beyond_named) beyond.name = "not reached: tau > t_end (drawn at t_end)";
                beyond_named = true;
                spec.curves.push_back(std::move(beyond));
            }
        }
        if (not_reached_combos > 0)
            spec.title += format(" [%d combination%s without tau]", not_reached_combos, not_reached_combos > 1 ? "s" : "");
        renderer->render_plot_png(spec, pw, ph, (dir / "tau.png").string());
        written.push_back("tau.png");
    }
#else
    (void)sw, (void)tables, (void)curves, (void)dir, (void)kNaN;
#endif
    return written;
}

void write_tradeoff_figure(const studies::TradeoffStudy& study, double ref_se, const std::string& title,
                           const fs::path& path, std::vector<std::string>& notes) {
    const auto& rows = study.rows;
    const bool use_tau = study.use_tau;
#ifdef PARTICLEBOX_HAVE_RENDER
    using render::PlotCurve;
    auto err_of = [&](const studies::TradeoffRow& r) { return std::abs(use_tau ? r.tau_err : r.loss_err) * 100.0; };
    // error 0 cannot be shown on a log axis: floor at 1e-3 %
    auto y_of = [&](const studies::TradeoffRow& r) { return std::max(err_of(r), 1e-3); };
    double x0 = std::numeric_limits<double>::infinity(), x1 = 0.0, y0 = x0, y1 = 0.0;
    for (const studies::TradeoffRow& r : rows) {
        if (r.reference || !std::isfinite(err_of(r)) || !(r.cpu > 0.0)) continue;
        x0 = std::min(x0, r.cpu), x1 = std::max(x1, r.cpu);
        y0 = std::min(y0, y_of(r)), y1 = std::max(y1, y_of(r));
    }
    if (!(x1 > 0.0)) {
        notes.push_back("tradeoff.png not written: no setting has both a cost and an error");
        return;
    }
    y0 = std::min(y0, 0.5), y1 = std::max(y1, 10.0);  // keep the 1 % and 5 % lines in view
    if (std::isfinite(ref_se) && ref_se > 0.0) y0 = std::min(y0, 0.5 * ref_se * 100.0);
    render::PlotSpec spec;
    spec.title = title;
    spec.x.label = "cost: CPU seconds per run";
    spec.x.log = true;
    spec.x.min = x0 / 1.6, spec.x.max = x1 * 1.6;
    spec.y.label = use_tau ? "|error of mean tau| (%)" : "|error of mean energy lost by t_fix| (%)";
    spec.y.log = true;
    spec.y.min = y0 / 1.6, spec.y.max = y1 * 1.6;
    // a cross at each point; glyph half-size ~7 px of a 1200 x 800 image
    const double gx = std::pow(spec.x.max / spec.x.min, 7.0 / 1000.0);
    const double gy = std::pow(spec.y.max / spec.y.min, 7.0 / 650.0);
    auto add_glyph = [&](PlotCurve& c, double x, double y, bool square) {
        if (square) {
            const double xs[] = {x / gx, x * gx, x * gx, x / gx, x / gx};
            const double ys[] = {y / gy, y / gy, y * gy, y * gy, y / gy};
            for (int k = 0; k < 5; ++k) c.x.push_back(xs[k]), c.y.push_back(ys[k]);
        } else {
            c.x.insert(c.x.end(), {x / gx, x * gx, kNaN, x / gx, x * gx});
            c.y.insert(c.y.end(), {y / gy, y * gy, kNaN, y * gy, y / gy});
        }
        c.x.push_back(x), c.y.push_back(kNaN);
    };
    const std::map<std::string, ImU32> base_colour = {{"euler", IM_COL32(214, 39, 40, 255)},
                                                      {"symplectic-euler", IM_COL32(31, 119, 180, 255)},
                                                      {"velocity-verlet", IM_COL32(44, 160, 44, 255)}};
    // one curve per (method, iterations), through its dt ladder; fewer iterations lighter
    std::map<std::pair<std::string, int>, std::vector<const studies::TradeoffRow*>> groups;
    std::vector<int> iteration_values;
    for (const studies::TradeoffRow& r : rows)
        if (!r.reference && r.time_stepped) {
            groups[{r.method, r.iterations}].push_back(&r);
            if (std::find(iteration_values.begin(), iteration_values.end(), r.iterations) == iteration_values.end())
                iteration_values.push_back(r.iterations);
        }
    std::sort(iteration_values.begin(), iteration_values.end());
    for (auto& [key, members] : groups) {
        std::sort(members.begin(), members.end(), [](const studies::TradeoffRow* a, const studies::TradeoffRow* b) { return a->dt > b->dt; });
        ImU32 col = base_colour.count(key.first) ? base_colour.at(key.first) : IM_COL32(100, 100, 100, 255);
        const std::size_t rank = std::find(iteration_values.begin(), iteration_values.end(), key.second) -
                                 iteration_values.begin();
        if (iteration_values.size() > 1 && rank + 1 < iteration_values.size()) {
            // lighten: blend towards white
            const double w = 0.45;
            auto ch = [&](int shift) {
                const int v = int((col >> shift) & 0xFF);
                return int(v + w * (255 - v));
            };
            col = IM_COL32(ch(IM_COL32_R_SHIFT), ch(IM_COL32_G_SHIFT), ch(IM_COL32_B_SHIFT), 255);
        }
        PlotCurve line, glyphs;
        line.name = format("%s, iterations %d", key.first.c_str(), key.second);
        line.color = glyphs.color = col;
        glyphs.thickness = 1.5f;
        for (const studies::TradeoffRow* r : members) {
            if (!std::isfinite(err_of(*r)) || !(r->cpu > 0.0)) continue;
            line.x.push_back(r->cpu);
            line.y.push_back(y_of(*r));
            add_glyph(glyphs, r->cpu, y_of(*r), false);
        }
        spec.curves.push_back(std::move(line));
        spec.curves.push_back(std::move(glyphs));
    }
    PlotCurve front, front_marks;
    front.name = "Pareto front";
    front.color = front_marks.color = IM_COL32(20, 20, 20, 255);
    front.thickness = 3.0f;
    front_marks.thickness = 2.0f;
    std::vector<const studies::TradeoffRow*> fr;
    for (const studies::TradeoffRow& r : rows)
        if (r.pareto) fr.push_back(&r);
    std::sort(fr.begin(), fr.end(), [](const studies::TradeoffRow* a, const studies::TradeoffRow* b) { return a->cpu < b->cpu; });
    for (const studies::TradeoffRow* r : fr) {
        front.x.push_back(r->cpu);
        front.y.push_back(y_of(*r));
        add_glyph(front_marks, r->cpu, y_of(*r), true);
    }
    spec.curves.push_back(std::move(front));
    spec.curves.push_back(std::move(front_marks));
    spec.ref_lines.push_back({1.0, "1 %", 0});
    spec.ref_lines.push_back({5.0, "5 %", 0});
    if (std::isfinite(ref_se) && ref_se > 0.0)
        spec.ref_lines.push_back({ref_se * 100.0, "reference SE", IM_COL32(150, 60, 150, 255)});
    try {
        render::OffscreenRenderer renderer(1200, 800);
        renderer.render_plot_png(spec, 1200, 800, path.string());
        notes.push_back(path.string());
    } catch (const std::exception& e) {
        notes.push_back(std::string("tradeoff.png not written: ") + e.what());
    }
#else
    (void)rows, (void)use_tau, (void)kNaN, (void)ref_se, (void)title, (void)path;
    notes.push_back("tradeoff.png not written: this build has no renderer");
#endif
}

}  // namespace pb
