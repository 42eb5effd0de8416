// `particlebox gui [SCENE]`: the interactive window (SDL2 + Dear ImGui).
// The box is drawn by render/'s ParticleRenderer (the code that writes the
// off-screen frames), the panel by ImGui through render/'s ImGuiGlRenderer
// (never ImGui's own OpenGL3 backend: docs/architecture.md, "The GL trap"), the plots by
// render/'s draw_plot (the code that writes ubar.png).
#pragma once

#include <string>
#include <vector>

namespace pb {

struct GuiOptions {
    std::string scene;                       // a .toml path or a built-in name; "" : the last one, else friction
    std::vector<std::string> overrides;      // --set key=value (then --seed)
    std::string size;                        // "WxH" initial window size; "" : remembered or 1280x800
    double speed = 1.0;                      // simulated seconds per real second; 0: as fast as possible
    double max_fps = 120.0;                  // frame-rate cap on top of vsync (0: none)
    bool start_paused = false;
    bool no_config = false;                  // neither read nor write the remembered settings

    // testing
    std::string log_events;                  // JSON lines, one per applied change
    long exit_after_frames = -1;             // quit after this many frames (-1: never)
    long screenshot_frame = -1;              // --screenshot-after N FILE
    std::string screenshot_file;
    long set_count_frame = -1;               // --set-count-after FRAME N (the N slider's code path)
    long set_count_value = -1;
    std::string panel_layout = "default";    // "default" | "test" (fixed, not remembered)
    std::string dump_state;                  // final_state.csv-style dump on exit
};

// True when the environment names a display (X11 or Wayland).
bool display_available();

// Runs the window; returns the exit code (2: no display or bad input).
int gui_command(const GuiOptions& options);

}  // namespace pb
