// The window's internals, shared by gui_window.cpp (SDL, layout, drawing),
// gui_loop.cpp (the frame loop), gui_input.cpp (keys, mouse), gui_panel.cpp
// (the control panel), gui_plots.cpp (plots, status line, box overlay) and
// gui_control.cpp (the simulation controls the panel calls).
// Private to the app: include only from app/gui*.cpp.
#pragma once

#include "gui.hpp"
#include "gui_model.hpp"

#include "core/metrics.hpp"
#include "core/rng.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"
#include "render/gl_loader.hpp"
#include "render/plot.hpp"
#include "render/draw_data_renderer.hpp"
#include "render/particle_renderer.hpp"
#include "render/run_frame.hpp"

#include <chrono>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

struct SDL_Window;
struct ImDrawList;
union SDL_Event;

namespace pb::gui {

using Clock = std::chrono::steady_clock;

// A rectangle in window coordinates (points, y down).
struct Rect {
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    float w() const { return x1 - x0; }
    float h() const { return y1 - y0; }
    bool contains(float x, float y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// Where the parts of the window go, recomputed every frame from its size.
struct Layout {
    Rect panel;   // controls, left
    Rect plots;   // Ubar and energy plots, right (empty when hidden)
    Rect status;  // status line, bottom of the middle and right columns
    Rect box;     // the particle view, what is left
};

// Wall-time split of one frame, seconds.
struct FrameTimes {
    double sim = 0, ui = 0, draw = 0, swap = 0, total = 0;
};

class GuiApp {
public:
    explicit GuiApp(const GuiOptions& options);
    ~GuiApp();
    GuiApp(const GuiApp&) = delete;
    GuiApp& operator=(const GuiApp&) = delete;

    // Loads the scene (SceneError on bad input) and opens the window
    // (std::runtime_error when no window or GL 3.3 context can be had).
    void open();
    int run();  // the loop; returns the exit code

private:
    // ---- gui_input.cpp ----
    void handle_event(const SDL_Event& event);
    void handle_key(int sym);
    void apply_drag(double h_s);
    void apply_wall_drag();          // the dragged obstacle follows the mouse (set_scene)
    Vec2 mouse_box() const;          // the mouse in box metres
    // ---- gui_loop.cpp ----
    void advance_simulation(double real_dt);
    // ---- gui_window.cpp ----
    void draw_frame();
    void take_screenshot(const std::string& path);
    void save_on_exit();
    Layout compute_layout(float width, float height) const;
    const render::DrawOptions& draw_options() const;  // this frame's (update_draw_options)
    void update_draw_options();  // once a frame: the colour scale follows the state

    // ---- gui_panel.cpp ----
    void build_ui();
    void build_panel();
    void build_boundaries();         // floor vibration, outlets, obstacles
    std::string real_time_text() const;  // "running at 0.40x real time"
    void log_widget(const char* key);  // records the last item's rect for the layout log
    // ---- gui_measure.cpp ----
    void build_measurements();        // the panel's Measurements section
    void update_measurements();       // once a frame after the physics: kT, pressure, the field
    void draw_speed_histogram(ImDrawList* dl, const render::PixelRect& rect, float font_px);
    void build_field_overlay(ImDrawList* dl);   // the field's cells over the box
    void build_velocity_arrows(ImDrawList* dl);
    void update_trails();                        // once a frame after the physics: the tracked centres
    void build_trails(ImDrawList* dl);           // their recent paths over the box
    render::ColorRange field_color_range() const;  // of the last drawn field
    // ---- gui_plots.cpp ----
    void build_plots();
    void build_status();
    void build_box_overlay();

    // ---- simulation control (gui_control.cpp) ----
    // Validates `edited` and applies it live (set_scene), logging `key` =
    // value; on SceneError shows the message in red and keeps the old scene.
    bool apply_scene(const Scene& edited, const std::string& key, const std::string& value_json,
                     const std::string& mark_label);
    // A slider over one value of edit_ (value points into it), applied live
    // as `key`; the plot mark reads "<mark> = <value in mark_format>".
    void build_flow();
    void scene_slider(const char* label, double* value, double lo, double hi, const char* format, bool log_scale,
                      const char* key, const char* mark, const char* mark_format);
    // A slider over a value that needs a new initial state (radius, box
    // size): edits edit_ while dragged, restarts from it on release.
    void restart_slider(const char* label, double* value, double lo, double hi, const char* format,
                        bool log_scale, const char* key);
    // Restarts from edit_ (a new initial state) after an edit of `key`; on
    // failure shows why and edit_ goes back to the running scene.
    bool restart_with(const std::string& key, const std::string& value_json);
    void set_density(double density);   // particles.density live: the masses follow
    void set_radius(double radius);     // the [particles] sizes scaled to this largest radius (edit_)
    // A plot mark at the current time; edits in quick succession share one.
    void mark_change(const std::string& label);
    void set_count(long n, const char* source);
    // Opens or shuts outlet i of the loaded scene: shut ones are left out of
    // the scene given to set_scene.
    void set_outlet_open(std::size_t i, bool open);
    void reset_outlets(const Scene& loaded);
    bool reset(const char* why);
    bool load_new_scene(const std::string& name_or_path);
    void set_paused(bool paused);
    void single_step();
    void restart_tracking();

    GuiOptions opt_;
    Settings settings_;
    std::filesystem::path config_dir_;
    std::string imgui_ini_path_;

    SDL_Window* window_ = nullptr;
    void* gl_context_ = nullptr;
    render::GlFunctions gl_;       // straight from SDL_GL_GetProcAddress
    render::GlFunctions box_gl_;   // the same with Viewport/Scissor offset into the box rect
    render::ParticleRenderer particles_;
    render::ImGuiGlRenderer imgui_renderer_;
    bool imgui_ready_ = false;

    // the simulation and what the panel edits
    std::string scene_ref_;         // built-in name or path, as loaded
    std::unique_ptr<Simulation> sim_;
    Scene edit_;                    // the panel's copy (may hold an invalid edit)
    std::string error_;             // the last SceneError, shown in red
    std::string notice_;            // a passing message (screenshot written, ...)
    Clock::time_point notice_until_{};
    TauTracker tracker_;
    History history_;
    Rng count_rng_{1};
    double gravity_g_ = 9.81;       // |g| used when gravity is switched on, m/s^2
    // the colour scale of the frames of `particlebox run` (follows the run);
    // draw_ is this frame's options from it
    render::RunColorScale color_scale_;
    render::DrawOptions draw_;

    // running
    long frame_ = 0;
    bool paused_ = false;
    bool step_once_ = false;
    bool quit_ = false;
    double speed_ = 1.0;            // simulated s per real s
    bool fast_ = false;             // as fast as possible
    double sim_debt_ = 0.0;         // simulated seconds owed to real time
    bool behind_ = false;           // the last frames could not keep up
    Clock::time_point behind_until_{};
    long resyncs_ = 0;
    Clock::time_point last_change_{};  // of a parameter: a new plot mark after a pause in edits

    // live measurements (gui_measure.cpp)
    double kT_ = 0.0;                   // J, granular_temperature of the current state
    double pressure_ = NAN;             // N/m, the virial pressure over the last interval (NaN: none yet)
    std::vector<double> wall_pressure_; // N/m, box sides then obstacles
    Clock::time_point last_pressure_{};
    bool show_histogram_ = true;
    int field_kind_ = 0;                // FieldKind
    int field_cells_ = 16;              // across the longer side
    FieldGrid field_;
    double field_t_ = -1.0;             // simulated time of the last accumulation
    double field_top_ = 1.0;            // top of the field's colour scale (last drawn)
    double field_mean_ = NAN;           // mean over the cells (last drawn; density: N/A)
    double hist_vmax_ = 0.0;            // m/s, the histogram's axis (kept steady)
    bool hist_drawn_ = false;           // the histogram was drawn (a frame, for the log)
    bool show_arrows_ = false;
    // Trails: the recent centres of every stride-th id (a stable choice while
    // particles come and go), oldest first, in box metres.
    bool show_trails_ = false;
    std::int32_t trail_stride_ = 1;
    double trail_t_ = -1.0;                          // simulated time of the last sample
    std::map<std::int32_t, std::deque<Vec2>> trails_;
    Clock::time_point last_rate_log_{};
    double physics_budget_ = 0.025;
    double physics_credit_ = 0.0;       // s the physics may still spend (advance_simulation)     // s of physics per frame, adapted to what drawing leaves

    // measurements (rolling, for the status line)
    FrameTimes times_, times_avg_;
    struct RateSample {
        Clock::time_point when;
        std::int64_t steps, collisions;
        double t;
        std::size_t n;
    };
    std::deque<RateSample> rate_samples_;
    double steps_per_s_ = 0, particle_steps_per_s_ = 0, collisions_per_s_ = 0, sim_per_real_ = 0;

    // mouse
    Layout layout_;
    float fb_scale_ = 1.0f;         // drawable pixels per window point
    render::BoxView view_;          // in box-viewport pixels
    std::int32_t drag_id_ = -1;
    Vec2 drag_target_ = Vec2::Zero();
    long wall_drag_ = -1;                 // index into edit_.walls of the obstacle being dragged
    Vec2 wall_grab_ = Vec2::Zero();       // where it was grabbed, box m
    std::vector<Vec2> wall_grab_points_;  // its points then
    bool wall_moved_ = false;             // the mouse moved since the last apply
    std::vector<OutletParams> all_outlets_;  // every outlet of the loaded scene
    std::vector<char> outlet_open_;          // which of them are open
    float mouse_x_ = -1, mouse_y_ = -1;
    std::string pending_screenshot_;

    // panel state
    int history_choice_ = 2;
    int color_mode_ = 1;
    bool show_plots_ = true;
    char open_path_[512] = {0};
    int seed_input_ = 1;

    // test hooks
    EventLog log_;
    std::vector<std::pair<std::string, Rect>> widget_rects_;
    bool layout_logged_ = false;
    int logged_w_ = 0, logged_h_ = 0;
};

}  // namespace pb::gui
