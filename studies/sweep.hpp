// A sweep: a grid of varied scene keys times K seeds (README.md "Sweeps").
// Axes are parsed from KEY=V1,V2,... (commas inside brackets belong to the
// value), KEY=START:STOP:STEP (STOP included) or linked keys K1+K2=...; the
// grid's first axis is outermost; run ids are c<combination>_s<seed>.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace pb::studies {

struct Axis {
    std::string key;                  // "k" or linked keys "k1+k2" (all set to each value)
    std::vector<std::string> values;  // exactly as passed to --set key=value

    std::vector<std::string> keys() const;
};

// Throws SceneError naming "--vary SPEC" on a malformed spec.
Axis parse_axis(const std::string& spec);

// Splits at commas outside brackets and quotes, each part trimmed.
std::vector<std::string> split_values(const std::string& list);

struct RunSpec {
    std::string id;
    std::size_t combo = 0;            // index into the grid, first axis outermost
    std::vector<std::string> values;  // one per axis
    int seed = 1;
};

struct Sweep {
    std::string scene;                   // built-in name, or the scene file's absolute path
    std::string scene_name;
    std::vector<std::string> overrides;  // key=value for every run (then run.t_max=T)
    std::vector<Axis> axes;
    int seeds = 1;
    double tau_threshold = 0.2;

    std::size_t combos() const;
    std::vector<std::string> combo_values(std::size_t combo) const;
    std::vector<std::string> combo_overrides(std::size_t combo) const;  // overrides, then the varied keys
    std::vector<RunSpec> runs() const;                                   // combination-major, seeds 1..K
    std::vector<std::string> run_overrides(const RunSpec& run) const;    // ... then particles.seed
    // "key = value, ..." of the axes from `from` on
    std::string combo_label(const std::vector<std::string>& values, std::size_t from = 0) const;
    std::string json() const;            // sweep.json
};

// What describes a sweep before it is checked.
struct SweepSpec {
    std::string scene;                   // a .toml path or a built-in name
    std::vector<std::string> vary;       // axis specs (parse_axis)
    int seeds = 1;
    std::vector<std::string> overrides;  // key=value
    std::string tmax;                    // run.t_max, empty: the scene's
};

// Parses and checks everything, and loads every combination's scene, before
// anything runs; throws SceneError with one line naming the key.
Sweep build_sweep(const SweepSpec& spec);

// Reads sweep.json back; throws SceneError on anything malformed.
Sweep sweep_from_json(const std::filesystem::path& path);

// Creates DIR/runs/ and writes DIR/sweep.json, or checks that the one there
// describes the same sweep (then allowed only if allow_existing). Throws
// SceneError otherwise.
void claim_sweep_dir(const std::filesystem::path& dir, const Sweep& sweep, bool allow_existing);

// A whole, finite number (strtod), e.g. an axis value.
bool number_from_text(const std::string& text, double& value);

// A field of a CSV row, quoted if it must be.
std::string csv_field(const std::string& s);

}  // namespace pb::studies
