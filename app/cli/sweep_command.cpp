// particlebox sweep: the options and the printing around the studies
// library's sweep (studies/sweep.hpp, studies/sweep_run.hpp): a grid of --vary
// values times K seeds run in this process on the library's executor, or
// emitted as one `particlebox run` command per line for other machines; then
// the tables (runs.csv, tau.csv) and figures (ubar.png, tau.png), always built
// from the run directories, so that `--collect` after emitted jobs gives the
// same bytes as an in-process sweep. README.md "Sweeps".
#include "commands.hpp"
#include "signals.hpp"
#include "study_figures.hpp"

#include "studies/output_files.hpp"
#include "studies/sweep_run.hpp"

#include "core/format.hpp"
#include "core/parallel.hpp"
#include "core/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace pb {

namespace fs = std::filesystem;
using studies::Sweep;

namespace {

std::string shell_quote(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%") ==
                          std::string::npos)
        return s;
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string self_executable() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("particlebox") : p.string();
}

std::string clock_text(double s) {
    if (!std::isfinite(s) || s < 0) return "--:--";
    const long t = long(std::lround(s));
    if (t >= 3600) return format("%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    return format("%ld:%02ld", t / 60, t % 60);
}

fs::path sweep_dir(const SweepOptions& o, const Sweep& sw) {
    return o.out_dir.empty() ? fs::path("out") / ("sweep-" + sw.scene_name) : fs::path(o.out_dir);
}

// One line per combination for the terminal.
std::vector<std::string> table_lines(const Sweep& sw, const studies::SweepTables& t) {
    std::vector<std::string> lines;
    for (std::size_t c = 0; c < t.combos.size(); ++c) {
        const auto& s = t.combos[c];
        const int n = int(s.tau.n);
        std::string line = sw.combo_label(sw.combo_values(c));
        if (n > 0)
            line += format(": tau = %.4g s", s.tau.mean) +
                    (n >= 2 ? format(" +- %.2g (sd), se %.2g", s.tau.sd, s.tau.se) : "") +
                    format(", n = %d of %d", n, s.runs);
        else
            line += s.runs ? format(": tau not reached in %d finished run%s", s.runs, s.runs > 1 ? "s" : "")
                           : std::string(": no finished runs");
        if (s.runs > n && n > 0) line += format(" (%d not reached)", s.runs - n);
        lines.push_back(line);
    }
    return lines;
}

struct Collected {
    studies::SweepTables tables;
    std::vector<std::string> written;
};

// The tables and figures of DIR from the records.
Collected collect(const Sweep& sw, const fs::path& dir, const std::vector<studies::SweepRecord>& records) {
    Collected c{studies::sweep_tables(sw, records), {"runs.csv", "tau.csv"}};
    studies::write_sweep_tables(dir, c.tables);
    for (const auto& f : write_sweep_figures(sw, c.tables, studies::ubar_curves(sw, records, dir), dir))
        c.written.push_back(f);
    return c;
}

void print_collected(const Sweep& sw, const Collected& c, const fs::path& dir) {
    for (const auto& l : table_lines(sw, c.tables)) std::printf("  %s\n", l.c_str());
    std::string files;
    for (const auto& w : c.written) files += (files.empty() ? "" : ", ") + w;
    std::printf("outputs in %s/ (%s, sweep.json, runs/<id>/)\n", dir.string().c_str(), files.c_str());
}

int emit_jobs(const SweepOptions& o, const Sweep& sw) {
    const fs::path dir = fs::absolute(sweep_dir(o, sw)).lexically_normal();
    studies::claim_sweep_dir(dir, sw, true);
    const std::string exe = self_executable();
    std::string text;
    for (const auto& r : sw.runs()) {
        std::string line = shell_quote(exe) + " run " + shell_quote(sw.scene);
        for (const auto& s : sw.combo_overrides(r.combo)) line += " --set " + shell_quote(s);
        line += " --seed " + std::to_string(r.seed) + " --threads 1 --out " +
                shell_quote((dir / "runs" / r.id).string()) + " --force --quiet";
        text += line + "\n";
    }
    write_file_atomic(o.emit_jobs, text);
    if (!o.quiet)
        std::printf("%zu run commands in %s; sweep description in %s\n"
                    "run them (e.g. parallel -j8 < %s, or a Slurm array with assets/slurm/sweep.sbatch), then:\n"
                    "  particlebox sweep --collect %s\n",
                    sw.runs().size(), o.emit_jobs.c_str(), (dir / "sweep.json").string().c_str(),
                    shell_quote(o.emit_jobs).c_str(), shell_quote(dir.string()).c_str());
    return 0;
}

// Progress on stderr: a bar on a terminal, else one line per finished run.
class Progress {
public:
    Progress(const Sweep& sw, std::size_t total, const studies::Cancellation& cancel)
        : sw_(sw), total_(total), cancel_(cancel), tty_(::isatty(STDERR_FILENO) == 1) {}

    void run_done(const studies::RunSpec& r, const studies::SweepRecord& rec, const std::string& error) {
        ++done_;
        const double secs = now() - last_;
        last_ = now();
        if (!rec.warning.empty())
            std::fprintf(stderr, "%sparticlebox: warning: sweep: run %s: %s\n", tty_ ? "\r\033[K" : "", r.id.c_str(),
                         rec.warning.c_str());
        if (!error.empty()) {
            ++failed_;
            std::fprintf(stderr, "%sparticlebox sweep: run %s (%s, seed %d) failed: %s\n", tty_ ? "\r\033[K" : "",
                         r.id.c_str(), sw_.combo_label(r.values).c_str(), r.seed, error.c_str());
        }
        if (tty_) {
            bar();
        } else if (error.empty() && !rec.complete) {
            std::fprintf(stderr, "sweep: %s (%s%sseed %d) stopped; resumable from its checkpoint\n", r.id.c_str(),
                         sw_.combo_label(r.values).c_str(), sw_.axes.empty() ? "" : ", ", r.seed);
        } else if (error.empty()) {
            std::fprintf(stderr, "sweep: %zu/%zu done: %s (%s%sseed %d) %s, %.2f s\n", done_, total_, r.id.c_str(),
                         sw_.combo_label(r.values).c_str(), sw_.axes.empty() ? "" : ", ", r.seed,
                         rec.tau ? format("tau = %.5g s", *rec.tau).c_str() : "tau not reached",
                         std::isfinite(rec.wall_seconds) ? rec.wall_seconds : secs);
        }
    }
    void tick() {
        if (cancel_.cancelled() && !told_) {
            told_ = true;
            std::fprintf(stderr, "%sparticlebox sweep: interrupted: stopping the runs in flight at their next step "
                         "(they keep a checkpoint; Ctrl-C again to end at once)\n", tty_ ? "\r\033[K" : "");
        }
        if (tty_) bar();
    }
    void finish() {
        if (tty_ && total_ > 0) std::fputs("\n", stderr);
    }
    double elapsed() const { return now(); }

private:
    double now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
    void bar() {
        const int width = 30;
        const int filled = total_ ? int(width * double(done_) / double(total_)) : width;
        const double el = now();
        const double eta = done_ ? el / double(done_) * double(total_ - done_) : NAN;
        std::fprintf(stderr, "\r[%s%s] %zu/%zu runs  %s elapsed  %s left%s", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), done_, total_, clock_text(el).c_str(),
                     done_ ? clock_text(eta).c_str() : "--:--", failed_ ? format("  %zu failed", failed_).c_str() : "");
        std::fflush(stderr);
    }

    const Sweep& sw_;
    std::size_t total_, done_ = 0, failed_ = 0;
    const studies::Cancellation& cancel_;
    bool tty_, told_ = false;
    std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
    double last_ = 0.0;
};

int run_sweep(const SweepOptions& o, const Sweep& sw) {
    const fs::path dir = sweep_dir(o, sw);
    studies::claim_sweep_dir(dir, sw, o.resume);

    const auto specs = sw.runs();
    std::vector<studies::SweepRecord> records = studies::read_sweep_records(sw, dir);
    const std::size_t todo = std::count_if(records.begin(), records.end(), [](const auto& r) { return !r.complete; });
    const int jobs = std::max(1, std::min<int>(o.jobs > 0 ? o.jobs : hardware_threads(),
                                               int(std::max<std::size_t>(1, todo))));
    if (!o.quiet) {
        std::printf("sweep %s: %s (%s x %s); %zu to do", sw.scene_name.c_str(),
                    count_of(static_cast<long long>(specs.size()), "run").c_str(),
                    count_of(static_cast<long long>(sw.combos()), "combination").c_str(),
                    count_of(sw.seeds, "seed").c_str(), todo);
        if (todo < specs.size()) std::printf(" (%zu finished before)", specs.size() - todo);
        std::printf(", %s\n", count_of(jobs, "job").c_str());
        std::fflush(stdout);
    }

    studies::Cancellation cancel;
    Progress progress(sw, todo, cancel);
    studies::SweepExecution run;
    run.jobs = jobs;
    run.cancel = &cancel;
    run.dir = dir;
    run.on_run_done = [&](const studies::RunSpec& r, const studies::SweepRecord& rec, const std::string& error) {
        progress.run_done(r, rec, error);
    };
    run.on_tick = [&] { progress.tick(); };
    studies::SweepOutcome outcome;
    {
        const CancelOnSignal signals(cancel, true);
        outcome = studies::run_sweep(sw, run, std::move(records));
    }
    progress.finish();

    const Collected c = collect(sw, dir, outcome.records);
    const studies::SweepTables& t = c.tables;
    if (!o.quiet) {
        std::printf("%zu of %zu runs ran now (%zu failed) in %.3g s wall with %d job%s; %d of %d runs finished\n",
                    outcome.ran - outcome.stopped, outcome.to_do, outcome.failed, progress.elapsed(), jobs,
                    jobs > 1 ? "s" : "", t.complete, t.runs);
        print_collected(sw, c, dir);
    }
    if (cancel.cancelled()) {
        std::fprintf(stderr, "particlebox sweep: interrupted: %d of %d runs finished (%zu stopped in flight, "
                     "resumable); the tables cover those; continue with the same command and --resume\n",
                     t.complete, t.runs, outcome.stopped);
        return exit_code_for_signal(cancel.reason());
    }
    return outcome.failed ? 1 : 0;
}

}  // namespace

int sweep_command(const SweepOptions& o) {
    if (!o.collect.empty()) {
        if (!o.scene.empty() || !o.vary.empty() || !o.overrides.empty() || !o.tmax.empty() || !o.emit_jobs.empty() ||
            o.resume)
            throw SceneError("sweep --collect DIR: takes no SCENE, --vary, --set, --tmax, --emit-jobs or --resume "
                             "(the sweep is described by DIR/sweep.json)");
        const fs::path dir = o.collect;
        const Sweep sw = studies::sweep_from_json(dir / "sweep.json");
        const auto records = studies::read_sweep_records(sw, dir);
        const int complete = int(std::count_if(records.begin(), records.end(), [](const auto& r) { return r.complete; }));
        const int runs = int(records.size());
        if (!o.quiet) std::printf("sweep %s: %d of %d runs finished\n", sw.scene_name.c_str(), complete, runs);
        const Collected c = collect(sw, dir, records);
        if (!o.quiet) print_collected(sw, c, dir);
        if (complete < runs)
            std::fprintf(stderr, "particlebox sweep --collect: %d of %d runs have no summary.json yet "
                         "(runs.csv marks them complete = 0)\n", runs - complete, runs);
        return 0;
    }
    studies::SweepSpec spec;
    spec.scene = o.scene;
    spec.vary = o.vary;
    spec.seeds = o.seeds;
    spec.overrides = o.overrides;
    spec.tmax = o.tmax;
    const Sweep sw = studies::build_sweep(spec);
    if (!o.emit_jobs.empty()) return emit_jobs(o, sw);
    return run_sweep(o, sw);
}

}  // namespace pb
