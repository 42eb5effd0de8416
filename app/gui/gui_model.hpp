// The window's logic that needs neither SDL nor GL: the event log, particle
// count changes, the mouse spring, the plot history and the remembered
// settings. The window (gui_window.cpp) and panel (gui_panel.cpp) call these.
#pragma once

#include "app/cli/output_files.hpp"  // json_string

#include "core/rng.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pb::gui {

// ---- JSON lines -------------------------------------------------------------

// A JSON number in the shortest form that reads back as the same double
// (0.83, not 0.82999999999999996); null when not finite.
std::string json_short(double value);

// One JSON object per line: {"frame":..,"t":..,"event":..,<fields>}. Each
// line is flushed, so a test can read the log while the window runs.
class EventLog {
public:
    EventLog() = default;
    ~EventLog();
    EventLog(const EventLog&) = delete;
    EventLog& operator=(const EventLog&) = delete;

    // Throws SceneError naming the file when it cannot be created.
    void open(const std::string& path);
    bool enabled() const { return file_ != nullptr; }

    void set_clock(long frame, double t_s) { frame_ = frame; t_ = t_s; }
    // fields: already-formatted `"key":value` pairs joined by commas (or "").
    void event(const std::string& name, const std::string& fields = "");
    // {"event":"set","key":key,"value":value}
    void set(const std::string& key, double value);
    void set(const std::string& key, const std::string& value);
    void set_bool(const std::string& key, bool value);

private:
    std::FILE* file_ = nullptr;
    long frame_ = 0;
    double t_ = 0.0;
};

// ---- particle count ---------------------------------------------------------

struct CountChange {
    std::size_t before = 0, after = 0;  // N
    bool fitted = true;                 // false: the box had no room for all that were asked
};

// Makes the state hold `target` particles without restarting: removes those
// with the highest ids (the last ones added), or adds new ones at random
// places where they overlap nothing (walls: fully inside), with radius,
// density, speed and spin drawn by the scene's generator (core/generator.hpp)
// from `rng`, which is advanced: the new ones as a batch move as a scene's
// generated particles start (maxwell: zero momentum, mean speed max_speed).
// Ids stay 0..N-1. Calls sim.state_changed(). The scene's particles.count is
// not touched (the caller keeps it in step).
CountChange set_particle_count(Simulation& sim, std::size_t target, Rng& rng);

// The N slider's random stream for a scene: from its seed, but not the
// stream of its initial state.
Rng count_rng_for(const Scene& scene);

// The most particles that random placement can reasonably reach in the
// scene's box (area fraction about 0.5 of the mean radius).
long count_capacity(const Scene& scene);

// ---- the mouse spring ---------------------------------------------------------

// Pulls particle i towards target over h simulated seconds: the velocity
// relaxes (exactly, so any h is stable) towards rate * (target - x), then is
// capped at max_speed. Applied between steps; on release the particle keeps
// its last velocity (it is thrown).
void apply_drag_spring(State& state, std::size_t i, const Vec2& target, double h_s,
                       double rate_per_s, double max_speed);

// Index of the particle whose disk contains p (the nearest centre wins), or -1.
long particle_at(const State& state, const Vec2& p, double slack_m = 0.0);
// Index of the particle with this id, or -1.
long index_of_id(const State& state, std::int32_t id);

// ---- plot history -------------------------------------------------------------

struct History {
    std::vector<double> t, ubar, ke_trans, ke_rot, pe;  // s, -, J, J, J (pe: gravity with buoyancy)
    struct Mark {
        double t = 0.0;      // s
        std::string label;   // e.g. "e = 0.83"
    };
    std::vector<Mark> marks;  // parameter changes during the run
    double min_spacing = 0.0; // s between kept points (grows as the history is thinned)

    void clear();
    // Keeps at most max_points by dropping every other point when full.
    void add(double t_s, double ubar_value, double ke_t, double ke_r, double pe_j, std::size_t max_points = 20000);
    // First index with t >= t_from.
    std::size_t first_at(double t_from) const;
};

// ---- live measurements (physics.md 11.2) ---------------------------------------------

// The distribution of the peculiar speeds |v_i - u| (u the centre-of-mass
// velocity) as a probability density over `bins` equal bins of [0, v_max]
// (speeds beyond v_max are counted in the normalisation, not drawn), with kT
// from core's granular_temperature.
struct SpeedHistogram {
    std::vector<double> edges;    // bins + 1, m/s
    std::vector<double> density;  // bins, s/m: count / (N * bin width)
    double kT = 0.0;              // J
    std::size_t n = 0;
};
SpeedHistogram speed_histogram(const State& s, int bins, double v_max);

// The 2D Maxwell-Boltzmann speed density at temperature kT (physics.md 11.2),
// p(v) = (m v / kT) exp(-m v^2 / (2 kT)) for one mass. For a mixture the same
// kT is given to every species (equipartition, what a mixture relaxes to) and
// the curve is the number-weighted sum over species; masses are pooled into
// at most 24 logarithmic classes (their mean mass each), so a continuous size
// distribution costs 24 terms, and one mass gives the single curve exactly.
struct MaxwellCurve {
    std::vector<double> mass, weight;  // kg, number fraction (sum 1)
    double kT = 0.0;                   // J
    double operator()(double v) const;
};
MaxwellCurve maxwell_curve(const State& s, double kT);

// A coarse field binned from particle centres into nx x ny cells of the box
// (physics.md 11.2), averaged in time: every accumulate() keeps `keep` of the
// old sums (0: the current state alone). Empty cells read NaN.
enum class FieldKind { Off, Density, Speed, Temperature };
class FieldGrid {
public:
    void reset(int nx, int ny, double width, double height);
    void accumulate(const State& s, double keep);
    // number density (1/m^2), mean speed |v| (m/s) or kT about the cell's own
    // mean velocity (J) of cell (i, j), j = 0 at the floor
    double value(FieldKind kind, int i, int j) const;
    int nx() const { return nx_; }
    int ny() const { return ny_; }

private:
    int nx_ = 0, ny_ = 0;
    double width_ = 1.0, height_ = 1.0;
    double weight_ = 0.0;  // sum of the weights the sums carry (frames averaged)
    std::vector<double> count_, speed_, mass_, px_, py_, ke_;
};

// ---- remembered settings ----------------------------------------------------------

// $XDG_CONFIG_HOME/particlebox, else $HOME/.config/particlebox; empty if
// neither variable is set (nothing is then remembered). Never the working
// directory.
std::filesystem::path config_dir();

struct Settings {
    int window_w = 1280, window_h = 800;  // window (not drawable) size
    std::string scene;                    // last scene: built-in name or file path
    int color_mode = 1;                   // render::ColorMode (flat, speed, spin, group)
    int history = 2;                      // index into the history-length choices
    double speed = 1.0;                   // simulated s per real s; 0: as fast as possible
    bool show_plots = true;
};

// key = value lines; unknown keys and bad lines are ignored.
Settings load_settings(const std::filesystem::path& file);
void save_settings(const std::filesystem::path& file, const Settings& settings);

// ---- state dump ----------------------------------------------------------------

// id,x,y,vx,vy,angle,omega,radius,mass in id order (like final_state.csv).
void write_state_csv(const std::string& path, const State& state);

}  // namespace pb::gui
