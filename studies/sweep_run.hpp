// Running a sweep and collecting its tables. A sweep runs in memory (records
// only, no files) or into a sweep directory:
//   DIR/sweep.json   the description (claim_sweep_dir)
//   DIR/runs/<id>/   each run's run directory; a run is finished iff its
//                    summary.json says "complete": true
//   DIR/runs.csv, DIR/tau.csv   the tables, always built from the records
// so that collecting a directory after runs made elsewhere gives the same bytes.
#pragma once

#include "studies/executor.hpp"
#include "studies/statistics.hpp"
#include "studies/sweep.hpp"

#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace pb::studies {

// What the tables keep of one run.
struct SweepRecord {
    bool complete = false;
    std::optional<double> tau;  // s
    double t_end = std::numeric_limits<double>::quiet_NaN();  // s; NaN: not known
    long long steps = 0;
    double wall_seconds = std::numeric_limits<double>::quiet_NaN();
    Series ubar;                // Ubar(t), kept by an in-memory run (a directory has it in timeseries.csv)
    std::string warning;        // what resuming the run's checkpoint warned about ("": nothing)
};

// The record of a run directory (incomplete if its summary.json is missing,
// unreadable or says "complete": false).
SweepRecord read_run_record(const std::filesystem::path& run_dir);
// One per run of the sweep, in run order.
std::vector<SweepRecord> read_sweep_records(const Sweep& sweep, const std::filesystem::path& dir);

// t and ubar of a timeseries.csv (rows with an empty ubar skipped).
Series read_ubar_series(const std::filesystem::path& timeseries_csv);

struct SweepExecution {
    int jobs = 0;                          // runs at a time, each on one thread (<= 0: all cores)
    const Cancellation* cancel = nullptr;  // no new run starts; runs in flight stop at a step boundary
    std::filesystem::path dir;             // empty: in memory; else the runs go to DIR/runs/<id>/
    // after each run, one at a time: error is empty unless the run failed
    std::function<void(const RunSpec&, const SweepRecord&, const std::string& error)> on_run_done;
    std::function<void()> on_tick;         // about every 250 ms while waiting (under the same lock)
};

struct SweepOutcome {
    std::vector<SweepRecord> records;  // one per run, in run order
    std::size_t to_do = 0, ran = 0, failed = 0, stopped = 0;  // stopped: interrupted in flight
};

// Runs every run whose record is not complete (`records`: one per run, or
// empty: none finished). Into a directory, a run left with a checkpoint by an
// interruption continues from it; any other unfinished run starts afresh.
SweepOutcome run_sweep(const Sweep& sweep, const SweepExecution& execution, std::vector<SweepRecord> records = {});

// The statistics of one combination: finished runs, and tau over those that reached it.
struct ComboStats {
    int runs = 0;
    std::vector<double> taus;
    // the runs that did not reach the threshold: each ran to its t_end, so tau > t_end
    std::vector<double> not_reached_t_end;
    Summary tau;
};

struct SweepTables {
    int runs = 0, complete = 0;
    std::vector<ComboStats> combos;  // one per combination
    std::string runs_csv, tau_csv;
};
SweepTables sweep_tables(const Sweep& sweep, const std::vector<SweepRecord>& records);
// Writes DIR/runs.csv and DIR/tau.csv.
void write_sweep_tables(const std::filesystem::path& dir, const SweepTables& tables);

// The mean Ubar curve of each combination over its finished runs (from the
// records' series, else from DIR/runs/<id>/timeseries.csv).
std::vector<MeanCurve> ubar_curves(const Sweep& sweep, const std::vector<SweepRecord>& records,
                                   const std::filesystem::path& dir);

}  // namespace pb::studies
