// particlebox tradeoff: the options and the printing around the studies
// library's trade-off (studies/tradeoff.hpp, docs/accuracy.md): the table,
// the notes, tradeoff.csv, tradeoff.png and the recommendation.
#include "commands.hpp"
#include "signals.hpp"
#include "study_figures.hpp"

#include "studies/output_files.hpp"
#include "studies/run_directory.hpp"
#include "studies/tradeoff.hpp"

#include "core/format.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace pb {

namespace {

namespace fs = std::filesystem;

std::string pct(double v, int width = 7) {
    if (!std::isfinite(v)) return format("%*s", width, "-");
    return format("%+*.2f", width, 100.0 * v);
}
std::string pct_abs(double v, int width = 5) {
    if (!std::isfinite(v)) return format("%*s", width, "-");
    return format("%*.2f", width, 100.0 * v);
}
std::string num(double v, const char* fmt = "%.4g") { return std::isfinite(v) ? format(fmt, v) : std::string("-"); }

// The reference, the ladder, the table and the notes.
void print_table(const studies::TradeoffStudy& study) {
    const auto& seeds = study.seeds;
    const auto& rows = study.rows;
    const auto& ref = study.ref;
    const auto& ladder = study.ladder;
    const bool use_tau = study.use_tau;
    const double ref_tau_rel_se = study.ref_tau.se / study.ref_tau.mean;
    std::printf("particlebox tradeoff: %s, %zu particles, %zu seeds (particles.seed %llu..%llu), t_max %g s, "
                "%d jobs\n",
                study.scene_name.c_str(), study.particles, seeds.size(), (unsigned long long)seeds.front(),
                (unsigned long long)seeds.back(), study.t_max, study.jobs);
        if (study.event_driven)
        std::printf("reference: event-driven (%s)", study.reference_why.c_str());
    else if (study.coarse >= 0)
        std::printf("reference: Richardson extrapolation (first order) of %s, collision.iterations %d at dt = %g and "
                    "%g s (event-driven %s)",
                    to_string(study.reference_method), study.reference_iterations, ladder[ladder.size() - 2],
                    ladder.back(), study.reference_why.c_str());
    else
        std::printf("reference: the finest setting, %s, collision.iterations %d, dt = %g s (event-driven %s)",
                    to_string(study.reference_method), study.reference_iterations, ladder.back(),
                    study.reference_why.c_str());
    if (study.tau_defined)
        std::printf("\n  mean tau = %.5g s, standard error %.3g s (%.2f %%) over %zu seeds\n", study.ref_tau.mean,
                    study.ref_tau.se, 100.0 * ref_tau_rel_se, study.ref_tau.n);
    else if (study.u0_zero)
        std::printf("\n  tau undefined (the scene starts at rest): errors are of the energy lost by t_fix\n");
    else
        std::printf("\n  tau not reached by t_max in every reference run: errors are of the energy lost by t_fix\n");
    std::printf("  kinetic energy at t_fix = %.4g s: mean %.5g J, standard error %.2f %%; energy lost by then "
                "(E(0) - E(t_fix), E = KE + PE): mean %.5g J, standard error %.2f %%\n",
                study.t_fix, ref.ke_stat.mean, 100.0 * ref.ke_stat.se / std::abs(ref.ke_stat.mean), ref.loss_stat.mean,
                100.0 * ref.loss_stat.se / std::abs(ref.loss_stat.mean));
    if (!study.event_driven && study.coarse >= 0 && study.tau_defined) {
        const studies::TradeoffRow& f = rows[study.fine];
        const double corr = (study.ref_tau.mean - f.tau_stat.mean) / study.ref_tau.mean;
        std::printf("  Richardson correction to the finest run: %+.2f %% of tau%s\n", 100.0 * corr,
                    std::abs(corr) < ref_tau_rel_se ? " (smaller than the seed scatter: the extrapolation is mostly noise)"
                                                    : "");
    }
    std::string ladder_text;
    for (double dt : ladder) ladder_text += (ladder_text.empty() ? "" : ", ") + format("%g", dt);
    std::string it_text, m_text;
    for (int it : study.iterations) it_text += (it_text.empty() ? "" : ", ") + std::to_string(it);
    for (Integrator m : study.methods) m_text += (m_text.empty() ? "" : ", ") + std::string(to_string(m));
    std::printf("settings: %s x collision.iterations %s x dt %s s\n", m_text.c_str(), it_text.c_str(),
                ladder_text.c_str());
    if (!study.floor_note.empty()) std::printf("  %s\n", study.floor_note.c_str());
    if (!study.richardson_note.empty()) std::printf("  note: %s\n", study.richardson_note.c_str());

    // the table
    std::printf("\n%-17s %4s %9s %9s %8s %9s %7s %6s %7s %6s %8s %7s %7s %6s %s\n", "method", "iter", "dt (s)",
                "cpu s/run", "Mstep/s", use_tau ? "tau (s)" : "E lost (J)", "err %", "+-", "KE err%", "+-", "max ovl",
                "coll%", "wall%", "fast", "P");
    auto print_row = [&](const studies::TradeoffRow& r) {
        const std::string dt = r.method == "richardson" ? std::string("->0") : format("%.4g", r.dt);
        std::printf("%-17s %4s %9s %9s %8s %9s %s %s %s %s %8s %s %s %6lld %s%s\n", r.method.c_str(),
                    r.iterations ? std::to_string(r.iterations).c_str() : "-", dt.c_str(), num(r.cpu, "%.3g").c_str(),
                    num(r.psps / 1e6, "%.3g").c_str(),
                    num(use_tau ? r.tau_stat.mean : r.loss_stat.mean, use_tau ? "%.5g" : "%.4g").c_str(),
                    pct(study.metric(r)).c_str(), pct_abs(study.metric_se(r), 6).c_str(), pct(r.ke_err).c_str(),
                    pct_abs(r.ke_err_se, 6).c_str(), num(r.max_overlap, "%.2g").c_str(),
                    pct(r.coll_err).c_str(), pct(r.wall_err).c_str(), r.fast_steps, r.pareto ? "*" : "",
                    r.reference ? "  (reference)"
                                : (!study.sane(r) ? (r.runs_ok < r.runs ? "  (failed)"
                                                                   : (!r.finite || !r.inside ? "  (NaN or escaped)"
                                                                                             : "  (tau not reached)"))
                                            : ""));
    };
    for (const studies::TradeoffRow& r : rows)
        if (r.reference) print_row(r);
    std::vector<const studies::TradeoffRow*> sorted;
    for (const studies::TradeoffRow& r : rows)
        if (!r.reference) sorted.push_back(&r);
    std::stable_sort(sorted.begin(), sorted.end(), [](const studies::TradeoffRow* a, const studies::TradeoffRow* b) {
        if (a->method != b->method) return a->method < b->method;
        if (a->iterations != b->iterations) return a->iterations < b->iterations;
        return a->dt > b->dt;
    });
    for (const studies::TradeoffRow* r : sorted) print_row(*r);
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
        study.t_fix);
    if (!study.identical.empty()) {
        std::string list;
        for (const auto& p : study.identical) list += (list.empty() ? "" : ", ") + p;
        std::printf("note: identical results for %s at equal iterations and dt (no smooth force differs "
                    "between them in this scene; costs differ only by timing noise)\n",
                    list.c_str());
    }
    for (const studies::TradeoffRow& r : rows)
        if (!r.first_error.empty()) {
            std::printf("note: %s: %s\n", studies::setting_name(r).c_str(), r.first_error.c_str());
            break;
        }

}

void print_recommendation(const studies::TradeoffStudy& study) {
    const char* what = study.use_tau ? "tau" : "the energy lost by t_fix";
    auto describe = [&](int i) {
        const studies::TradeoffRow& r = study.rows[i];
        return format("%s (err %+.2f %% +- %.2f %%, %.3g CPU s/run%s)", studies::setting_name(r).c_str(),
                      100.0 * study.metric(r), 100.0 * study.metric_se(r), r.cpu,
                      r.fast_steps > 0 ? format(", %lld fast steps", r.fast_steps).c_str() : "");
    };
    std::printf("recommendation (\"within X %%\": |err| + its standard error <= X, so the seed scatter cannot hide "
                "a larger error):\n");
    for (const studies::Recommendation& rec : study.recommendations) {
        const double tol = rec.tolerance;
        const std::string best = rec.best >= 0 ? describe(rec.best) : "-";
        if (rec.within >= 0) {
            std::printf("recommendation: %s within %g %%: %s\n", what, 100.0 * tol, describe(rec.within).c_str());
        } else if (rec.consistent >= 0) {
            std::printf("recommendation: %s within %g %%: none resolved with %zu seeds (the smallest standard error "
                        "is %.2f %%); cheapest with |err| <= %g %%: %s; best: %s; use more --seeds to decide\n",
                        what, 100.0 * tol, study.seeds.size(), 100.0 * rec.smallest_se, 100.0 * tol,
                        describe(rec.consistent).c_str(), best.c_str());
        } else {
            std::printf("recommendation: %s within %g %%: none; best: %s\n", what, 100.0 * tol, best.c_str());
        }
    }
}

}  // namespace

int tradeoff_command(const TradeoffOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    if (options.seeds < 2)
        throw SceneError("tradeoff --seeds " + std::to_string(options.seeds) +
                         ": every error is a difference of means over seeds and needs their standard error: "
                         "accepted --seeds >= 2 (default 4)");
    const Scene base = load_scene(options.scene, options.overrides);
    // its own directory, not a run's: refused when it holds something, as run does
    const fs::path out = options.out_dir.empty() ? fs::path("out") / ("tradeoff-" + base.name) : fs::path(options.out_dir);
    studies::check_run_dir_free(out, options.force, "add --force to overwrite it");
    studies::Cancellation cancel;
    studies::TradeoffRequest request;
    request.seeds = options.seeds;
    request.dts = options.dts;
    request.methods = options.methods;
    request.iterations = options.iterations;
    request.jobs = options.jobs;
    request.budget = options.budget;
    request.reference = options.reference;
    request.reference_seeds = options.reference_seeds;
    request.cancel = &cancel;
    studies::TradeoffStudy study;
    try {
        const CancelOnSignal signals(cancel, true);
        study = studies::run_tradeoff(base, request);
    } catch (const studies::StudyInterrupted&) {
        std::fprintf(stderr, "particlebox tradeoff: interrupted; nothing written\n");
        return exit_code_for_signal(cancel.reason());
    }

    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
        throw SceneError("--out " + out.string() + ": cannot create the output directory (" + ec.message() + ")");

    print_table(study);
    write_file_atomic((out / "tradeoff.csv").string(), studies::tradeoff_csv(study));
    std::vector<std::string> written = {(out / "tradeoff.csv").string()};
    const double ref_se = study.use_tau ? study.ref_tau.se / study.ref_tau.mean
                                        : study.ref.loss_stat.se / std::abs(study.ref.loss_stat.mean);
    write_tradeoff_figure(study, ref_se,
                          format("%s: error against cost (%zu seeds, reference %s)", base.name.c_str(),
                                 study.seeds.size(),
                                 study.event_driven ? "event-driven" : (study.coarse >= 0 ? "Richardson" : "finest")),
                          out / "tradeoff.png", written);
    std::printf("wrote");
    for (const auto& w : written) std::printf("%s %s", &w == &written.front() ? "" : ";", w.c_str());
    std::printf("\n");
    print_recommendation(study);
    const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    std::printf("(%zu runs, %.1f s wall)\n", study.run_count, wall_seconds);
    return 0;
}

}  // namespace pb
