// The trade-off's table: rows against the reference, the Pareto front, the
// recommendation and tradeoff.csv.
#include "studies/tradeoff.hpp"
#include "studies/tradeoff_runs.hpp"

#include "core/format.hpp"

#include <algorithm>
#include <cmath>

namespace pb::studies {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void build_rows(const std::vector<TradeoffSetting>& settings, const std::vector<std::vector<TradeoffOutcome>>& results,
                TradeoffStudy& study) {
    auto& rows = study.rows;
    for (std::size_t s = 0; s < settings.size(); ++s) {
        const bool ts = settings[s].method != Integrator::EventDriven;
        rows.push_back(aggregate(to_string(settings[s].method), settings[s], ts, results[s], study.t_fix));
        if (!ts) rows.back().reference = true;
    }
    TradeoffRow& ref = study.ref;
    if (study.event_driven) {
        ref = rows[0];
    } else {
        const TradeoffRow& f = rows[study.fine];
        ref = f;
        ref.method = study.coarse >= 0 ? "richardson" : "finest";
        ref.time_stepped = false;
        ref.reference = true;
        ref.dt = study.coarse >= 0 ? 0.0 : f.dt;
        if (study.coarse >= 0) {
            const TradeoffRow& c = rows[study.coarse];
            const double ratio = study.ladder[study.ladder.size() - 2] / study.ladder.back();
            for (std::size_t k = 0; k < study.seeds.size(); ++k) {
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
    for (TradeoffRow& r : rows) compare(r, ref);
    ref.tau_stat = summarize(ref.tau);
    ref.ke_stat = summarize(ref.ke);
    ref.loss_stat = summarize(ref.loss);
    for (TradeoffRow& r : rows)
        if (r.reference) {
            // the reference against itself: its own relative standard error
            r.tau_err_se = ref.tau_stat.se / ref.tau_stat.mean;
            r.ke_err_se = ref.ke_stat.se / ref.ke_stat.mean;
            r.loss_err_se = ref.loss_stat.se / ref.loss_stat.mean;
        }
}

namespace {

void mark_pareto(TradeoffStudy& study) {
    std::vector<double> cost, err;
    for (const TradeoffRow& r : study.rows) {
        const bool ok = !r.reference && study.sane(r);
        cost.push_back(ok ? r.cpu : kNaN);
        err.push_back(ok ? std::abs(study.metric(r)) : kNaN);
    }
    for (std::size_t i : pareto_front(cost, err)) study.rows[i].pareto = true;
}

// Without smooth forces the three integrators are the same update (x += v dt).
void find_identical(TradeoffStudy& study) {
    const auto& rows = study.rows;
    auto bits = [](const std::vector<double>& x, const std::vector<double>& y) {
        if (x.size() != y.size()) return false;
        for (std::size_t k = 0; k < x.size(); ++k)
            if (!(x[k] == y[k] || (std::isnan(x[k]) && std::isnan(y[k])))) return false;
        return true;
    };
    for (std::size_t a = 0; a < rows.size(); ++a)
        for (std::size_t b = a + 1; b < rows.size(); ++b) {
            const TradeoffRow &ra = rows[a], &rb = rows[b];
            if (ra.reference || rb.reference || ra.method == rb.method || ra.iterations != rb.iterations ||
                ra.dt != rb.dt)
                continue;
            if (bits(ra.tau, rb.tau) && bits(ra.ke, rb.ke) && bits(ra.coll_rate, rb.coll_rate)) {
                const std::string pair = ra.method + " = " + rb.method;
                if (std::find(study.identical.begin(), study.identical.end(), pair) == study.identical.end())
                    study.identical.push_back(pair);
            }
        }
}

void recommend(TradeoffStudy& study) {
    std::vector<int> candidates;
    for (std::size_t i = 0; i < study.rows.size(); ++i) {
        const TradeoffRow& r = study.rows[i];
        if (!r.reference && study.sane(r) && std::isfinite(study.metric(r))) candidates.push_back(int(i));
    }
    std::sort(candidates.begin(), candidates.end(),
              [&](int a, int b) { return study.rows[a].cpu < study.rows[b].cpu; });
    for (double tol : {0.01, 0.05}) {
        Recommendation rec;
        rec.tolerance = tol;
        for (int i : candidates) {
            const TradeoffRow& r = study.rows[i];
            const double e = std::abs(study.metric(r)), u = study.metric_se(r);
            if (rec.within < 0 && std::isfinite(u) && e + u <= tol) rec.within = i;
            if (rec.consistent < 0 && e <= tol) rec.consistent = i;
            if (rec.best < 0 || e < std::abs(study.metric(study.rows[rec.best]))) rec.best = i;
            if (std::isfinite(u)) rec.smallest_se = std::min(rec.smallest_se, u);
        }
        study.recommendations.push_back(rec);
    }
}

std::string csvnum(double v) { return std::isfinite(v) ? format("%.9g", v) : std::string(""); }

}  // namespace

void rank_and_recommend(TradeoffStudy& study) {
    mark_pareto(study);
    find_identical(study);
    recommend(study);
}

std::string setting_name(const TradeoffRow& r) {
    if (!r.time_stepped) return r.method;
    return format("%s, collision.iterations %d, integrator.dt %g s", r.method.c_str(), r.iterations, r.dt);
}

std::string tradeoff_csv(const TradeoffStudy& study) {
    std::string csv =
        "method,iterations,dt,reference,seeds,runs_ok,cpu_seconds_per_run,wall_seconds_per_run,"
        "particle_steps_per_cpu_second,tau_reached,tau_mean,tau_se,tau_err,tau_err_se,t_fix,ke_tfix_mean,"
        "ke_tfix_se,ke_err,ke_err_se,collision_rate,collision_rate_err,wall_hit_rate,wall_hit_rate_err,"
        "max_overlap,fast_steps,finite,inside,pareto,energy_lost_mean,energy_lost_err,energy_lost_err_se\n";
    for (const TradeoffRow& r : study.rows)
        csv += format("%s,%d,%s,%d,%d,%d,%s,%s,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%lld,%d,%d,%d,%s,%s,%s\n",
                      r.method.c_str(), r.iterations, csvnum(r.dt).c_str(), int(r.reference), r.runs, r.runs_ok,
                      csvnum(r.cpu).c_str(), csvnum(r.wall).c_str(), csvnum(r.psps).c_str(), r.tau_reached,
                      csvnum(r.tau_stat.mean).c_str(), csvnum(r.tau_stat.se).c_str(), csvnum(r.tau_err).c_str(),
                      csvnum(r.tau_err_se).c_str(), csvnum(study.t_fix).c_str(), csvnum(r.ke_stat.mean).c_str(),
                      csvnum(r.ke_stat.se).c_str(), csvnum(r.ke_err).c_str(), csvnum(r.ke_err_se).c_str(),
                      csvnum(r.coll_mean).c_str(), csvnum(r.coll_err).c_str(), csvnum(r.wall_mean).c_str(),
                      csvnum(r.wall_err).c_str(), csvnum(r.max_overlap).c_str(), r.fast_steps, int(r.finite),
                      int(r.inside), int(r.pareto), csvnum(r.loss_stat.mean).c_str(), csvnum(r.loss_err).c_str(),
                      csvnum(r.loss_err_se).c_str());
    return csv;
}

}  // namespace pb::studies
