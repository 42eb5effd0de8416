#include "studies/tradeoff_runs.hpp"

#include "studies/run.hpp"

#include "core/boundary.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <cmath>

namespace pb::studies {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Every centre in the box and, on a walled axis, no deeper into a wall than
// round-off (the report's wall rule lets centres come within r of it).
bool inside_box(const State& s, const Scene& scene) {
    const BoundaryModel boundary(scene);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& x = s.position[i];
        if (!boundary.inside(x)) return false;
        const double r = boundary.report_walls() ? 0.0 : s.radius[i];
        Vec2 at_contact = x;
        boundary.clamp_to_walls(at_contact, r);
        if ((at_contact - x).lpNorm<Eigen::Infinity>() > 1e-9 * r + 1e-12) return false;
    }
    return true;
}

bool all_finite(const State& s) {
    for (std::size_t i = 0; i < s.size(); ++i)
        if (!s.position[i].allFinite() || !s.velocity[i].allFinite() || !std::isfinite(s.omega[i])) return false;
    return true;
}

}  // namespace

TradeoffOutcome run_setting(const Scene& base, const TradeoffSetting& st, std::uint64_t seed,
                            const Cancellation* cancel) {
    TradeoffOutcome out;
    try {
        Scene sc = base;
        sc.particles.seed = seed;
        sc.integrator.method = st.method;
        sc.integrator.dt = st.dt;
        sc.collision.iterations = st.iterations;
        validate_scene(sc);
        RunRequest request;
        request.threads = 1;
        request.cancel = cancel;
        const RunRecord run = run_scene(sc, request);
        if (run.result.interrupted) {
            out.error = "interrupted";
            return out;
        }
        out.n = run.particles;
        for (const Sample& s : run.samples) {
            out.t.push_back(s.t);
            out.ke.push_back(s.kinetic.total());
            out.energy.push_back(s.kinetic.total() + s.potential);
        }
        out.cpu = run.cpu_seconds;
        out.wall = run.wall_seconds;
        out.tau = run.result.tau;
        out.u_initial = run.result.u_initial;
        out.t_end = run.result.t_end;
        out.steps = run.result.steps;
        out.collisions = run.counters.collisions;
        out.wall_hits = run.counters.wall_hits;
        out.fast_steps = run.counters.fast_steps;
        out.max_overlap = run.counters.max_overlap;
        out.finite = all_finite(run.final_state);
        out.inside = inside_box(run.final_state, sc);
    } catch (const std::exception& e) {
        out.error = e.what();
    }
    return out;
}

std::vector<std::vector<TradeoffOutcome>> run_settings(
    const Scene& base, const std::vector<TradeoffSetting>& settings,
    const std::function<const std::vector<std::uint64_t>&(const TradeoffSetting&)>& seeds_of, int jobs,
    const Cancellation* cancel) {
    std::vector<std::vector<TradeoffOutcome>> results(settings.size());
    std::vector<std::pair<std::size_t, std::size_t>> tasks;
    for (std::size_t s = 0; s < settings.size(); ++s) {
        results[s].resize(seeds_of(settings[s]).size());
        for (std::size_t k = 0; k < results[s].size(); ++k) tasks.emplace_back(s, k);
    }
    // event-driven cost is not a number of steps; put it first, then finest dt first
    std::stable_sort(tasks.begin(), tasks.end(), [&](const auto& a, const auto& b) {
        const auto key = [&](const TradeoffSetting& st) {
            return st.method == Integrator::EventDriven ? -1.0 : st.dt;
        };
        return key(settings[a.first]) < key(settings[b.first]);
    });
    Executor(jobs, cancel).run(tasks.size(), [&](std::size_t i) {
        const auto [s, k] = tasks[i];
        results[s][k] = run_setting(base, settings[s], seeds_of(settings[s])[k], cancel);
    });
    if (cancel && cancel->cancelled()) throw StudyInterrupted("the trade-off was interrupted");
    return results;
}

TradeoffRow aggregate(const std::string& method, const TradeoffSetting& st, bool time_stepped,
                      const std::vector<TradeoffOutcome>& runs, double t_fix) {
    TradeoffRow row;
    row.method = method;
    row.iterations = time_stepped ? st.iterations : 0;
    row.dt = st.dt;
    row.time_stepped = time_stepped;
    row.integrator = st.method;
    row.runs = int(runs.size());
    double cpu = 0.0, wall = 0.0, psteps = 0.0;
    for (const TradeoffOutcome& o : runs) {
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

namespace {

// Relative error of the mean of x against the mean of ref, and its standard
// error sqrt(SE_x^2 + SE_ref^2) / mean_ref. The runs are chaotic: a run and the
// reference run of the same seed decorrelate long before tau (measured: the
// per-seed differences scatter as much at dt = 1.6e-5 as at 4e-3), so the two
// means are treated as independent samples; pairing by seed would gain nothing.
void relative_error(const std::vector<double>& x, const std::vector<double>& ref, double& err, double& se) {
    const Summary mx = summarize(x), mr = summarize(ref);
    err = se = kNaN;
    if (mx.n == 0 || mr.n == 0 || mr.mean == 0.0) return;
    err = mx.mean / mr.mean - 1.0;
    const double sx = mx.n >= 2 ? mx.se : kNaN;
    const double sr = mr.n >= 2 ? mr.se : 0.0;
    se = std::sqrt(sx * sx + sr * sr) / std::abs(mr.mean);
}

}  // namespace

void compare(TradeoffRow& row, const TradeoffRow& ref) {
    relative_error(row.tau, ref.tau, row.tau_err, row.tau_err_se);
    relative_error(row.ke, ref.ke, row.ke_err, row.ke_err_se);
    relative_error(row.loss, ref.loss, row.loss_err, row.loss_err_se);
    double unused = 0.0;
    relative_error(row.coll_rate, ref.coll_rate, row.coll_err, unused);
    relative_error(row.wall_rate, ref.wall_rate, row.wall_err, unused);
    row.tau_stat = summarize(row.tau);
    row.ke_stat = summarize(row.ke);
    row.loss_stat = summarize(row.loss);
    row.coll_mean = summarize(row.coll_rate).mean;
    row.wall_mean = summarize(row.wall_rate).mean;
}

}  // namespace pb::studies
