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
    std::vector<double> t, ubar, ke_trans, ke_rot;  // s, -, J, J
    struct Mark {
        double t = 0.0;      // s
        std::string label;   // e.g. "e = 0.83"
    };
    std::vector<Mark> marks;  // parameter changes during the run
    double min_spacing = 0.0; // s between kept points (grows as the history is thinned)

    void clear();
    // Keeps at most max_points by dropping every other point when full.
    void add(double t_s, double ubar_value, double ke_t, double ke_r, std::size_t max_points = 20000);
    // First index with t >= t_from.
    std::size_t first_at(double t_from) const;
};

// ---- remembered settings ----------------------------------------------------------

// $XDG_CONFIG_HOME/particlebox, else $HOME/.config/particlebox; empty if
// neither variable is set (nothing is then remembered). Never the working
// directory.
std::filesystem::path config_dir();

struct Settings {
    int window_w = 1280, window_h = 800;  // window (not drawable) size
    std::string scene;                    // last scene: built-in name or file path
    int color_mode = 1;                   // render::ColorMode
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
