#include "studies/sweep_run.hpp"

#include "studies/json_reader.hpp"
#include "studies/output_files.hpp"
#include "studies/run.hpp"
#include "studies/run_directory.hpp"

#include "core/format.hpp"
#include "core/scene_file.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

namespace pb::studies {

namespace fs = std::filesystem;

SweepRecord read_run_record(const fs::path& run_dir) {
    SweepRecord r;
    const auto text = read_text_file((run_dir / "summary.json").string());
    if (!text) return r;
    Json j;
    try {
        j = parse_json(*text, (run_dir / "summary.json").string());
    } catch (const std::exception&) {
        return r;  // unreadable: not a finished run
    }
    // an interrupted or failed run also has a summary: "complete": false
    if (const Json* v = j.find("complete"); v && v->type == Json::Bool && !v->b) return r;
    r.complete = true;
    if (const Json* v = j.find("tau"); v && v->type == Json::Number) r.tau = v->num;
    if (const Json* v = j.find("t_end"); v && v->type == Json::Number) r.t_end = v->num;
    if (const Json* v = j.find("wall_seconds"); v && v->type == Json::Number) r.wall_seconds = v->num;
    if (const Json* v = j.find("steps"); v && v->type == Json::Number) r.steps = (long long)v->num;
    return r;
}

std::vector<SweepRecord> read_sweep_records(const Sweep& sweep, const fs::path& dir) {
    std::vector<SweepRecord> out;
    for (const auto& r : sweep.runs()) out.push_back(read_run_record(dir / "runs" / r.id));
    return out;
}

Series read_ubar_series(const fs::path& path) {
    Series s;
    std::ifstream f(path);
    std::string line;
    if (!std::getline(f, line)) return s;
    while (std::getline(f, line)) {
        const char* p = line.c_str();
        char* end = nullptr;
        const double tv = std::strtod(p, &end);
        if (end == p || *end != ',') continue;
        const char* q = end + 1;
        if (*q == ',' || *q == '\0') continue;
        const double uv = std::strtod(q, &end);
        if (end == q) continue;
        s.t.push_back(tv);
        s.y.push_back(uv);
    }
    return s;
}

namespace {

// One run into its run directory: continued from its checkpoint if an
// interruption left one (bit-identical to an uninterrupted run), else afresh.
SweepRecord run_in_directory(const Scene& scene, const fs::path& run_dir, const Cancellation* cancel,
                             std::string& error) {
    RunDirectoryOptions options;
    options.keep_final_checkpoint = false;  // a sweep's runs are not extended one by one: no second copy of each state
    options.threads = 1;
    options.cancel = cancel;
    std::optional<RunDirectoryResult> done;
    SweepRecord r;
    if (fs::exists(run_dir / kCheckpointFile)) {
        try {
            SavedRun saved = load_saved_run(run_dir);
            const std::string warning = resume_warning(saved);
            done = resume_run_directory(std::move(saved), run_dir, options);
            r.warning = warning;  // (a damaged checkpoint starts afresh and warns of nothing)
        } catch (const SceneError&) {
            done.reset();  // a damaged checkpoint: the run starts again
        }
    }
    if (!done) done = write_run_directory(scene, run_dir, options);
    if (!done->result.failure.empty()) error = "the run failed: " + done->result.failure;
    if (!done->complete) return r;
    r.complete = true;
    r.tau = done->result.tau;
    r.t_end = done->result.t_end;
    r.steps = done->result.steps;
    r.wall_seconds = done->wall_seconds;
    return r;
}

SweepRecord run_in_memory(const Scene& scene, const Cancellation* cancel, std::string& error) {
    RunRequest request;
    request.threads = 1;
    request.cancel = cancel;
    const RunRecord run = run_scene(scene, request);
    SweepRecord r;
    if (!run.result.failure.empty()) error = "the run failed: " + run.result.failure;
    if (!run.complete()) return r;
    r.complete = true;
    r.tau = run.result.tau;
    r.t_end = run.result.t_end;
    r.steps = run.result.steps;
    r.wall_seconds = run.wall_seconds;
    for (const Sample& s : run.samples)
        if (s.ubar) r.ubar.t.push_back(s.t), r.ubar.y.push_back(*s.ubar);
    return r;
}

}  // namespace

SweepOutcome run_sweep(const Sweep& sweep, const SweepExecution& execution, std::vector<SweepRecord> records) {
    const auto specs = sweep.runs();
    SweepOutcome out;
    out.records = std::move(records);
    out.records.resize(specs.size());
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < specs.size(); ++i)
        if (!out.records[i].complete) todo.push_back(i);
    out.to_do = todo.size();

    std::vector<std::string> errors(todo.size());
    auto task = [&](std::size_t k) {
        const RunSpec& spec = specs[todo[k]];
        SweepRecord record;
        try {
            const Scene scene = load_scene(sweep.scene, sweep.run_overrides(spec));
            record = execution.dir.empty()
                         ? run_in_memory(scene, execution.cancel, errors[k])
                         : run_in_directory(scene, execution.dir / "runs" / spec.id, execution.cancel, errors[k]);
        } catch (const std::exception& e) {
            errors[k] = e.what();
        }
        out.records[todo[k]] = std::move(record);
    };
    auto done = [&](std::size_t k) {
        ++out.ran;
        if (!errors[k].empty()) ++out.failed;
        else if (!out.records[todo[k]].complete) ++out.stopped;
        if (execution.on_run_done) execution.on_run_done(specs[todo[k]], out.records[todo[k]], errors[k]);
    };
    const int jobs = std::min<int>(Executor(execution.jobs).jobs(), int(std::max<std::size_t>(1, todo.size())));
    Executor(jobs, execution.cancel).run(todo.size(), task, done, execution.on_tick);
    return out;
}

namespace {
std::string fmt9(double v) { return std::isfinite(v) ? format("%.9g", v) : ""; }
}  // namespace

SweepTables sweep_tables(const Sweep& sweep, const std::vector<SweepRecord>& records) {
    SweepTables out;
    const auto specs = sweep.runs();
    out.runs = int(specs.size());

    std::string& runs_csv = out.runs_csv;
    runs_csv = "run";
    for (const auto& a : sweep.axes) runs_csv += "," + csv_field(a.key);
    runs_csv += ",seed,tau,t_end,steps,wall_seconds,complete\n";
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const SweepRecord& r = records.at(i);
        runs_csv += specs[i].id;
        for (const auto& v : specs[i].values) runs_csv += "," + csv_field(v);
        runs_csv += "," + std::to_string(specs[i].seed);
        if (r.complete) {
            out.complete++;
            runs_csv += "," + (r.tau ? fmt9(*r.tau) : std::string()) + "," + fmt9(r.t_end) + "," +
                        std::to_string(r.steps) + "," +
                        (std::isfinite(r.wall_seconds) ? format("%.4g", r.wall_seconds) : "") + ",1\n";
        } else {
            runs_csv += ",,,,,0\n";
        }
    }

    std::string& tau_csv = out.tau_csv;
    for (const auto& a : sweep.axes) tau_csv += csv_field(a.key) + ",";
    tau_csv += "runs,n,tau_mean,tau_sd,tau_se,tau_min,tau_max,not_reached\n";
    out.combos.resize(sweep.combos());
    for (std::size_t c = 0; c < out.combos.size(); ++c) {
        ComboStats& s = out.combos[c];
        for (std::size_t i = 0; i < specs.size(); ++i) {
            if (specs[i].combo != c || !records[i].complete) continue;
            ++s.runs;
            if (records[i].tau) s.taus.push_back(*records[i].tau);
            else if (std::isfinite(records[i].t_end)) s.not_reached_t_end.push_back(records[i].t_end);
        }
        s.tau = summarize(s.taus);
        const int n = int(s.tau.n);
        for (const auto& v : sweep.combo_values(c)) tau_csv += csv_field(v) + ",";
        tau_csv += format("%d,%d,", s.runs, n) + fmt9(s.tau.mean) + "," + fmt9(s.tau.sd) + "," + fmt9(s.tau.se) + "," +
                   fmt9(s.tau.min) + "," + fmt9(s.tau.max) + "," + std::to_string(s.runs - n) + "\n";
    }
    return out;
}

void write_sweep_tables(const fs::path& dir, const SweepTables& tables) {
    write_file_atomic((dir / "runs.csv").string(), tables.runs_csv);
    write_file_atomic((dir / "tau.csv").string(), tables.tau_csv);
}

std::vector<MeanCurve> ubar_curves(const Sweep& sweep, const std::vector<SweepRecord>& records, const fs::path& dir) {
    const auto specs = sweep.runs();
    std::vector<MeanCurve> out(sweep.combos());
    for (std::size_t c = 0; c < out.size(); ++c) {
        std::vector<Series> series;
        for (std::size_t i = 0; i < specs.size(); ++i) {
            if (specs[i].combo != c || !records.at(i).complete) continue;
            if (!records[i].ubar.t.empty() || dir.empty()) series.push_back(records[i].ubar);
            else series.push_back(read_ubar_series(dir / "runs" / specs[i].id / "timeseries.csv"));
        }
        out[c] = mean_curve(series, true);  // a run stopped at the threshold stays there
    }
    return out;
}

}  // namespace pb::studies
