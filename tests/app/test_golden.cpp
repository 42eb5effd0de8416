// Golden outputs: every built-in scene, run briefly through the real binary,
// gives the same final_state.csv and timeseries.csv, byte for byte, as the
// build these hashes were pinned on. A refactor that changes any bit of any
// result (the order of a sum, a pass, a random draw) fails here; a change
// that means to alter results re-pins them, and says so in its commit.
//
// Re-pin: PB_GOLDEN_PRINT=1 build/tests/test_app -tc='golden*' prints the table.

#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// FNV-1a, 64 bits: enough to tell two files apart, and stable everywhere.
std::uint64_t fnv1a(const std::string& bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

struct GoldenCase {
    const char* label;
    const char* args;              // after `run`, before --out
    std::uint64_t final_state;     // fnv1a of final_state.csv
    std::uint64_t timeseries;      // fnv1a of timeseries.csv
};

// Each built-in scene for 1 s on one thread, and the integrators, boundaries
// and models the built-in scenes do not exercise on their own.
const std::vector<GoldenCase>& golden_cases() {
    static const std::vector<GoldenCase> cases = {
        {"friction", "friction --tmax 1 --threads 1",
         0xd1f3305111294f2bull, 0xfc5ccf9d6a3e090aull},
        {"restitution", "restitution --tmax 1 --threads 1",
         0x9a51209f86b06effull, 0xe79e06a67c745f6full},
        {"report-original", "report-original --tmax 1 --threads 1",
         0x022971a111f03c97ull, 0xce82612167646ba1ull},
        {"passive-forces", "passive-forces --tmax 1 --threads 1",
         0x458a6f99f361d885ull, 0x6fa1ed9c693d5066ull},
        {"particle-count", "particle-count --tmax 1 --threads 1",
         0xd1f3305111294f2bull, 0xfc5ccf9d6a3e090aull},
        {"fluid", "fluid --tmax 1 --threads 1",
         0x1c0ee1125c615997ull, 0x65ca82f25fd6529cull},
        {"haff", "haff --tmax 1 --threads 1",
         0x23a9a4cee7cc6081ull, 0xadbf735806711167ull},
        {"gas", "gas --tmax 1 --threads 1",
         0xd1c674a439076e8cull, 0x3ef1f98329bf9ceaull},
        {"pile", "pile --tmax 1 --threads 1",
         0xf0babeeec7043195ull, 0x07d2fdf07b1c394dull},
        {"bounce", "bounce --tmax 1 --threads 1",
         0x762dd381302839bfull, 0xebd9999faf419610ull},
        {"friction-event-driven",
         "friction --tmax 2 --set integrator.method=\\\"event-driven\\\" --set integrator.dt=0.01 --threads 1",
         0x161a63109fcacc79ull, 0xc8ebfc8c0413d73cull},
        {"haff-event-driven", "haff --tmax 0.5 --set integrator.method=\\\"event-driven\\\" --threads 1",
         0x14af19a4a5edaf8eull, 0xefa07a811d99bbefull},
        {"bounce-event-driven", "bounce --tmax 2 --set integrator.method=\\\"event-driven\\\" --threads 1",
         0xe72608e6f4f51462ull, 0x438d1454e7992139ull},
        {"gas-20000-two-threads",
         "gas --tmax 0.2 --set particles.count=20000 --set particles.radius=0.005 --threads 2",
         0xb206fa1d279950c7ull, 0x29ca4d4905134005ull},
        {"friction-verlet", "friction --tmax 2 --set integrator.method=\\\"velocity-verlet\\\" --threads 1",
         0xb5ff7453167e7f00ull, 0xb6d1ada37ce2e84eull},
        {"friction-periodic", "friction --tmax 2 --set box.boundary=\\\"periodic\\\" --threads 1",
         0x2240de109b73299dull, 0x8c902d227eaceacbull},
        {"friction-report-walls", "friction --tmax 2 --set box.wall_model=\\\"report\\\" --threads 1",
         0xc9c734a93eab9fabull, 0x1782868d01bd3721ull},
        {"fluid-glycerol", "fluid --tmax 1 --set fluid.preset=\\\"glycerol\\\" --threads 1",
         0xe502cda0a2a92fbaull, 0x76ebda23999a1fc6ull},
        // the second stage's scenes: flows, mixtures, moving and open boundaries, shear, event-driven measures
        {"taylor-green", "taylor-green --tmax 1 --threads 1", 
         0x1d4823b05f8aed45ull, 0xc70a6be4d1498736ull},
        {"settling-cells", "settling-cells --tmax 1 --threads 1", 
         0x1d0fb49ad1a8ef91ull, 0x40e5ca34a3c11464ull},
        {"channel", "channel --tmax 0.5 --threads 1", 
         0x16d57876aa0636ccull, 0x2543dbe7324faa3full},
        {"shear-flow", "shear-flow --tmax 1 --threads 1", 
         0x24321a670163a38full, 0x87f08e8b92c50d39ull},
        {"sediment", "sediment --tmax 1 --threads 1", 
         0xc3e347c7795a8566ull, 0xaf530e4fafa232a7ull},
        {"bidisperse", "bidisperse --tmax 0.5 --threads 1", 
         0x8234540718582976ull, 0x1c02014d1af18a1dull},
        {"vibrated-bed", "vibrated-bed --tmax 0.5 --threads 1", 
         0x553d9312b6b5d730ull, 0x460ad1febd0e0357ull},
        {"couette", "couette --tmax 0.3 --threads 1", 
         0x76d61dfee2ad705aull, 0xae20a9c21a1d6fa5ull},
        {"simple-shear", "simple-shear --tmax 0.3 --threads 1", 
         0x3b29be17c7a65cd4ull, 0xc2934fea33bd6b80ull},
        {"eos", "eos --tmax 0.5 --threads 1", 
         0x485bb1ce7f33fd74ull, 0x851078b582086e01ull},
        {"hopper", "hopper --tmax 0.5 --threads 1", 
         0xad4521d243fbb7adull, 0x89709ac8fd275554ull},
        {"incline", "incline --tmax 0.5 --threads 1", 
         0x1d65c75541741e64ull, 0x1c68a25495ef348aull},
        {"conveyor", "conveyor --tmax 0.5 --threads 1", 
         0x1a423dabcd8a997aull, 0x18aacb666ee003c3ull},
        {"brazil-nut", "brazil-nut --tmax 0.5 --threads 1", 
         0x1532ca4b36894d99ull, 0xa2913877e99aff91ull},
        {"silo", "silo --tmax 0.2 --threads 1", 
         0xdac86a4b83a22a6aull, 0x6d20a12cef620adeull},
    };
    return cases;
}

}  // namespace

TEST_CASE("golden: the built-in scenes give the pinned results, byte for byte") {
    const bool print = std::getenv("PB_GOLDEN_PRINT") != nullptr;
    const auto dir = pbtest::scratch_dir("golden");
    for (const auto& c : golden_cases()) {
        CAPTURE(c.label);
        const auto out = dir / c.label;
        const auto r = pbtest::run_particlebox(std::string("run ") + c.args + " --quiet --out " + out.string(), c.label);
        REQUIRE(r.exit_code == 0);
        const std::uint64_t fs = fnv1a(pbtest::read_text(out / "final_state.csv"));
        const std::uint64_t ts = fnv1a(pbtest::read_text(out / "timeseries.csv"));
        if (print) {
            std::printf("        {\"%s\", \"...\", 0x%016llxull, 0x%016llxull},\n", c.label,
                        static_cast<unsigned long long>(fs), static_cast<unsigned long long>(ts));
            continue;
        }
        CHECK(fs == c.final_state);
        CHECK(ts == c.timeseries);
    }
    std::filesystem::remove_all(dir);
}
