// The speed/accuracy trade-off (docs/accuracy.md): a scene over a ladder of
// integrator settings (integrator.method x collision.iterations x
// integrator.dt), K seeds each, against a reference -- the event-driven
// integrator where the scene allows it (exact without velocity-dependent
// forces), else a Richardson extrapolation (first order) of the two finest dt
// of one time-stepped combination. Runs are chaotic (35 particles, hundreds of
// impacts before tau), so every error is that of the mean over the K seeds
// against the reference mean, with its standard error beside it.
//
// Runs execute on the studies executor, each Simulation on one thread; cost is
// the thread's CPU time, so other load on the machine inflates wall time but
// not the cost column.
#pragma once

#include "studies/executor.hpp"
#include "studies/statistics.hpp"

#include "core/scene.hpp"

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace pb::studies {

// Thrown when a study's cancellation stopped it before its end: nothing is written.
struct StudyInterrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct TradeoffRequest {
    int seeds = 4;                       // K runs per setting (particles.seed, +1, ...)
    std::vector<double> dts;             // empty: 4e-3 down by 4x to a floor set by budget
    std::vector<std::string> methods;    // empty: euler, symplectic-euler, velocity-verlet
    std::vector<int> iterations;         // collision.iterations (empty: 1, 10)
    int jobs = 0;                        // runs at a time (<= 0: all cores)
    double budget = 40.0;                // s of wall time the default ladder aims at
    std::string reference = "auto";      // auto | event-driven | finest
    int reference_seeds = 0;             // event-driven reference runs (0: 4 x seeds)
    const Cancellation* cancel = nullptr;
};

// One line of the table: a setting or a reference, aggregated over the seeds.
struct TradeoffRow {
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    std::string method;     // integrator name, or "event-driven" / "richardson" / "finest" for a reference
    int iterations = 0;     // 0: not applicable
    double dt = kNaN;       // s; 0 for the Richardson reference (dt -> 0)
    bool reference = false;
    bool time_stepped = true;
    Integrator integrator = Integrator::SymplecticEuler;
    int runs = 0, runs_ok = 0, tau_reached = 0;
    bool finite = true, inside = true;
    double cpu = kNaN, wall = kNaN, psps = kNaN;  // per run, s; particle-steps per CPU second
    std::vector<double> tau, ke, loss, coll_rate, wall_rate;  // per seed (NaN: missing); loss = E(0) - E(t_fix)
    Summary tau_stat{}, ke_stat{}, loss_stat{};
    double tau_err = kNaN, tau_err_se = kNaN, ke_err = kNaN, ke_err_se = kNaN, loss_err = kNaN, loss_err_se = kNaN;
    double coll_err = kNaN, wall_err = kNaN, coll_mean = kNaN, wall_mean = kNaN;
    double max_overlap = 0.0;
    long long fast_steps = 0;
    bool pareto = false;
    std::string first_error;
};

// The cheapest setting for one tolerance ("within X %": |err| + its standard
// error <= X, so the seed scatter cannot hide a larger error). Row indices, -1: none.
struct Recommendation {
    double tolerance = 0.0;  // relative, 0.01 = 1 %
    int within = -1;         // resolved within the tolerance
    int consistent = -1;     // |err| <= tolerance but not resolved
    int best = -1;           // the smallest |err|
    double smallest_se = std::numeric_limits<double>::infinity();
};

struct TradeoffStudy {
    std::string scene_name;
    std::size_t particles = 0;
    std::vector<std::uint64_t> seeds, reference_seeds;
    int jobs = 1;
    std::vector<Integrator> methods;
    std::vector<int> iterations;
    std::vector<double> ladder;          // the dt used, coarsest first
    std::string floor_note, richardson_note;

    // the reference
    bool event_driven = false;           // else Richardson (coarse >= 0) or the finest setting
    std::string reference_why;
    Integrator reference_method = Integrator::SymplecticEuler;
    int reference_iterations = 0;
    int fine = -1, coarse = -1;          // rows of the two finest rungs (Richardson)
    TradeoffRow ref;
    Summary ref_tau{};

    bool u0_zero = false, tau_defined = false;
    bool use_tau = false;                // the error that ranks: tau, else the energy lost by t_fix
    double t_max = 0.0, t_fix = 0.0;     // s

    std::vector<TradeoffRow> rows;       // the settings and the reference(s)
    std::vector<std::string> identical;  // "a = b": methods with identical results
    std::vector<Recommendation> recommendations;  // 1 %, 5 %
    std::size_t run_count = 0;

    double metric(const TradeoffRow& r) const { return use_tau ? r.tau_err : r.loss_err; }
    double metric_se(const TradeoffRow& r) const { return use_tau ? r.tau_err_se : r.loss_err_se; }
    // every run finished, finite, inside the box (and reached tau where it ranks)
    bool sane(const TradeoffRow& r) const {
        return r.runs_ok == r.runs && r.finite && r.inside && (!use_tau || r.tau_reached == r.runs);
    }
};

// Runs the study; throws SceneError for a bad request, StudyInterrupted when cancelled.
TradeoffStudy run_tradeoff(const Scene& base, const TradeoffRequest& request);

// tradeoff.csv: one line per row.
std::string tradeoff_csv(const TradeoffStudy& study);

// "method, collision.iterations N, integrator.dt D s", or a reference's name.
std::string setting_name(const TradeoffRow& row);

// The default ladder: 4e-3 s down by factors of 4, `rungs` of them.
std::vector<double> default_dt_ladder(int rungs);

}  // namespace pb::studies
