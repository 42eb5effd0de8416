// particlebox sweep: the grid x seeds, runs.csv / tau.csv, --collect, --resume,
// SIGINT, --emit-jobs and bad --vary (README.md "Sweeps").
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <map>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace pbtest;
namespace fs = std::filesystem;

namespace {

// A 2 x 2 grid whose runs all reach Ubar = 0.2 within a few simulated seconds
// (fast particles: tau ~ 1-2 s), about 0.05 s of wall time per run.
const std::string kGrid =
    "sweep friction --vary collision.restitution=0.5,0.8 --vary collision.friction=0,0.5 --seeds 3 --tmax 4 "
    "--set particles.count=20 --set particles.max_speed=5 --jobs 2";

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(read_text(p));
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> f;
        std::string cur;
        for (char c : line) {
            if (c == ',') f.push_back(cur), cur.clear();
            else cur += c;
        }
        f.push_back(cur);
        rows.push_back(f);
    }
    return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE_MESSAGE(it != header.end(), name);
    return std::size_t(it - header.begin());
}

// runs.csv without its wall_seconds column (which differs between two executions)
std::string without_wall(const fs::path& p) {
    const auto rows = read_csv(p);
    const std::size_t w = column(rows.at(0), "wall_seconds");
    std::string out;
    for (const auto& r : rows) {
        for (std::size_t i = 0; i < r.size(); ++i)
            if (i != w) out += r[i] + ",";
        out += "\n";
    }
    return out;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_CASE("sweep: a 2 x 2 grid with 3 seeds, its tables, and --collect giving the same bytes") {
    const auto dir = scratch_dir("sweep_grid");
    const auto r = run_particlebox(kGrid + " --out " + q(dir), "sweep_grid");
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    CHECK(r.out.find("12 runs (4 combinations x 3 seeds); 12 to do") != std::string::npos);
    for (const char* f : {"sweep.json", "runs.csv", "tau.csv", "ubar.png", "tau.png"}) CHECK_MESSAGE(fs::exists(dir / f), f);
    // not a terminal: one line per finished run on stderr
    CHECK(r.err.find("sweep: 12/12 done") != std::string::npos);

    const auto runs = read_csv(dir / "runs.csv");
    REQUIRE(runs.size() == 13);
    CHECK(runs[0] == std::vector<std::string>{"run", "collision.restitution", "collision.friction", "seed", "tau",
                                              "t_end", "steps", "wall_seconds", "complete"});
    std::map<std::pair<std::string, std::string>, std::vector<double>> taus;
    std::map<int, int> seeds;
    for (std::size_t i = 1; i < runs.size(); ++i) {
        const auto& row = runs[i];
        REQUIRE(row.size() == 9);
        CHECK(row[8] == "1");
        CHECK(fs::exists(dir / "runs" / row[0] / "summary.json"));
        REQUIRE_MESSAGE(!row[4].empty(), "every run reaches Ubar = 0.2: ", row[0]);
        taus[{row[1], row[2]}].push_back(std::stod(row[4]));
        seeds[std::stoi(row[3])]++;
    }
    CHECK(seeds == std::map<int, int>{{1, 4}, {2, 4}, {3, 4}});

    const auto tau = read_csv(dir / "tau.csv");
    REQUIRE(tau.size() == 5);
    CHECK(tau[0] == std::vector<std::string>{"collision.restitution", "collision.friction", "runs", "n", "tau_mean",
                                             "tau_sd", "tau_se", "tau_min", "tau_max", "not_reached"});
    for (std::size_t i = 1; i < tau.size(); ++i) {
        const auto& row = tau[i];
        CAPTURE(row[0]);
        CAPTURE(row[1]);
        const auto& v = taus.at({row[0], row[1]});
        REQUIRE(v.size() == 3);
        CHECK(row[2] == "3");
        CHECK(row[3] == "3");
        CHECK(row[9] == "0");
        double mean = 0;
        for (double t : v) mean += t / 3.0;
        double ss = 0;
        for (double t : v) ss += (t - mean) * (t - mean);
        const double sd = std::sqrt(ss / 2.0);
        CHECK(std::stod(row[4]) == doctest::Approx(mean).epsilon(1e-7));
        CHECK(std::stod(row[5]) == doctest::Approx(sd).epsilon(1e-6));
        CHECK(std::stod(row[6]) == doctest::Approx(sd / std::sqrt(3.0)).epsilon(1e-6));
        CHECK(std::stod(row[7]) == doctest::Approx(*std::min_element(v.begin(), v.end())).epsilon(1e-8));
        CHECK(std::stod(row[8]) == doctest::Approx(*std::max_element(v.begin(), v.end())).epsilon(1e-8));
    }
    // friction lowers tau at both restitutions (4 combinations, means of 3 seeds)
    auto mean_of = [&](const char* e, const char* f) {
        const auto& v = taus.at({e, f});
        return (v[0] + v[1] + v[2]) / 3.0;
    };
    CHECK(mean_of("0.5", "0.5") < mean_of("0.5", "0"));
    CHECK(mean_of("0.8", "0.5") < mean_of("0.8", "0"));

    // --collect rebuilds the same tables from the run directories, byte for byte
    const std::string runs_csv = read_text(dir / "runs.csv"), tau_csv = read_text(dir / "tau.csv");
    fs::remove(dir / "runs.csv");
    fs::remove(dir / "tau.csv");
    fs::remove(dir / "tau.png");
    const auto c = run_particlebox("sweep --collect " + q(dir), "sweep_collect");
    REQUIRE_MESSAGE(c.exit_code == 0, c.err);
    CHECK(read_text(dir / "runs.csv") == runs_csv);
    CHECK(read_text(dir / "tau.csv") == tau_csv);
    CHECK(fs::exists(dir / "tau.png"));

    // rerunning into the same directory needs --resume; with it, nothing is redone
    const auto again = run_particlebox(kGrid + " --out " + q(dir), "sweep_again");
    CHECK(again.exit_code == 2);
    CHECK(again.err.find("--resume") != std::string::npos);

    // --resume after two runs lost their summary.json: only those two run again
    const auto keep_time = fs::last_write_time(dir / "runs" / "c01_s01" / "summary.json");
    fs::remove(dir / "runs" / "c02_s03" / "summary.json");
    fs::remove(dir / "runs" / "c04_s01" / "summary.json");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto res = run_particlebox(kGrid + " --resume --out " + q(dir), "sweep_resume");
    REQUIRE_MESSAGE(res.exit_code == 0, res.err);
    CHECK(res.out.find("2 to do (10 finished before)") != std::string::npos);
    CHECK(res.out.find("2 of 2 runs ran now") != std::string::npos);
    CHECK(count_lines(res.err) == 2);  // one line per run that ran
    CHECK(res.err.find("c02_s03") != std::string::npos);
    CHECK(res.err.find("c04_s01") != std::string::npos);
    CHECK(fs::last_write_time(dir / "runs" / "c01_s01" / "summary.json") == keep_time);
    CHECK(read_text(dir / "tau.csv") == tau_csv);  // the same seeds give the same taus
    fs::remove_all(dir);
}

TEST_CASE("sweep: --emit-jobs writes runnable commands; --collect of their runs equals the in-process sweep") {
    const auto inproc = scratch_dir("sweep_inproc"), emitted = scratch_dir("sweep_emitted");
    const std::string small =
        "sweep friction --vary particles.count=10:20:10 --seeds 2 --tmax 4 --set particles.max_speed=5";
    REQUIRE(run_particlebox(small + " --out " + q(inproc), "sweep_inproc").exit_code == 0);

    const fs::path jobs = emitted / "jobs.txt";
    const auto e = run_particlebox(small + " --out " + q(emitted / "sw") + " --emit-jobs " + q(jobs), "sweep_emit");
    REQUIRE_MESSAGE(e.exit_code == 0, e.err);
    const std::string lines = read_text(jobs);
    CHECK(count_lines(lines) == 4);
    CHECK(lines.find(" run friction --set particles.max_speed=5 --set run.t_max=4 --set particles.count=10 --seed 1 ") != std::string::npos);
    CHECK(lines.find("--set particles.count=20 --seed 2 ") != std::string::npos);
    CHECK(lines.find("--quiet") != std::string::npos);
    CHECK(fs::exists(emitted / "sw" / "sweep.json"));
    CHECK(!fs::exists(emitted / "sw" / "runs.csv"));
    // as GNU parallel or a Slurm array task would: each line on its own
    REQUIRE(std::system(("bash " + q(jobs) + " >/dev/null 2>&1").c_str()) == 0);
    const auto c = run_particlebox("sweep --collect " + q(emitted / "sw"), "sweep_collect2");
    REQUIRE_MESSAGE(c.exit_code == 0, c.err);
    CHECK(read_text(emitted / "sw" / "tau.csv") == read_text(inproc / "tau.csv"));
    CHECK(without_wall(emitted / "sw" / "runs.csv") == without_wall(inproc / "runs.csv"));
    // the emitted runs are the in-process runs, bit for bit
    CHECK(read_text(emitted / "sw" / "runs" / "c02_s02" / "final_state.csv") ==
          read_text(inproc / "runs" / "c02_s02" / "final_state.csv"));

    // --collect with runs missing: runs.csv marks them, tau.csv counts only finished ones
    fs::remove(emitted / "sw" / "runs" / "c01_s01" / "summary.json");
    const auto partial = run_particlebox("sweep --collect " + q(emitted / "sw"), "sweep_collect3");
    CHECK(partial.exit_code == 0);
    CHECK(partial.err.find("1 of 4 runs") != std::string::npos);
    const auto rows = read_csv(emitted / "sw" / "runs.csv");
    REQUIRE(rows.size() == 5);
    CHECK(rows[1][0] == "c01_s01");
    CHECK(rows[1].back() == "0");
    CHECK(read_csv(emitted / "sw" / "tau.csv")[1][2] == "1");  // runs finished for count 10
    fs::remove_all(inproc);
    fs::remove_all(emitted);
}

TEST_CASE("sweep: SIGINT stops the runs in flight (exit 130), --resume completes with the tables of an uninterrupted sweep") {
    const auto a = scratch_dir("sweep_int"), b = scratch_dir("sweep_plain");
    // 48 runs of ~0.1 s of CPU each on 2 jobs (every one to t = 3 s, at dt = 1e-5 s): a job spends
    // nearly all its time inside a run, so the signal finds runs in flight on a quiet or a busy machine
    const std::string big = "sweep friction --vary collision.restitution=0.5:0.8:0.1 --vary collision.friction=0,0.25,0.5 "
                            "--seeds 4 --tmax 3 --set particles.count=20 --set particles.max_speed=5 --jobs 2 "
                            "--set run.stop_at_ubar=0 --set integrator.dt=1e-5 --set measure.energy_budget=true";
    const std::string cmd = "exec " + binary() + " " + big + " --out " + q(a / "sw") + " >" + q(a / "stdout") + " 2>" +
                            q(a / "stderr") + " </dev/null";
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // interrupt once the sweep is under way: a run has finished (or ~20 s passed)
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (fs::exists(a / "sw" / "runs" / "c01_s02" / "summary.json")) break;
    }
    ::kill(pid, SIGINT);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    const std::string err = read_text(a / "stderr");
    CHECK(err.find("interrupted") != std::string::npos);
    // the tables cover the finished runs; the others are marked unfinished.
    // The runs in flight stopped at a step boundary: each has a checkpoint and
    // a summary saying "complete": false, as an interrupted `run` leaves it.
    const auto rows = read_csv(a / "sw" / "runs.csv");
    REQUIRE(rows.size() == 49);
    int finished = 0, stopped = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const bool done = rows[i].back() == "1";
        const fs::path run = a / "sw" / "runs" / rows[i][0];
        finished += done;
        const std::string summary = read_text(run / "summary.json");
        CHECK(done == (summary.find("\"complete\": true") != std::string::npos));
        if (!done && fs::exists(run / "summary.json")) {
            ++stopped;
            CHECK(summary.find("\"complete\": false") != std::string::npos);
            CHECK(summary.find("\"interrupted_by\": \"SIGINT\"") != std::string::npos);
            CHECK(fs::exists(run / "checkpoint.txt"));
        }
    }
    CHECK(finished >= 1);
    CHECK(finished < 48);
    CHECK(stopped >= 1);  // both jobs were busy when the signal came
    CHECK(stopped <= 2);  // at most one per job
    CHECK(err.find("stopping the runs in flight") != std::string::npos);

    // the same sweep with its checkpoints as an older particlebox wrote them
    // (no energy-budget sums): resumed with one warning per resumed run
    fs::copy(a / "sw", a / "old", fs::copy_options::recursive);
    int stripped = 0;
    for (const auto& run : fs::directory_iterator(a / "old" / "runs")) {
        if (!fs::exists(run.path() / "checkpoint.txt")) continue;
        std::string text = read_text(run.path() / "checkpoint.txt");
        const auto at = text.find("\nbudget ");
        REQUIRE(at != std::string::npos);
        text.erase(at + 1, text.find('\n', at + 1) - at);
        std::ofstream(run.path() / "checkpoint.txt", std::ios::trunc) << text;
        ++stripped;
    }
    CHECK(stripped == stopped);
    const auto old = run_particlebox(big + " --resume --out " + q(a / "old"), "sweep_old_resume");
    REQUIRE_MESSAGE(old.exit_code == 0, old.err);
    std::size_t warnings = 0;
    for (std::size_t at = 0; (at = old.err.find("particlebox: warning: sweep: run ", at)) != std::string::npos; ++at)
        ++warnings;
    CHECK(warnings == std::size_t(stripped));
    CHECK(old.err.find("no energy-budget sums") != std::string::npos);

    const auto res = run_particlebox(big + " --resume --out " + q(a / "sw"), "sweep_int_resume");
    CHECK(res.err.find("warning") == std::string::npos);
    REQUIRE_MESSAGE(res.exit_code == 0, res.err);
    CHECK(res.out.find("(" + std::to_string(finished) + " finished before)") != std::string::npos);
    const auto plain = run_particlebox(big + " --out " + q(b / "sw"), "sweep_plain");
    REQUIRE(plain.exit_code == 0);
    CHECK(read_text(a / "sw" / "tau.csv") == read_text(b / "sw" / "tau.csv"));
    CHECK(without_wall(a / "sw" / "runs.csv") == without_wall(b / "sw" / "runs.csv"));
    fs::remove_all(a);
    fs::remove_all(b);
}

TEST_CASE("sweep: a bad --vary exits 2 naming the key, before any run") {
    const auto dir = scratch_dir("sweep_bad");
    struct Case {
        std::string vary, expect;
    };
    const std::vector<Case> cases = {
        {"collision.restitutio=0.5,0.8", "collision.restitutio"},  // unknown key: the loader's message
        {"collision.restitution=0.5,1.5", "collision.restitution"},  // a value out of range
        {"particles.count=5:1:2", "particles.count"},              // stop below start
        {"particles.count=1:5:0", "particles.count"},              // step 0
        {"particles.count=", "particles.count"},                    // empty list
        {"particles.count=10,,20", "particles.count"},              // empty value
        {"particles.count", "particles.count"},                     // no '='
        {"particles.seed=1,2", "particles.seed"},                   // --seeds sets it
    };
    for (const auto& c : cases) {
        CAPTURE(c.vary);
        const auto out = dir / "sw";
        const auto r = run_particlebox("sweep friction --vary '" + c.vary + "' --seeds 2 --out " + q(out), "sweep_bad");
        CHECK(r.exit_code == 2);
        CHECK(count_lines(r.err) == 1);
        CHECK(r.err.find("--vary " + c.expect) != std::string::npos);
        CHECK(!fs::exists(out));  // nothing written, nothing run
    }
    // the same key twice, and no SCENE
    auto r = run_particlebox("sweep friction --vary particles.count=5,10 --vary particles.count=20 --out " + q(dir / "sw"));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("varied twice") != std::string::npos);
    r = run_particlebox("sweep --vary particles.count=5,10");
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("SCENE") != std::string::npos);
    fs::remove_all(dir);
}
