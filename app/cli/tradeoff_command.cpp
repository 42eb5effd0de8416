// particlebox tradeoff: accuracy against cost over a ladder of integrator
// settings (docs/accuracy.md).
//
// Each setting (integrator.method x collision.iterations x integrator.dt) runs
// the scene with K seeds; the reference is the event-driven integrator where
// the scene allows it (exact without velocity-dependent forces), else a
// Richardson extrapolation (first order) of the two finest dt of one
// time-stepped combination. Runs are chaotic (35 particles, hundreds of
// impacts before tau), so a single run says little: every error is that of the
// mean over the K seeds against the reference mean, with the standard error of
// the per-seed differences beside it.
//
// Runs execute in parallel (std::thread, --jobs), each Simulation on one
// thread; cost is the thread's CPU time, so other load on the machine inflates
// wall time but not the cost column.
#include "tradeoff_command.hpp"

#include "commands.hpp"
#include "output_files.hpp"

#include "core/metrics.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#ifdef PARTICLEBOX_HAVE_RENDER
#include "render/offscreen_renderer.hpp"
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

namespace pb {

namespace tradeoff {

MeanSe mean_se(const std::vector<double>& values) {
    MeanSe out;
    double sum = 0.0;
    for (double v : values)
        if (std::isfinite(v)) sum += v, ++out.n;
    if (out.n == 0) {
        out.mean = out.se = std::numeric_limits<double>::quiet_NaN();
        return out;
    }
    out.mean = sum / double(out.n);
    if (out.n < 2) {
        out.se = std::numeric_limits<double>::quiet_NaN();
        return out;
    }
    double ss = 0.0;
    for (double v : values)
        if (std::isfinite(v)) ss += (v - out.mean) * (v - out.mean);
    out.se = std::sqrt(ss / double(out.n - 1) / double(out.n));
    return out;
}

double richardson(double coarse, double fine, double ratio, double order) {
    return fine + (fine - coarse) / (std::pow(ratio, order) - 1.0);
}

std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < cost.size() && i < error.size(); ++i)
        if (std::isfinite(cost[i]) && std::isfinite(error[i])) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
        return cost[a] != cost[b] ? cost[a] < cost[b] : error[a] < error[b];
    });
    std::vector<std::size_t> front;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i : idx)
        if (error[i] < best) {
            best = error[i];
            front.push_back(i);
        }
    return front;
}

std::vector<double> default_dt_ladder(int rungs) {
    std::vector<double> out;
    double dt = 4e-3;
    for (int k = 0; k < rungs; ++k, dt /= 4.0) out.push_back(dt);
    return out;
}

}  // namespace tradeoff

namespace {

namespace fs = std::filesystem;
using namespace tradeoff;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Setting {
    Integrator method = Integrator::SymplecticEuler;
    int iterations = 10;
    double dt = 1e-4;
};

// What one run (one setting, one seed) measured.
struct Outcome {
    std::string error;  // non-empty: the run could not be made
    std::optional<double> tau;
    double u_initial = 0.0, t_end = 0.0, cpu = 0.0, wall = 0.0, max_overlap = 0.0;
    long long steps = 0, collisions = 0, wall_hits = 0, fast_steps = 0;
    bool finite = true, inside = true;
    std::size_t n = 0;
    std::vector<double> t, ke, energy;  // kinetic and mechanical (KE + PE) energy at the samples
};

bool inside_box(const State& s, const BoxParams& box) {
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& x = s.position[i];
        if (box.boundary == Boundary::Periodic) {
            if (x.x() < 0.0 || x.x() > box.width || x.y() < 0.0 || x.y() > box.height) return false;
        } else {
            const double r = box.wall_model == WallModel::Report ? 0.0 : s.radius[i];
            const double tol = 1e-9 * r + 1e-12;
            if (x.x() < r - tol || x.x() > box.width - r + tol || x.y() < r - tol || x.y() > box.height - r + tol)
                return false;
        }
    }
    return true;
}

bool all_finite(const State& s) {
    for (std::size_t i = 0; i < s.size(); ++i)
        if (!s.position[i].allFinite() || !s.velocity[i].allFinite() || !std::isfinite(s.omega[i])) return false;
    return true;
}

Outcome run_one(const Scene& base, const Setting& st, std::uint64_t seed) {
    Outcome out;
    try {
        Scene sc = base;
        sc.particles.seed = seed;
        sc.integrator.method = st.method;
        sc.integrator.dt = st.dt;
        sc.collision.iterations = st.iterations;
        validate_scene(sc);
        Simulation sim(sc);
        sim.set_threads(1);
        out.n = sim.state().size();
        const double cpu0 = thread_cpu_seconds();
        const auto wall0 = std::chrono::steady_clock::now();
        const RunResult r = run_simulation(sim, [&](const Sample& s) {
            out.t.push_back(s.t);
            out.ke.push_back(s.kinetic.total());
            out.energy.push_back(s.kinetic.total() + s.potential);
        });
        out.cpu = thread_cpu_seconds() - cpu0;
        out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        out.tau = r.tau;
        out.u_initial = r.u_initial;
        out.t_end = r.t_end;
        out.steps = r.steps;
        const Counters& c = sim.counters();
        out.collisions = c.collisions;
        out.wall_hits = c.wall_hits;
        out.fast_steps = c.fast_steps;
        out.max_overlap = c.max_overlap;
        out.finite = all_finite(sim.state());
        out.inside = inside_box(sim.state(), sc.box);
    } catch (const std::exception& e) {
        out.error = e.what();
    }
    return out;
}

// Linear interpolation in a sampled series; NaN outside it.
double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at) {
    if (t.empty() || !(at >= t.front() - 1e-12) || !(at <= t.back() + 1e-12)) return kNaN;
    const auto it = std::lower_bound(t.begin(), t.end(), at);
    if (it == t.begin()) return y.front();
    if (it == t.end()) return y.back();
    const std::size_t k = std::size_t(it - t.begin());
    const double t0 = t[k - 1], t1 = t[k];
    const double w = t1 > t0 ? (at - t0) / (t1 - t0) : 1.0;
    return y[k - 1] + w * (y[k] - y[k - 1]);
}

// Runs every (setting, seed) task on `jobs` threads, longest first.
// seeds_of(setting) gives the seeds of each setting.
template <class SeedsOf>
void run_tasks(const Scene& base, const std::vector<Setting>& settings, SeedsOf&& seeds_of, int jobs,
               std::vector<std::vector<Outcome>>& results) {
    results.assign(settings.size(), {});
    std::vector<std::pair<std::size_t, std::size_t>> tasks;
    for (std::size_t s = 0; s < settings.size(); ++s) {
        results[s].resize(seeds_of(settings[s]).size());
        for (std::size_t k = 0; k < results[s].size(); ++k) tasks.emplace_back(s, k);
    }
    // event-driven cost is not a number of steps; put it first, then finest dt first
    std::stable_sort(tasks.begin(), tasks.end(), [&](const auto& a, const auto& b) {
        const auto key = [&](const Setting& st) {
            return st.method == Integrator::EventDriven ? -1.0 : st.dt;
        };
        return key(settings[a.first]) < key(settings[b.first]);
    });
    std::atomic<std::size_t> next{0};
    auto worker = [&]() {
        for (std::size_t i = next++; i < tasks.size(); i = next++) {
            const auto [s, k] = tasks[i];
            results[s][k] = run_one(base, settings[s], seeds_of(settings[s])[k]);
        }
    };
    const int n_threads = std::max(1, std::min<int>(jobs, int(tasks.size())));
    std::vector<std::thread> pool;
    for (int j = 1; j < n_threads; ++j) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
}

// One line of the table: a setting or a reference, aggregated over the seeds.
struct Row {
    std::string method;     // integrator name, or "event-driven" / "richardson" for a reference
    int iterations = 0;     // 0: not applicable
    double dt = kNaN;       // s; NaN for the Richardson reference (dt -> 0)
    bool reference = false;
    bool time_stepped = true;
    Integrator integrator = Integrator::SymplecticEuler;
    int runs = 0, runs_ok = 0, tau_reached = 0;
    bool finite = true, inside = true;
    double cpu = kNaN, wall = kNaN, psps = kNaN;  // per run, s; particle-steps per CPU second
    std::vector<double> tau, ke, loss, coll_rate, wall_rate;  // per seed (NaN: missing); loss = E(0) - E(t_fix)
    MeanSe tau_stat, ke_stat, loss_stat;
    double tau_err = kNaN, tau_err_se = kNaN, ke_err = kNaN, ke_err_se = kNaN, loss_err = kNaN, loss_err_se = kNaN;
    double coll_err = kNaN, wall_err = kNaN, coll_mean = kNaN, wall_mean = kNaN;
    double max_overlap = 0.0;
    long long fast_steps = 0;
    bool pareto = false;
    std::string first_error;
};

Row aggregate(const std::string& method, const Setting& st, bool time_stepped, const std::vector<Outcome>& runs,
              double t_fix) {
    Row row;
    row.method = method;
    row.iterations = time_stepped ? st.iterations : 0;
    row.dt = st.dt;
    row.time_stepped = time_stepped;
    row.integrator = st.method;
    row.runs = int(runs.size());
    double cpu = 0.0, wall = 0.0, psteps = 0.0;
    for (const Outcome& o : runs) {
        if (!o.error.empty()) {
            if (row.first_error.empty()) row.first_error = o.error;
            row.tau.push_back(kNaN), row.ke.push_back(kNaN), row.loss.push_back(kNaN), row.coll_rate.push_back(kNaN),
                row.wall_rate.push_back(kNaN);
            continue;
        }
        ++row.runs_ok;
        cpu += o.cpu;
        wall += o.wall;
        psteps += double(o.n) * double(o.steps);
        row.finite = row.finite && o.finite;
        row.inside = row.inside && o.inside;
        row.tau_reached += o.tau.has_value();
        row.tau.push_back(o.tau ? *o.tau : kNaN);
        row.ke.push_back(interpolate(o.t, o.ke, t_fix));
        row.loss.push_back(o.energy.empty() ? kNaN : o.energy.front() - interpolate(o.t, o.energy, t_fix));
        row.coll_rate.push_back(o.t_end > 0.0 ? double(o.collisions) / o.t_end : kNaN);
        row.wall_rate.push_back(o.t_end > 0.0 ? double(o.wall_hits) / o.t_end : kNaN);
        row.max_overlap = std::max(row.max_overlap, o.max_overlap);
        row.fast_steps += o.fast_steps;
    }
    if (row.runs_ok > 0) {
        row.cpu = cpu / row.runs_ok;
        row.wall = wall / row.runs_ok;
        row.psps = cpu > 0.0 ? psteps / cpu : kNaN;
    }
    return row;
}

// Relative error of the mean of x against the mean of ref, and its standard
// error sqrt(SE_x^2 + SE_ref^2) / mean_ref. The runs are chaotic: a run and the
// reference run of the same seed decorrelate long before tau (measured: the
// per-seed differences scatter as much at dt = 1.6e-5 as at 4e-3), so the two
// means are treated as independent samples; pairing by seed would gain nothing.
void relative_error(const std::vector<double>& x, const std::vector<double>& ref, double& err, double& se) {
    const MeanSe mx = mean_se(x), mr = mean_se(ref);
    err = se = kNaN;
    if (mx.n == 0 || mr.n == 0 || mr.mean == 0.0) return;
    err = mx.mean / mr.mean - 1.0;
    const double sx = mx.n >= 2 ? mx.se : kNaN;
    const double sr = mr.n >= 2 ? mr.se : 0.0;
    se = std::sqrt(sx * sx + sr * sr) / std::abs(mr.mean);
}

void compare(Row& row, const Row& ref) {
    relative_error(row.tau, ref.tau, row.tau_err, row.tau_err_se);
    relative_error(row.ke, ref.ke, row.ke_err, row.ke_err_se);
    relative_error(row.loss, ref.loss, row.loss_err, row.loss_err_se);
    double unused = 0.0;
    relative_error(row.coll_rate, ref.coll_rate, row.coll_err, unused);
    relative_error(row.wall_rate, ref.wall_rate, row.wall_err, unused);
    row.tau_stat = mean_se(row.tau);
    row.ke_stat = mean_se(row.ke);
    row.loss_stat = mean_se(row.loss);
    row.coll_mean = mean_se(row.coll_rate).mean;
    row.wall_mean = mean_se(row.wall_rate).mean;
}

std::string pct(double v, int width = 7) {
    if (!std::isfinite(v)) return format("%*s", width, "-");
    return format("%+*.2f", width, 100.0 * v);
}
std::string pct_abs(double v, int width = 5) {
    if (!std::isfinite(v)) return format("%*s", width, "-");
    return format("%*.2f", width, 100.0 * v);
}
std::string num(double v, const char* fmt = "%.4g") { return std::isfinite(v) ? format(fmt, v) : std::string("-"); }
std::string csvnum(double v) { return std::isfinite(v) ? format("%.9g", v) : std::string(""); }

std::string setting_name(const Row& r) {
    if (!r.time_stepped) return r.method;
    return format("%s, collision.iterations %d, integrator.dt %g s", r.method.c_str(), r.iterations, r.dt);
}

void write_plot(const std::vector<Row>& rows, bool use_tau, double ref_se, const std::string& title,
                const fs::path& path, std::vector<std::string>& notes) {
#ifdef PARTICLEBOX_HAVE_RENDER
    using render::PlotCurve;
    auto err_of = [&](const Row& r) { return std::abs(use_tau ? r.tau_err : r.loss_err) * 100.0; };
    // error 0 cannot be shown on a log axis: floor at 1e-3 %
    auto y_of = [&](const Row& r) { return std::max(err_of(r), 1e-3); };
    double x0 = std::numeric_limits<double>::infinity(), x1 = 0.0, y0 = x0, y1 = 0.0;
    for (const Row& r : rows) {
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
    std::map<std::pair<std::string, int>, std::vector<const Row*>> groups;
    std::vector<int> iteration_values;
    for (const Row& r : rows)
        if (!r.reference && r.time_stepped) {
            groups[{r.method, r.iterations}].push_back(&r);
            if (std::find(iteration_values.begin(), iteration_values.end(), r.iterations) == iteration_values.end())
                iteration_values.push_back(r.iterations);
        }
    std::sort(iteration_values.begin(), iteration_values.end());
    for (auto& [key, members] : groups) {
        std::sort(members.begin(), members.end(), [](const Row* a, const Row* b) { return a->dt > b->dt; });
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
        for (const Row* r : members) {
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
    std::vector<const Row*> fr;
    for (const Row& r : rows)
        if (r.pareto) fr.push_back(&r);
    std::sort(fr.begin(), fr.end(), [](const Row* a, const Row* b) { return a->cpu < b->cpu; });
    for (const Row* r : fr) {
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
    (void)rows, (void)use_tau, (void)ref_se, (void)title, (void)path;
    notes.push_back("tradeoff.png not written: this build has no renderer");
#endif
}

bool event_driven_allowed(const Scene& scene) {
    Scene s = scene;
    s.integrator.method = Integrator::EventDriven;
    try {
        validate_scene(s);
        return true;
    } catch (const SceneError&) {
        return false;
    }
}

}  // namespace

int tradeoff_command(const TradeoffOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    const Scene base = load_scene(options.scene, options.overrides);
    if (options.seeds < 1) throw SceneError("--seeds: must be at least 1");
    const int jobs = options.jobs > 0 ? options.jobs : int(std::max(1u, std::thread::hardware_concurrency()));

    // the combinations
    std::vector<Integrator> methods;
    const std::vector<std::string> method_names =
        options.methods.empty() ? std::vector<std::string>{"euler", "symplectic-euler", "velocity-verlet"}
                                : options.methods;
    for (const auto& name : method_names) {
        const auto m = enum_from_string<Integrator>(name);
        if (!m || *m == Integrator::EventDriven)
            throw SceneError("--methods " + name +
                             ": accepted euler | symplectic-euler | velocity-verlet (event-driven is the reference)");
        if (std::find(methods.begin(), methods.end(), *m) == methods.end()) methods.push_back(*m);
    }
    std::vector<int> iterations = options.iterations.empty() ? std::vector<int>{1, 10} : options.iterations;
    for (int it : iterations)
        if (it < 1) throw SceneError(format("--iterations %d: must be at least 1", it));
    std::sort(iterations.begin(), iterations.end());
    iterations.erase(std::unique(iterations.begin(), iterations.end()), iterations.end());
    for (double dt : options.dts)
        if (!(dt > 0.0) || !std::isfinite(dt)) throw SceneError(format("--dt %g: must be positive", dt));
    if (options.reference != "auto" && options.reference != "event-driven" && options.reference != "finest")
        throw SceneError("--reference " + options.reference + ": accepted auto | event-driven | finest");

    // the reference
    const bool ed_allowed = event_driven_allowed(base);
    bool use_ed = false;
    std::string reference_why;
    if (options.reference == "event-driven") {
        if (!ed_allowed)
            throw SceneError("--reference event-driven: the scene has velocity-dependent forces "
                             "(drag, lift or spin drag); use --reference finest");
        use_ed = true;
        reference_why = "asked for";
    } else if (options.reference == "auto" && ed_allowed) {
        // a resting bed under gravity is a storm of tiny TC bounces for the event-driven
        // stepper (event_driven.hpp): too slow to be a practical reference
        const bool resting_bed = base.forces.gravity.squaredNorm() > 0.0 &&
                                 (base.explicit_particles.empty() ? base.particles.count
                                                                  : long(base.explicit_particles.size())) > 8;
        use_ed = !resting_bed;
        reference_why = use_ed ? "exact for this scene: no drag, lift or spin drag"
                               : "not used: gravity with many particles forms resting contacts, which it handles slowly";
    } else {
        reference_why = ed_allowed ? "not used (--reference finest)"
                                   : "not possible: the scene has drag, lift or spin drag";
    }

    std::vector<std::uint64_t> seeds, ref_seeds;
    for (int k = 0; k < options.seeds; ++k) seeds.push_back(base.particles.seed + std::uint64_t(k));
    // the event-driven reference is cheap (no step-size limit): more seeds shrink its standard error
    const int n_ref_seeds = options.reference_seeds > 0 ? options.reference_seeds : 4 * options.seeds;
    for (int k = 0; k < (use_ed ? n_ref_seeds : options.seeds); ++k)
        ref_seeds.push_back(base.particles.seed + std::uint64_t(k));
    auto seeds_of = [&](const Setting& st) -> const std::vector<std::uint64_t>& {
        return st.method == Integrator::EventDriven ? ref_seeds : seeds;
    };

    struct Combo {
        Integrator method;
        int iterations;
    };
    std::vector<Combo> combos;
    for (Integrator m : methods)
        for (int it : iterations) combos.push_back({m, it});
    // the combination whose two finest rungs make the Richardson reference
    Integrator ref_method = methods.front();
    if (std::find(methods.begin(), methods.end(), base.integrator.method) != methods.end())
        ref_method = base.integrator.method;
    const int ref_iterations = iterations.back();

    // settings: phase 1 (reference and first rung), then finer rungs within the budget
    std::vector<Setting> settings;
    std::vector<std::vector<Outcome>> results;
    const bool auto_ladder = options.dts.empty();
    std::vector<double> ladder = auto_ladder ? default_dt_ladder(8) : options.dts;
    std::sort(ladder.begin(), ladder.end(), std::greater<double>());
    ladder.erase(std::unique(ladder.begin(), ladder.end()), ladder.end());

    Setting ed_setting;
    ed_setting.method = Integrator::EventDriven;
    ed_setting.iterations = base.collision.iterations;
    // the event-driven stepper is exact between step ends; tau is interpolated
    // between them, so a step of 1 ms costs an error of at most 1 ms in tau
    ed_setting.dt = std::min(1e-3, base.run.output_interval);

    std::vector<Setting> phase1;
    if (use_ed) phase1.push_back(ed_setting);
    const std::size_t first_rungs = auto_ladder ? 1 : ladder.size();
    for (std::size_t k = 0; k < first_rungs; ++k)
        for (const Combo& c : combos) phase1.push_back({c.method, c.iterations, ladder[k]});
    std::vector<std::vector<Outcome>> res1;
    const auto phase1_start = std::chrono::steady_clock::now();
    run_tasks(base, phase1, seeds_of, jobs, res1);
    const double phase1_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - phase1_start).count();
    settings = phase1;
    results = res1;

    std::string floor_note;
    std::size_t rungs_used = first_rungs;
    if (auto_ladder) {
        // cost model per combination from the first rung: CPU seconds per
        // particle-step, and the simulated time a run lasts
        double spent = 0.0;
        for (const auto& rs : res1)
            for (const Outcome& o : rs) spent += o.cpu;
        std::vector<double> per_rung_cost(ladder.size(), 0.0);
        for (std::size_t k = 1; k < ladder.size(); ++k) {
            for (std::size_t c = 0; c < combos.size(); ++c) {
                const auto& rs = res1[(use_ed ? 1 : 0) + c];
                double cpu = 0.0, ps = 0.0, t_end = 0.0, n = 0.0;
                int ok = 0;
                for (const Outcome& o : rs)
                    if (o.error.empty()) cpu += o.cpu, ps += double(o.n) * double(o.steps), t_end += o.t_end,
                                         n = double(o.n), ++ok;
                if (ok == 0 || ps <= 0.0) continue;
                // at least 2e-8 s per particle-step: short coarse runs under-measure
                const double per_ps = std::max(cpu / ps, 2e-8);
                per_rung_cost[k] += double(seeds.size()) * n * (t_end / ok) / ladder[k] * per_ps;
            }
        }
        // the parallelism actually had (other load on the machine takes cores)
        const double parallel = std::clamp(phase1_wall > 0.0 ? spent / phase1_wall : double(jobs), 1.0, double(jobs));
        double planned = spent;
        std::size_t k = 1;
        for (; k < ladder.size(); ++k) {
            const bool need = k < 2;  // two rungs at least (Richardson needs two)
            if (!need && (planned + per_rung_cost[k]) / parallel > options.budget) break;
            planned += per_rung_cost[k];
        }
        rungs_used = k;
        if (k < ladder.size())
            floor_note = format("ladder floor %g s: the next rung (%g s) would add about %.0f s of wall time "
                                "(%.0f CPU s on %.1f effective cores; --budget %g s; --dt to choose the ladder)",
                                ladder[k - 1], ladder[k], per_rung_cost[k] / parallel, per_rung_cost[k], parallel,
                                options.budget);
        std::vector<Setting> phase2;
        for (std::size_t r = 1; r < rungs_used; ++r)
            for (const Combo& c : combos) phase2.push_back({c.method, c.iterations, ladder[r]});
        std::vector<std::vector<Outcome>> res2;
        if (!phase2.empty()) run_tasks(base, phase2, seeds_of, jobs, res2);
        settings.insert(settings.end(), phase2.begin(), phase2.end());
        results.insert(results.end(), res2.begin(), res2.end());
    }
    ladder.resize(rungs_used);

    // t_fix needs the reference tau: a first pass without energies
    auto tau_of = [&](const std::vector<Outcome>& rs) {
        std::vector<double> v;
        for (const Outcome& o : rs) v.push_back(o.error.empty() && o.tau ? *o.tau : kNaN);
        return v;
    };
    auto find_setting = [&](Integrator m, int it, double dt) -> int {
        for (std::size_t s = 0; s < settings.size(); ++s)
            if (settings[s].method == m && settings[s].iterations == it && settings[s].dt == dt) return int(s);
        return -1;
    };
    int ed_index = use_ed ? 0 : -1;
    int fine = -1, coarse = -1;
    double ratio = kNaN;
    if (!use_ed) {
        fine = find_setting(ref_method, ref_iterations, ladder.back());
        if (ladder.size() >= 2) {
            coarse = find_setting(ref_method, ref_iterations, ladder[ladder.size() - 2]);
            ratio = ladder[ladder.size() - 2] / ladder.back();
        }
    }
    auto reference_values = [&](const std::vector<double>& f, const std::vector<double>& c) {
        if (coarse < 0) return f;
        std::vector<double> out(f.size());
        for (std::size_t k = 0; k < f.size(); ++k) out[k] = richardson(c[k], f[k], ratio);
        return out;
    };
    std::string richardson_note;
    if (coarse >= 0) {
        // Richardson needs both rungs in the asymptotic range: when the two
        // finest disagree by more than half, the extrapolation is not to be
        // trusted (it can even change sign); then the finest alone is the
        // reference and the errors of the finest rungs are lower bounds.
        auto mean_of = [&](const std::vector<Outcome>& rs, bool energy) {
            std::vector<double> v;
            for (const Outcome& o : rs) {
                if (!o.error.empty()) continue;
                if (!energy) v.push_back(o.tau ? *o.tau : kNaN);
                else if (!o.energy.empty()) v.push_back(o.energy.front() - o.energy.back());
            }
            return mean_se(v).mean;
        };
        for (bool energy : {false, true}) {
            const double f = mean_of(results[fine], energy), c = mean_of(results[coarse], energy);
            if (std::isfinite(f) && std::isfinite(c) && std::abs(f - c) > 0.5 * std::abs(f)) {
                richardson_note = format("the two finest rungs disagree by %.0f %% (%s): not in the asymptotic "
                                         "range, so no Richardson extrapolation; the finest setting is the "
                                         "reference and its neighbours' errors are lower bounds",
                                         100.0 * std::abs(f - c) / std::abs(f), energy ? "energy lost" : "tau");
                coarse = -1;
                break;
            }
        }
    }
    std::vector<double> ref_tau = use_ed ? tau_of(results[ed_index])
                                         : reference_values(tau_of(results[fine]),
                                                            coarse >= 0 ? tau_of(results[coarse]) : std::vector<double>{});
    bool u0_zero = false;
    for (const auto& rs : results)
        for (const Outcome& o : rs)
            if (o.error.empty() && o.u_initial == 0.0) u0_zero = true;
    const MeanSe ref_tau_stat = mean_se(ref_tau);
    const bool tau_defined = !u0_zero && ref_tau_stat.n == ref_tau.size();
    const double t_max = base.run.t_max;
    const double t_fix = tau_defined ? std::min(0.5 * ref_tau_stat.mean, 0.5 * t_max) : 0.5 * t_max;

    // the rows
    std::vector<Row> rows;
    for (std::size_t s = 0; s < settings.size(); ++s) {
        const bool ts = settings[s].method != Integrator::EventDriven;
        rows.push_back(aggregate(to_string(settings[s].method), settings[s], ts, results[s], t_fix));
        if (!ts) rows.back().reference = true;
    }
    Row ref;
    if (use_ed) {
        ref = rows[ed_index];
    } else {
        const Row& f = rows[fine];
        ref = f;
        ref.method = coarse >= 0 ? "richardson" : "finest";
        ref.time_stepped = false;
        ref.reference = true;
        ref.dt = coarse >= 0 ? 0.0 : f.dt;
        if (coarse >= 0) {
            const Row& c = rows[coarse];
            for (std::size_t k = 0; k < seeds.size(); ++k) {
                ref.tau[k] = richardson(c.tau[k], f.tau[k], ratio);
                ref.ke[k] = richardson(c.ke[k], f.ke[k], ratio);
                ref.loss[k] = richardson(c.loss[k], f.loss[k], ratio);
                ref.coll_rate[k] = richardson(c.coll_rate[k], f.coll_rate[k], ratio);
                ref.wall_rate[k] = richardson(c.wall_rate[k], f.wall_rate[k], ratio);
            }
            ref.cpu = f.cpu + c.cpu;
            ref.psps = kNaN;
        }
        rows.push_back(ref);
    }
    for (Row& r : rows) compare(r, ref);
    ref.tau_stat = mean_se(ref.tau);
    ref.ke_stat = mean_se(ref.ke);
    ref.loss_stat = mean_se(ref.loss);
    for (Row& r : rows)
        if (r.reference) {
            // the reference against itself: its own relative standard error
            r.tau_err_se = ref.tau_stat.se / ref.tau_stat.mean;
            r.ke_err_se = ref.ke_stat.se / ref.ke_stat.mean;
            r.loss_err_se = ref.loss_stat.se / ref.loss_stat.mean;
        }

    // the error that ranks the settings: tau where it is defined, else the kinetic energy at t_fix
    const bool use_tau = tau_defined;
    auto metric = [&](const Row& r) { return use_tau ? r.tau_err : r.loss_err; };
    auto metric_se = [&](const Row& r) { return use_tau ? r.tau_err_se : r.loss_err_se; };
    auto sane = [&](const Row& r) {
        return r.runs_ok == r.runs && r.finite && r.inside && (!use_tau || r.tau_reached == r.runs);
    };
    {
        std::vector<double> cost, err;
        for (const Row& r : rows) {
            const bool ok = !r.reference && sane(r);
            cost.push_back(ok ? r.cpu : kNaN);
            err.push_back(ok ? std::abs(metric(r)) : kNaN);
        }
        for (std::size_t i : pareto_front(cost, err)) rows[i].pareto = true;
    }

    // ---- output
    const fs::path out = options.out_dir.empty() ? fs::path("out") / base.name : fs::path(options.out_dir);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
        throw SceneError("--out " + out.string() + ": cannot create the output directory (" + ec.message() + ")");

    const std::size_t n_particles = [&] {
        for (const auto& rs : results)
            for (const Outcome& o : rs)
                if (o.error.empty()) return o.n;
        return std::size_t(0);
    }();
    std::printf("particlebox tradeoff: %s, %zu particles, %zu seeds (particles.seed %llu..%llu), t_max %g s, "
                "%d jobs\n",
                base.name.c_str(), n_particles, seeds.size(), (unsigned long long)seeds.front(),
                (unsigned long long)seeds.back(), t_max, jobs);
    const double ref_tau_rel_se = ref_tau_stat.se / ref_tau_stat.mean;
    if (use_ed)
        std::printf("reference: event-driven (%s)", reference_why.c_str());
    else if (coarse >= 0)
        std::printf("reference: Richardson extrapolation (first order) of %s, collision.iterations %d at dt = %g and "
                    "%g s (event-driven %s)",
                    to_string(ref_method), ref_iterations, ladder[ladder.size() - 2], ladder.back(),
                    reference_why.c_str());
    else
        std::printf("reference: the finest setting, %s, collision.iterations %d, dt = %g s (event-driven %s)",
                    to_string(ref_method), ref_iterations, ladder.back(), reference_why.c_str());
    if (tau_defined)
        std::printf("\n  mean tau = %.5g s, standard error %.3g s (%.2f %%) over %zu seeds\n", ref_tau_stat.mean,
                    ref_tau_stat.se, 100.0 * ref_tau_rel_se, ref_tau_stat.n);
    else if (u0_zero)
        std::printf("\n  tau undefined (the scene starts at rest): errors are of the energy lost by t_fix\n");
    else
        std::printf("\n  tau not reached by t_max in every reference run: errors are of the energy lost by t_fix\n");
    std::printf("  kinetic energy at t_fix = %.4g s: mean %.5g J, standard error %.2f %%; energy lost by then "
                "(E(0) - E(t_fix), E = KE + PE): mean %.5g J, standard error %.2f %%\n",
                t_fix, ref.ke_stat.mean, 100.0 * ref.ke_stat.se / std::abs(ref.ke_stat.mean), ref.loss_stat.mean,
                100.0 * ref.loss_stat.se / std::abs(ref.loss_stat.mean));
    if (!use_ed && coarse >= 0 && tau_defined) {
        const Row& f = rows[fine];
        const double corr = (ref_tau_stat.mean - f.tau_stat.mean) / ref_tau_stat.mean;
        std::printf("  Richardson correction to the finest run: %+.2f %% of tau%s\n", 100.0 * corr,
                    std::abs(corr) < ref_tau_rel_se ? " (smaller than the seed scatter: the extrapolation is mostly noise)"
                                                    : "");
    }
    std::string ladder_text;
    for (double dt : ladder) ladder_text += (ladder_text.empty() ? "" : ", ") + format("%g", dt);
    std::string it_text, m_text;
    for (int it : iterations) it_text += (it_text.empty() ? "" : ", ") + std::to_string(it);
    for (Integrator m : methods) m_text += (m_text.empty() ? "" : ", ") + std::string(to_string(m));
    std::printf("settings: %s x collision.iterations %s x dt %s s\n", m_text.c_str(), it_text.c_str(),
                ladder_text.c_str());
    if (!floor_note.empty()) std::printf("  %s\n", floor_note.c_str());
    if (!richardson_note.empty()) std::printf("  note: %s\n", richardson_note.c_str());

    // the table
    std::printf("\n%-17s %4s %9s %9s %8s %9s %7s %6s %7s %6s %8s %7s %7s %6s %s\n", "method", "iter", "dt (s)",
                "cpu s/run", "Mstep/s", use_tau ? "tau (s)" : "E lost (J)", "err %", "+-", "KE err%", "+-", "max ovl",
                "coll%", "wall%", "fast", "P");
    auto print_row = [&](const Row& r) {
        const std::string dt = r.method == "richardson" ? std::string("->0") : format("%.4g", r.dt);
        std::printf("%-17s %4s %9s %9s %8s %9s %s %s %s %s %8s %s %s %6lld %s%s\n", r.method.c_str(),
                    r.iterations ? std::to_string(r.iterations).c_str() : "-", dt.c_str(), num(r.cpu, "%.3g").c_str(),
                    num(r.psps / 1e6, "%.3g").c_str(),
                    num(use_tau ? r.tau_stat.mean : r.loss_stat.mean, use_tau ? "%.5g" : "%.4g").c_str(),
                    pct(metric(r)).c_str(), pct_abs(metric_se(r), 6).c_str(), pct(r.ke_err).c_str(),
                    pct_abs(r.ke_err_se, 6).c_str(), num(r.max_overlap, "%.2g").c_str(),
                    pct(r.coll_err).c_str(), pct(r.wall_err).c_str(), r.fast_steps, r.pareto ? "*" : "",
                    r.reference ? "  (reference)"
                                : (!sane(r) ? (r.runs_ok < r.runs ? "  (failed)"
                                                                   : (!r.finite || !r.inside ? "  (NaN or escaped)"
                                                                                             : "  (tau not reached)"))
                                            : ""));
    };
    for (const Row& r : rows)
        if (r.reference) print_row(r);
    std::vector<const Row*> sorted;
    for (const Row& r : rows)
        if (!r.reference) sorted.push_back(&r);
    std::stable_sort(sorted.begin(), sorted.end(), [](const Row* a, const Row* b) {
        if (a->method != b->method) return a->method < b->method;
        if (a->iterations != b->iterations) return a->iterations < b->iterations;
        return a->dt > b->dt;
    });
    for (const Row* r : sorted) print_row(*r);
    std::printf(
        "\nstatistics: single runs are chaotic, so each setting runs %zu seeds and every error compares the MEAN "
        "over them with the reference mean: err = mean/mean_ref - 1; +- is its standard error, "
        "sqrt(SE^2 + SE_ref^2)/mean_ref (runs of the same seed decorrelate before tau, so the means are "
        "independent samples). The reference's own standard error is given above.\n"
        "columns: cpu s/run = CPU seconds of one run; Mstep/s = million particle-steps per CPU second; %s; KE err = "
        "kinetic energy at t_fix = %.4g s; max ovl = largest overlap / smaller radius over the runs; coll%%, "
        "wall%% = pair impacts and wall hits per simulated second against the reference (negative: missed or merged "
        "impacts); fast = steps in which a particle moved more than the smallest radius (all seeds); P = on the "
        "Pareto front of cost against |err|.\n",
        seeds.size(), use_tau ? "err = error of the mean tau"
                : "err = error of the mean energy lost by t_fix, E(0) - E(t_fix) with E = KE + PE",
        t_fix);
    {
        // without smooth forces the three integrators are the same update (x += v dt)
        std::vector<std::string> same;
        for (std::size_t a = 0; a < rows.size(); ++a)
            for (std::size_t b = a + 1; b < rows.size(); ++b) {
                const Row &ra = rows[a], &rb = rows[b];
                if (ra.reference || rb.reference || ra.method == rb.method || ra.iterations != rb.iterations ||
                    ra.dt != rb.dt)
                    continue;
                auto bits = [](const std::vector<double>& x, const std::vector<double>& y) {
                    if (x.size() != y.size()) return false;
                    for (std::size_t k = 0; k < x.size(); ++k)
                        if (!(x[k] == y[k] || (std::isnan(x[k]) && std::isnan(y[k])))) return false;
                    return true;
                };
                if (bits(ra.tau, rb.tau) && bits(ra.ke, rb.ke) && bits(ra.coll_rate, rb.coll_rate)) {
                    const std::string pair = ra.method + " = " + rb.method;
                    if (std::find(same.begin(), same.end(), pair) == same.end()) same.push_back(pair);
                }
            }
        if (!same.empty()) {
            std::string list;
            for (const auto& p : same) list += (list.empty() ? "" : ", ") + p;
            std::printf("note: identical results for %s at equal iterations and dt (no smooth force differs "
                        "between them in this scene; costs differ only by timing noise)\n",
                        list.c_str());
        }
    }
    for (const Row& r : rows)
        if (!r.first_error.empty()) {
            std::printf("note: %s: %s\n", setting_name(r).c_str(), r.first_error.c_str());
            break;
        }

    // tradeoff.csv
    {
        std::string csv =
            "method,iterations,dt,reference,seeds,runs_ok,cpu_seconds_per_run,wall_seconds_per_run,"
            "particle_steps_per_cpu_second,tau_reached,tau_mean,tau_se,tau_err,tau_err_se,t_fix,ke_tfix_mean,"
            "ke_tfix_se,ke_err,ke_err_se,collision_rate,collision_rate_err,wall_hit_rate,wall_hit_rate_err,"
            "max_overlap,fast_steps,finite,inside,pareto,energy_lost_mean,energy_lost_err,energy_lost_err_se\n";
        for (const Row& r : rows)
            csv += format("%s,%d,%s,%d,%d,%d,%s,%s,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%lld,%d,%d,%d,%s,%s,%s\n",
                          r.method.c_str(), r.iterations, csvnum(r.dt).c_str(), int(r.reference), r.runs, r.runs_ok,
                          csvnum(r.cpu).c_str(), csvnum(r.wall).c_str(), csvnum(r.psps).c_str(), r.tau_reached,
                          csvnum(r.tau_stat.mean).c_str(), csvnum(r.tau_stat.se).c_str(), csvnum(r.tau_err).c_str(),
                          csvnum(r.tau_err_se).c_str(), csvnum(t_fix).c_str(), csvnum(r.ke_stat.mean).c_str(),
                          csvnum(r.ke_stat.se).c_str(), csvnum(r.ke_err).c_str(), csvnum(r.ke_err_se).c_str(),
                          csvnum(r.coll_mean).c_str(), csvnum(r.coll_err).c_str(), csvnum(r.wall_mean).c_str(),
                          csvnum(r.wall_err).c_str(), csvnum(r.max_overlap).c_str(), r.fast_steps, int(r.finite),
                          int(r.inside), int(r.pareto), csvnum(r.loss_stat.mean).c_str(), csvnum(r.loss_err).c_str(),
                          csvnum(r.loss_err_se).c_str());
        write_file_atomic((out / "tradeoff.csv").string(), csv);
    }
    std::vector<std::string> written = {(out / "tradeoff.csv").string()};
    write_plot(rows, use_tau, use_tau ? ref_tau_rel_se : ref.loss_stat.se / std::abs(ref.loss_stat.mean),
               format("%s: error against cost (%zu seeds, reference %s)", base.name.c_str(), seeds.size(),
                      use_ed ? "event-driven" : (coarse >= 0 ? "Richardson" : "finest")),
               out / "tradeoff.png", written);
    std::printf("wrote");
    for (const auto& w : written) std::printf("%s %s", &w == &written.front() ? "" : ";", w.c_str());
    std::printf("\n");

    // the recommendation
    const char* what = use_tau ? "tau" : "the energy lost by t_fix";
    std::vector<const Row*> candidates;
    for (const Row& r : rows)
        if (!r.reference && sane(r) && std::isfinite(metric(r))) candidates.push_back(&r);
    std::sort(candidates.begin(), candidates.end(), [](const Row* a, const Row* b) { return a->cpu < b->cpu; });
    auto describe = [&](const Row& r) {
        return format("%s (err %+.2f %% +- %.2f %%, %.3g CPU s/run%s)", setting_name(r).c_str(), 100.0 * metric(r),
                      100.0 * metric_se(r), r.cpu,
                      r.fast_steps > 0 ? format(", %lld fast steps", r.fast_steps).c_str() : "");
    };
    std::printf("recommendation (\"within X %%\": |err| + its standard error <= X, so the seed scatter cannot hide "
                "a larger error):\n");
    for (double tol : {0.01, 0.05}) {
        const Row* within = nullptr;
        const Row* consistent = nullptr;
        const Row* best = nullptr;
        for (const Row* r : candidates) {
            const double e = std::abs(metric(*r)), u = metric_se(*r);
            if (!within && std::isfinite(u) && e + u <= tol) within = r;
            if (!consistent && e <= tol) consistent = r;
            if (!best || e < std::abs(metric(*best))) best = r;
        }
        if (within) {
            std::printf("recommendation: %s within %g %%: %s\n", what, 100.0 * tol, describe(*within).c_str());
        } else if (consistent) {
            double min_u = std::numeric_limits<double>::infinity();
            for (const Row* r : candidates)
                if (std::isfinite(metric_se(*r))) min_u = std::min(min_u, metric_se(*r));
            std::printf("recommendation: %s within %g %%: none resolved with %zu seeds (the smallest standard error "
                        "is %.2f %%); cheapest with |err| <= %g %%: %s; best: %s; use more --seeds to decide\n",
                        what, 100.0 * tol, seeds.size(), 100.0 * min_u, 100.0 * tol, describe(*consistent).c_str(),
                        best ? describe(*best).c_str() : "-");
        } else {
            std::printf("recommendation: %s within %g %%: none; best: %s\n", what, 100.0 * tol,
                        best ? describe(*best).c_str() : "-");
        }
    }
    const double wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    std::size_t n_runs = 0;
    for (const auto& rs : results) n_runs += rs.size();
    std::printf("(%zu runs, %.1f s wall)\n", n_runs, wall_seconds);
    return 0;
}

}  // namespace pb
