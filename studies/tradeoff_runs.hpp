// The trade-off's runs and their aggregation into table rows (used by
// studies/tradeoff.cpp; public for tests).
#pragma once

#include "studies/tradeoff.hpp"

#include <functional>

namespace pb::studies {

struct TradeoffSetting {
    Integrator method = Integrator::SymplecticEuler;
    int iterations = 10;
    double dt = 1e-4;  // s
};

// What one run (one setting, one seed) measured.
struct TradeoffOutcome {
    std::string error;  // non-empty: the run could not be made
    std::optional<double> tau;
    double u_initial = 0.0, t_end = 0.0, cpu = 0.0, wall = 0.0, max_overlap = 0.0;
    long long steps = 0, collisions = 0, wall_hits = 0, fast_steps = 0;
    bool finite = true, inside = true;
    std::size_t n = 0;
    std::vector<double> t, ke, energy;  // kinetic and mechanical (KE + PE) energy at the samples
};

TradeoffOutcome run_setting(const Scene& base, const TradeoffSetting& setting, std::uint64_t seed,
                            const Cancellation* cancel);

// Every (setting, seed) run on the executor, event-driven first, then finest
// dt first (the longest runs start first). seeds_of(setting) gives the seeds.
std::vector<std::vector<TradeoffOutcome>> run_settings(
    const Scene& base, const std::vector<TradeoffSetting>& settings,
    const std::function<const std::vector<std::uint64_t>&(const TradeoffSetting&)>& seeds_of, int jobs,
    const Cancellation* cancel);

// A setting's row from its runs; t_fix is where kinetic energy and energy lost are read.
TradeoffRow aggregate(const std::string& method, const TradeoffSetting& setting, bool time_stepped,
                      const std::vector<TradeoffOutcome>& runs, double t_fix);

// The row's errors against the reference row, and its own means.
void compare(TradeoffRow& row, const TradeoffRow& ref);

// The rows of every setting and the reference row, compared with it
// (study.rows, study.ref); needs the reference chosen and t_fix.
void build_rows(const std::vector<TradeoffSetting>& settings, const std::vector<std::vector<TradeoffOutcome>>& results,
                TradeoffStudy& study);

// The Pareto front of cost against |error|, the methods with identical
// results, and the recommendations for 1 % and 5 %.
void rank_and_recommend(TradeoffStudy& study);

}  // namespace pb::studies
