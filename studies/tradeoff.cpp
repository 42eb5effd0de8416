// The trade-off study in named steps: the request checked, the reference
// chosen, the ladder run within the budget, the reference built, the rows
// compared with it, the Pareto front and the recommendation.
#include "studies/tradeoff.hpp"
#include "studies/tradeoff_runs.hpp"

#include "core/format.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace pb::studies {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Outcomes = std::vector<std::vector<TradeoffOutcome>>;

struct Combo {
    Integrator method;
    int iterations;
};

// The integrators and collision.iterations of the request, checked.
void check_request(const TradeoffRequest& request, TradeoffStudy& study) {
    if (request.seeds < 1) throw SceneError("--seeds: must be at least 1");
    const std::vector<std::string> names =
        request.methods.empty() ? std::vector<std::string>{"euler", "symplectic-euler", "velocity-verlet"}
                                : request.methods;
    for (const auto& name : names) {
        const auto m = enum_from_string<Integrator>(name);
        if (!m || *m == Integrator::EventDriven)
            throw SceneError("--methods " + name +
                             ": accepted euler | symplectic-euler | velocity-verlet (event-driven is the reference)");
        if (std::find(study.methods.begin(), study.methods.end(), *m) == study.methods.end())
            study.methods.push_back(*m);
    }
    study.iterations = request.iterations.empty() ? std::vector<int>{1, 10} : request.iterations;
    for (int it : study.iterations)
        if (it < 1) throw SceneError(format("--iterations %d: must be at least 1", it));
    std::sort(study.iterations.begin(), study.iterations.end());
    study.iterations.erase(std::unique(study.iterations.begin(), study.iterations.end()), study.iterations.end());
    for (double dt : request.dts)
        if (!(dt > 0.0) || !std::isfinite(dt)) throw SceneError(format("--dt %g: must be positive", dt));
    if (request.reference != "auto" && request.reference != "event-driven" && request.reference != "finest")
        throw SceneError("--reference " + request.reference + ": accepted auto | event-driven | finest");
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

// Event-driven where it is exact and practical (or asked for), and why.
void choose_reference(const Scene& base, const TradeoffRequest& request, TradeoffStudy& study) {
    const bool allowed = event_driven_allowed(base);
    if (request.reference == "event-driven") {
        if (!allowed)
            throw SceneError("--reference event-driven: the scene has velocity-dependent forces "
                             "(drag, lift or spin drag); use --reference finest");
        study.event_driven = true;
        study.reference_why = "asked for";
    } else if (request.reference == "auto" && allowed) {
        // a resting bed under gravity is a storm of tiny TC bounces for the event-driven
        // stepper (event_driven.hpp): too slow to be a practical reference
        const bool resting_bed = base.forces.gravity.squaredNorm() > 0.0 &&
                                 (base.explicit_particles.empty() ? base.particles.count
                                                                  : long(base.explicit_particles.size())) > 8;
        study.event_driven = !resting_bed;
        study.reference_why = study.event_driven
                                  ? "exact for this scene: no drag, lift or spin drag"
                                  : "not used: gravity with many particles forms resting contacts, which it handles slowly";
    } else {
        study.reference_why = allowed ? "not used (--reference finest)"
                                      : "not possible: the scene has drag, lift or spin drag";
    }
    for (int k = 0; k < request.seeds; ++k) study.seeds.push_back(base.particles.seed + std::uint64_t(k));
    // the event-driven reference is cheap (no step-size limit): more seeds shrink its standard error
    const int n_ref = request.reference_seeds > 0 ? request.reference_seeds : 4 * request.seeds;
    for (int k = 0; k < (study.event_driven ? n_ref : request.seeds); ++k)
        study.reference_seeds.push_back(base.particles.seed + std::uint64_t(k));
    // the combination whose two finest rungs make the Richardson reference
    study.reference_method = study.methods.front();
    if (std::find(study.methods.begin(), study.methods.end(), base.integrator.method) != study.methods.end())
        study.reference_method = base.integrator.method;
    study.reference_iterations = study.iterations.back();
}

// The CPU seconds rung k would add, per rung, from the first rung's runs:
// CPU seconds per particle-step and the simulated time a run lasts.
std::vector<double> rung_costs(const std::vector<double>& ladder, const std::vector<Combo>& combos,
                               const Outcomes& first, std::size_t first_combo_row, std::size_t seeds) {
    std::vector<double> cost(ladder.size(), 0.0);
    for (std::size_t k = 1; k < ladder.size(); ++k)
        for (std::size_t c = 0; c < combos.size(); ++c) {
            double cpu = 0.0, ps = 0.0, t_end = 0.0, n = 0.0;
            int ok = 0;
            for (const TradeoffOutcome& o : first[first_combo_row + c])
                if (o.error.empty()) cpu += o.cpu, ps += double(o.n) * double(o.steps), t_end += o.t_end,
                                     n = double(o.n), ++ok;
            if (ok == 0 || ps <= 0.0) continue;
            // at least 2e-8 s per particle-step: short coarse runs under-measure
            const double per_ps = std::max(cpu / ps, 2e-8);
            cost[k] += double(seeds) * n * (t_end / ok) / ladder[k] * per_ps;
        }
    return cost;
}

// Phase 1: the reference and the first rung (every rung of a given ladder);
// phase 2: the finer rungs of the default ladder the budget allows.
void run_ladder(const Scene& base, const TradeoffRequest& request, TradeoffStudy& study,
                std::vector<TradeoffSetting>& settings, Outcomes& results) {
    std::vector<Combo> combos;
    for (Integrator m : study.methods)
        for (int it : study.iterations) combos.push_back({m, it});
    const bool auto_ladder = request.dts.empty();
    std::vector<double> ladder = auto_ladder ? default_dt_ladder(8) : request.dts;
    std::sort(ladder.begin(), ladder.end(), std::greater<double>());
    ladder.erase(std::unique(ladder.begin(), ladder.end()), ladder.end());
    auto seeds_of = [&](const TradeoffSetting& st) -> const std::vector<std::uint64_t>& {
        return st.method == Integrator::EventDriven ? study.reference_seeds : study.seeds;
    };

    TradeoffSetting ed;
    ed.method = Integrator::EventDriven;
    ed.iterations = base.collision.iterations;
    // the event-driven stepper is exact between step ends; tau is interpolated
    // between them, so a step of 1 ms costs an error of at most 1 ms in tau
    ed.dt = std::min(1e-3, base.run.output_interval);
    if (study.event_driven) settings.push_back(ed);
    const std::size_t first_rungs = auto_ladder ? 1 : ladder.size();
    for (std::size_t k = 0; k < first_rungs; ++k)
        for (const Combo& c : combos) settings.push_back({c.method, c.iterations, ladder[k]});
    const auto phase1_start = std::chrono::steady_clock::now();
    results = run_settings(base, settings, seeds_of, study.jobs, request.cancel);
    const double phase1_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - phase1_start).count();

    std::size_t rungs_used = first_rungs;
    if (auto_ladder) {
        double spent = 0.0;
        for (const auto& rs : results)
            for (const TradeoffOutcome& o : rs) spent += o.cpu;
        const std::vector<double> cost =
            rung_costs(ladder, combos, results, study.event_driven ? 1 : 0, study.seeds.size());
        // the parallelism actually had (other load on the machine takes cores)
        const double parallel =
            std::clamp(phase1_wall > 0.0 ? spent / phase1_wall : double(study.jobs), 1.0, double(study.jobs));
        double planned = spent;
        std::size_t k = 1;
        for (; k < ladder.size(); ++k) {
            const bool need = k < 2;  // two rungs at least (Richardson needs two)
            if (!need && (planned + cost[k]) / parallel > request.budget) break;
            planned += cost[k];
        }
        rungs_used = k;
        if (k < ladder.size())
            study.floor_note = format("ladder floor %g s: the next rung (%g s) would add about %.0f s of wall time "
                                      "(%.0f CPU s on %.1f effective cores; --budget %g s; --dt to choose the ladder)",
                                      ladder[k - 1], ladder[k], cost[k] / parallel, cost[k], parallel, request.budget);
        std::vector<TradeoffSetting> phase2;
        for (std::size_t r = 1; r < rungs_used; ++r)
            for (const Combo& c : combos) phase2.push_back({c.method, c.iterations, ladder[r]});
        if (!phase2.empty()) {
            Outcomes more = run_settings(base, phase2, seeds_of, study.jobs, request.cancel);
            settings.insert(settings.end(), phase2.begin(), phase2.end());
            results.insert(results.end(), more.begin(), more.end());
        }
    }
    ladder.resize(rungs_used);
    study.ladder = ladder;
}

int find_setting(const std::vector<TradeoffSetting>& settings, Integrator m, int it, double dt) {
    for (std::size_t s = 0; s < settings.size(); ++s)
        if (settings[s].method == m && settings[s].iterations == it && settings[s].dt == dt) return int(s);
    return -1;
}

// The two finest rungs of the reference combination; Richardson needs both in
// the asymptotic range: when they disagree by more than half, the
// extrapolation is not to be trusted (it can even change sign); then the
// finest alone is the reference and the errors of the finest rungs are lower bounds.
void find_richardson_rungs(const std::vector<TradeoffSetting>& settings, const Outcomes& results,
                           TradeoffStudy& study) {
    if (study.event_driven) return;
    const auto& ladder = study.ladder;
    study.fine = find_setting(settings, study.reference_method, study.reference_iterations, ladder.back());
    if (ladder.size() < 2) return;
    study.coarse =
        find_setting(settings, study.reference_method, study.reference_iterations, ladder[ladder.size() - 2]);
    auto mean_of = [&](const std::vector<TradeoffOutcome>& rs, bool energy) {
        std::vector<double> v;
        for (const TradeoffOutcome& o : rs) {
            if (!o.error.empty()) continue;
            if (!energy) v.push_back(o.tau ? *o.tau : kNaN);
            else if (!o.energy.empty()) v.push_back(o.energy.front() - o.energy.back());
        }
        return summarize(v).mean;
    };
    for (bool energy : {false, true}) {
        const double f = mean_of(results[study.fine], energy), c = mean_of(results[study.coarse], energy);
        if (std::isfinite(f) && std::isfinite(c) && std::abs(f - c) > 0.5 * std::abs(f)) {
            study.richardson_note = format("the two finest rungs disagree by %.0f %% (%s): not in the asymptotic "
                                           "range, so no Richardson extrapolation; the finest setting is the "
                                           "reference and its neighbours' errors are lower bounds",
                                           100.0 * std::abs(f - c) / std::abs(f), energy ? "energy lost" : "tau");
            study.coarse = -1;
            return;
        }
    }
}

// The reference's tau per seed decides whether tau is defined, and t_fix.
void choose_metric(const Outcomes& results, TradeoffStudy& study, double t_max) {
    auto tau_of = [&](const std::vector<TradeoffOutcome>& rs) {
        std::vector<double> v;
        for (const TradeoffOutcome& o : rs) v.push_back(o.error.empty() && o.tau ? *o.tau : kNaN);
        return v;
    };
    std::vector<double> ref_tau;
    if (study.event_driven) {
        ref_tau = tau_of(results[0]);
    } else {
        ref_tau = tau_of(results[study.fine]);
        if (study.coarse >= 0) {
            const std::vector<double> c = tau_of(results[study.coarse]);
            const double ratio = study.ladder[study.ladder.size() - 2] / study.ladder.back();
            for (std::size_t k = 0; k < ref_tau.size(); ++k) ref_tau[k] = richardson(c[k], ref_tau[k], ratio);
        }
    }
    for (const auto& rs : results)
        for (const TradeoffOutcome& o : rs)
            if (o.error.empty() && o.u_initial == 0.0) study.u0_zero = true;
    study.ref_tau = summarize(ref_tau);
    study.tau_defined = !study.u0_zero && study.ref_tau.n == ref_tau.size();
    study.use_tau = study.tau_defined;
    study.t_max = t_max;
    study.t_fix = study.tau_defined ? std::min(0.5 * study.ref_tau.mean, 0.5 * t_max) : 0.5 * t_max;
}

}  // namespace

TradeoffStudy run_tradeoff(const Scene& base, const TradeoffRequest& request) {
    TradeoffStudy study;
    study.scene_name = base.name;
    study.jobs = request.jobs > 0 ? request.jobs : int(std::max(1u, std::thread::hardware_concurrency()));
    check_request(request, study);
    choose_reference(base, request, study);
    std::vector<TradeoffSetting> settings;
    Outcomes results;
    run_ladder(base, request, study, settings, results);
    find_richardson_rungs(settings, results, study);
    choose_metric(results, study, base.run.t_max);
    build_rows(settings, results, study);
    rank_and_recommend(study);
    for (const auto& rs : results) {
        study.run_count += rs.size();
        for (const TradeoffOutcome& o : rs)
            if (o.error.empty() && study.particles == 0) study.particles = o.n;
    }
    return study;
}

std::vector<double> default_dt_ladder(int rungs) {
    std::vector<double> out;
    double dt = 4e-3;
    for (int k = 0; k < rungs; ++k, dt /= 4.0) out.push_back(dt);
    return out;
}

}  // namespace pb::studies
