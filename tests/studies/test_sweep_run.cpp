// A sweep run in this process: its records equal the same runs made one by
// one, in memory and into a sweep directory; the tables follow the records.
#include "studies/output_files.hpp"
#include "studies/run.hpp"
#include "studies/run_directory.hpp"
#include "studies/sweep_run.hpp"

#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <unistd.h>

using namespace pb;
using namespace pb::studies;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    const auto dir = fs::temp_directory_path() / ("pbstudies_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir);
    return dir;
}

// 2 values x 2 seeds of a short scene whose runs reach tau (fast particles)
Sweep small_sweep() {
    SweepSpec spec;
    spec.scene = "friction";
    spec.vary = {"collision.restitution=0.5,0.8"};
    spec.seeds = 2;
    spec.overrides = {"particles.count=20", "particles.max_speed=5"};
    spec.tmax = "4";
    return build_sweep(spec);
}

}  // namespace

TEST_CASE("run_scene: the samples are the rows the run-directory writer writes") {
    const Scene scene = load_scene("friction", {"particles.count=20", "run.t_max=0.5"});
    const RunRecord run = run_scene(scene);
    REQUIRE(run.complete());
    REQUIRE(run.samples.size() > 10);
    CHECK(run.samples.front().t == 0.0);
    CHECK(run.samples.back().t == run.result.t_end);
    const fs::path dir = scratch("rundir");
    const RunDirectoryResult written = write_run_directory(scene, dir);
    CHECK(written.complete);
    std::string rows = kTimeseriesHeader;
    for (const Sample& s : run.samples) rows += timeseries_row(s);
    CHECK(read_text_file((dir / "timeseries.csv").string()).value() == rows);
    CHECK(read_text_file((dir / "final_state.csv").string()).value() == final_state_csv(run.final_state));
    CHECK(!fs::exists(dir / kCheckpointFile));
    const SweepRecord rec = read_run_record(dir);
    CHECK(rec.complete);
    CHECK(rec.steps == run.result.steps);
    CHECK(rec.wall_seconds == written.wall_seconds);  // summary.json keeps every bit
    fs::remove_all(dir);
}

TEST_CASE("run_sweep: 2 values x 2 seeds in memory and into a directory equal the runs made one by one") {
    const Sweep sw = small_sweep();
    const auto specs = sw.runs();
    REQUIRE(specs.size() == 4);

    SweepExecution in_memory;
    in_memory.jobs = 2;
    std::vector<std::string> reported;
    in_memory.on_run_done = [&](const RunSpec& r, const SweepRecord& rec, const std::string& error) {
        CHECK(error.empty());
        CHECK(rec.complete);
        reported.push_back(r.id);
    };
    const SweepOutcome mem = run_sweep(sw, in_memory);
    CHECK(mem.to_do == 4);
    CHECK(mem.ran == 4);
    CHECK(mem.failed == 0);
    CHECK(reported.size() == 4);

    const fs::path dir = scratch("sweep");
    claim_sweep_dir(dir, sw, false);
    SweepExecution on_disk;
    on_disk.jobs = 2;
    on_disk.dir = dir;
    const SweepOutcome disk = run_sweep(sw, on_disk);
    const auto read_back = read_sweep_records(sw, dir);

    for (std::size_t i = 0; i < specs.size(); ++i) {
        CAPTURE(specs[i].id);
        const RunRecord alone = run_scene(load_scene(sw.scene, sw.run_overrides(specs[i])));
        REQUIRE(alone.result.tau.has_value());
        for (const SweepRecord* r : {&mem.records[i], &disk.records[i], &read_back[i]}) {
            CHECK(r->complete);
            CHECK(r->tau == alone.result.tau);
            CHECK(r->t_end == alone.result.t_end);
            CHECK(r->steps == alone.result.steps);
        }
        CHECK(mem.records[i].ubar.t.size() == alone.samples.size());
        CHECK(read_text_file((dir / "runs" / specs[i].id / "final_state.csv").string()).value() ==
              final_state_csv(alone.final_state));
    }

    // the tables: tau.csv is the same from memory and from disk; runs.csv apart from wall_seconds
    const SweepTables from_memory = sweep_tables(sw, mem.records), from_disk = sweep_tables(sw, read_back);
    CHECK(from_memory.tau_csv == from_disk.tau_csv);
    CHECK(from_memory.complete == 4);
    REQUIRE(from_memory.combos.size() == 2);
    const ComboStats& c1 = from_memory.combos[1];  // restitution 0.8: runs 3 and 4
    CHECK(c1.runs == 2);
    const double t3 = *mem.records[2].tau, t4 = *mem.records[3].tau;
    CHECK(c1.tau.mean == doctest::Approx((t3 + t4) / 2));
    CHECK(c1.tau.sd == doctest::Approx(std::abs(t3 - t4) / std::sqrt(2.0)));
    std::istringstream tau_rows(from_memory.tau_csv);
    std::string header, row;
    std::getline(tau_rows, header);
    CHECK(header == "collision.restitution,runs,n,tau_mean,tau_sd,tau_se,tau_min,tau_max,not_reached");
    std::getline(tau_rows, row);
    CHECK(row.rfind("0.5,2,2,", 0) == 0);
    // the mean Ubar curves: the same from the records' series and from timeseries.csv
    const auto curves_mem = ubar_curves(sw, mem.records, {}), curves_disk = ubar_curves(sw, read_back, dir);
    REQUIRE(curves_mem.size() == 2);
    CHECK(curves_mem[0].t.size() == curves_disk[0].t.size());
    CHECK(curves_mem[0].mean.at(5) == doctest::Approx(curves_disk[0].mean.at(5)).epsilon(1e-8));

    // nothing left to do: a second run_sweep with the records read back runs nothing
    const SweepOutcome again = run_sweep(sw, on_disk, read_back);
    CHECK(again.to_do == 0);
    CHECK(again.ran == 0);
    fs::remove_all(dir);
}

TEST_CASE("run_sweep: a run that cannot be made is reported as failed, the others run") {
    Sweep sw = small_sweep();
    sw.axes[0].values = {"0.5", "7"};  // restitution 7 is refused by the loader
    SweepExecution ex;
    ex.jobs = 1;
    int failures = 0;
    ex.on_run_done = [&](const RunSpec&, const SweepRecord& rec, const std::string& error) {
        if (!error.empty()) {
            ++failures;
            CHECK(!rec.complete);
            CHECK(error.find("collision.restitution") != std::string::npos);
        }
    };
    const SweepOutcome out = run_sweep(sw, ex);
    CHECK(out.failed == 2);
    CHECK(failures == 2);
    CHECK(out.records[0].complete);
    CHECK(!out.records[2].complete);
}

TEST_CASE("sweep_tables: a run that did not reach the threshold keeps its t_end (tau.png draws it as tau > t_end)") {
    const Sweep sw = small_sweep();  // 2 values x 2 seeds
    std::vector<SweepRecord> records(4);
    for (auto& r : records) r.complete = true, r.t_end = 40.0;
    records[0].tau = 12.0;
    records[1].t_end = 37.5;  // stopped without tau (e.g. run.t_max = 37.5 for it)
    records[2].tau = 20.0;
    records[3].tau = 22.0;
    const SweepTables t = sweep_tables(sw, records);
    REQUIRE(t.combos.size() == 2);
    CHECK(t.combos[0].taus == std::vector<double>{12.0});
    CHECK(t.combos[0].not_reached_t_end == std::vector<double>{37.5});
    CHECK(t.combos[1].not_reached_t_end.empty());
    records[1].complete = false;  // an unfinished run is neither
    CHECK(sweep_tables(sw, records).combos[0].not_reached_t_end.empty());
}
