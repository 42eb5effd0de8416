// The executor and cancellation: a cancel flag set from another thread stops
// the runs in flight at a step boundary; finished runs are kept, stopped runs
// are left resumable and continue to the bytes of an uninterrupted run.
#include "studies/executor.hpp"
#include "studies/output_files.hpp"
#include "studies/run.hpp"
#include "studies/run_directory.hpp"
#include "studies/sweep_run.hpp"

#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <unistd.h>

using namespace pb;
using namespace pb::studies;
namespace fs = std::filesystem;

TEST_CASE("executor: every task once on the given threads; cancelled, no new task starts") {
    std::vector<std::atomic<int>> hits(50);
    Executor ex(3);
    CHECK(ex.jobs() == 3);
    CHECK(ex.run(50, [&](std::size_t i) { ++hits[i]; }) == 50);
    for (auto& h : hits) CHECK(h == 1);

    Cancellation cancel;
    Executor stoppable(2, &cancel);
    std::atomic<int> ran{0};
    const std::size_t started = stoppable.run(100, [&](std::size_t i) {
        ++ran;
        if (i == 3) cancel.cancel(15);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    });
    CHECK(cancel.reason() == 15);
    CHECK(started == std::size_t(ran.load()));
    CHECK(started >= 4);
    CHECK(started <= 6);  // at most one more per thread after the cancel

    // a task's exception comes back after all threads stopped
    CHECK_THROWS_AS(Executor(2).run(10, [](std::size_t i) { if (i == 4) throw std::runtime_error("x"); }),
                    std::runtime_error);
}

TEST_CASE("cancellation from another thread stops a run at a step boundary") {
    const Scene scene = load_scene("friction", {"run.t_max=100000", "run.stop_at_ubar=0"});
    Cancellation cancel;
    RunRequest request;
    request.cancel = &cancel;
    std::thread canceller([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        cancel.cancel(2);
    });
    const RunRecord run = run_scene(scene, request);
    canceller.join();
    CHECK(run.result.interrupted);
    CHECK(!run.complete());
    CHECK(run.result.t_end < 1000.0);
    CHECK(run.result.t_end > 0.0);
    CHECK(run.final_state.time == run.result.t_end);  // a whole step, not a half one
}

TEST_CASE("a sweep cancelled mid-run keeps its finished runs; the stopped one resumes to the same bytes") {
    // run 1 is short, run 2 long; the cancel comes once run 2 is under way
    SweepSpec spec;
    spec.scene = "friction";
    spec.vary = {"run.t_max=0.5,200"};
    spec.overrides = {"run.stop_at_ubar=0"};
    const Sweep sw = build_sweep(spec);
    const fs::path dir = fs::temp_directory_path() / ("pbstudies_cancel_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    claim_sweep_dir(dir, sw, false);

    Cancellation cancel;
    std::thread canceller;
    SweepExecution ex;
    ex.jobs = 1;
    ex.dir = dir;
    ex.cancel = &cancel;
    ex.on_run_done = [&](const RunSpec& r, const SweepRecord&, const std::string&) {
        if (r.id == "c01_s01")
            canceller = std::thread([&] {
                std::this_thread::sleep_for(std::chrono::milliseconds(150));
                cancel.cancel(2);
            });
    };
    const SweepOutcome out = run_sweep(sw, ex);
    canceller.join();
    CHECK(out.records[0].complete);
    CHECK(!out.records[1].complete);
    CHECK(out.stopped == 1);
    const fs::path stopped = dir / "runs" / "c02_s01";
    CHECK(fs::exists(stopped / kCheckpointFile));
    const std::string summary = read_text_file((stopped / "summary.json").string()).value();
    CHECK(summary.find("\"complete\": false") != std::string::npos);
    CHECK(!read_run_record(stopped).complete);

    // resumed, the run ends as the uninterrupted run does
    cancel.reset();
    const SweepOutcome rest = run_sweep(sw, ex, read_sweep_records(sw, dir));
    CHECK(rest.to_do == 1);
    CHECK(rest.records[1].complete);
    CHECK(!fs::exists(stopped / kCheckpointFile));
    const RunRecord whole = run_scene(load_scene(sw.scene, sw.run_overrides(sw.runs()[1])));
    CHECK(read_text_file((stopped / "final_state.csv").string()).value() == final_state_csv(whole.final_state));
    std::string rows = kTimeseriesHeader;
    for (const Sample& s : whole.samples) rows += timeseries_row(s);
    CHECK(read_text_file((stopped / "timeseries.csv").string()).value() == rows);
    fs::remove_all(dir);
}
