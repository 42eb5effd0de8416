// The window: SDL2 for the window, GL 3.3 core context and input; ImGui's
// SDL2 platform backend for the panel's input; render/ for all drawing.
// Opening and closing, the layout, drawing the box and screenshots; the frame
// loop is in gui_loop.cpp, input in gui_input.cpp.
#include "gui_app.hpp"

#include "core/parallel.hpp"
#include "core/init.hpp"
#include "core/scene_file.hpp"
#include "render/flow_arrows.hpp"
#include "render/png.hpp"
#include "render/text.hpp"

#include <SDL.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <thread>

namespace pb {

bool display_available() {
    const char* x = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    return (x && *x) || (wayland && *wayland);
}

namespace gui {

namespace {

// Window errors (no display, no GL 3.3): exit code 2 with the run --frames hint.
struct WindowError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// ParticleRenderer draws over the whole viewport it sets, from (0, 0). Handing
// it GL functions whose Viewport and Scissor add an offset places the box in
// its rect of the window with the renderer unchanged.
GLint g_box_x = 0, g_box_y = 0;  // drawable px, GL's bottom-left origin
PFNGLVIEWPORTPROC g_viewport = nullptr;
PFNGLSCISSORPROC g_scissor = nullptr;
void APIENTRY offset_viewport(GLint x, GLint y, GLsizei w, GLsizei h) { g_viewport(x + g_box_x, y + g_box_y, w, h); }
void APIENTRY offset_scissor(GLint x, GLint y, GLsizei w, GLsizei h) { g_scissor(x + g_box_x, y + g_box_y, w, h); }

void* sdl_get_proc(const char* name) { return SDL_GL_GetProcAddress(name); }

std::string sdl_error() { return SDL_GetError(); }

}  // namespace

GuiApp::GuiApp(const GuiOptions& options) : opt_(options) {
    const bool test_layout = opt_.panel_layout == "test";
    if (!opt_.no_config && !test_layout) {
        config_dir_ = config_dir();
        if (!config_dir_.empty()) settings_ = load_settings(config_dir_ / "gui.ini");
    }
    speed_ = settings_.speed > 0 ? settings_.speed : 1.0;
    fast_ = settings_.speed <= 0;
    if (opt_.speed != 1.0 || test_layout) {  // the command line wins over the remembered speed
        speed_ = opt_.speed > 0 ? opt_.speed : 1.0;
        fast_ = opt_.speed <= 0;
    }
    color_mode_ = settings_.color_mode;
    history_choice_ = settings_.history;
    show_plots_ = settings_.show_plots;
    paused_ = opt_.start_paused;
}

GuiApp::~GuiApp() {
    if (imgui_ready_) {
        imgui_renderer_.shutdown();
        ImGui_ImplSDL2_Shutdown();
        ImGui::DestroyContext();  // writes the ini
    }
    particles_.shutdown();
    if (gl_context_) SDL_GL_DeleteContext(static_cast<SDL_GLContext>(gl_context_));
    if (window_) SDL_DestroyWindow(window_);
    SDL_Quit();
}

void GuiApp::open() {
    // the scene first: bad input is exit 2 before any window appears
    scene_ref_ = !opt_.scene.empty() ? opt_.scene : (!settings_.scene.empty() ? settings_.scene : "friction");
    Scene scene;
    try {
        scene = load_scene(scene_ref_, opt_.overrides);
    } catch (const SceneError&) {
        if (!opt_.scene.empty() || scene_ref_ == "friction") throw;
        // the remembered scene is gone: start with the default
        notice_ = "last scene '" + scene_ref_ + "' could not be loaded; opened friction";
        notice_until_ = Clock::now() + std::chrono::seconds(8);
        scene_ref_ = "friction";
        scene = load_scene(scene_ref_, opt_.overrides);
    }
    scene.measure.pressure = true;  // the panel shows it live (a tally of the impulses; the motion is the same)
    sim_ = std::make_unique<Simulation>(scene);
    sim_->set_threads(kAutoThreads);  // the particle loops on all cores unless one is busy (thread_policy.hpp)
    edit_ = scene;
    reset_outlets(scene);
    seed_input_ = static_cast<int>(scene.particles.seed);
    count_rng_ = count_rng_for(scene);
    restart_tracking();
    if (!opt_.log_events.empty()) log_.open(opt_.log_events);

    // the window. Mesa 22's llvmpipe (software GL, as under Xvfb) has a
    // "linear rasteriser" fast path that leaves stale, striped 64 px tiles in
    // window framebuffers (not in OSMesa's); turn it off unless the user set
    // LP_PERF. No effect on hardware drivers.
    setenv("LP_PERF", "no_rast_linear", 0);
    if (SDL_Init(SDL_INIT_VIDEO) != 0) throw WindowError("cannot open the display: " + sdl_error());
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_FLAGS, SDL_GL_CONTEXT_FORWARD_COMPATIBLE_FLAG);
    SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
    SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 0);
    SDL_GL_SetAttribute(SDL_GL_STENCIL_SIZE, 0);

    int w = settings_.window_w, h = settings_.window_h;
    if (opt_.panel_layout == "test") w = 1280, h = 800;
    if (!opt_.size.empty()) {
        int sw = 0, sh = 0;
        char x = 0;
        if (std::sscanf(opt_.size.c_str(), "%d%c%d", &sw, &x, &sh) != 3 || (x != 'x' && x != 'X') || sw < 320 ||
            sh < 240 || sw > 16384 || sh > 16384)
            throw SceneError("--size '" + opt_.size + "': expected WxH with 320 <= W <= 16384, 240 <= H <= 16384");
        w = sw;
        h = sh;
    }
    const std::string title = "particlebox - " + sim_->scene().name;
    window_ = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, w, h,
                               SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI);
    if (!window_) throw WindowError("cannot create an OpenGL 3.3 core window: " + sdl_error());
    SDL_SetWindowMinimumSize(window_, 640, 400);
    gl_context_ = SDL_GL_CreateContext(window_);
    if (!gl_context_) throw WindowError("cannot create an OpenGL 3.3 core context: " + sdl_error());
    SDL_GL_MakeCurrent(window_, static_cast<SDL_GLContext>(gl_context_));
    SDL_GL_SetSwapInterval(1);  // vsync where the driver has it; max_fps caps the rest

    gl_.load(sdl_get_proc);
    box_gl_ = gl_;
    g_viewport = gl_.Viewport;
    g_scissor = gl_.Scissor;
    box_gl_.Viewport = offset_viewport;
    box_gl_.Scissor = offset_scissor;
    particles_.init(box_gl_);

    // ImGui: SDL2 platform backend for input, our own GL renderer
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    imgui_ready_ = true;
    ImGuiIO& io = ImGui::GetIO();
    io.LogFilename = nullptr;
    io.IniFilename = nullptr;
    if (!config_dir_.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(config_dir_, ec);
        imgui_ini_path_ = (config_dir_ / "imgui.ini").string();
        io.IniFilename = imgui_ini_path_.c_str();
    }
    int dw = 0, dh = 0;
    SDL_GL_GetDrawableSize(window_, &dw, &dh);
    SDL_GetWindowSize(window_, &w, &h);
    fb_scale_ = w > 0 ? static_cast<float>(dw) / w : 1.0f;
    render::add_text_fonts(io.Fonts);
    ImGui_ImplSDL2_InitForOpenGL(window_, gl_context_);
    imgui_renderer_.init(gl_);
    // the panel's font: 15 pt, from the atlas size closest to it in pixels
    {
        ImFont* best = io.Fonts->Fonts[0];
        const float want = 16.0f * fb_scale_;
        for (ImFont* f : io.Fonts->Fonts)
            if (std::abs(f->FontSize - want) < std::abs(best->FontSize - want)) best = f;
        io.FontDefault = best;
        io.FontGlobalScale = 15.0f / best->FontSize;
    }
    ImGui::StyleColorsDark();
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 0.0f;
    style.FrameRounding = 3.0f;
    style.GrabRounding = 3.0f;
    style.WindowBorderSize = 0.0f;
    style.ItemSpacing = ImVec2(8, 5);
    style.Colors[ImGuiCol_WindowBg] = ImVec4(0.10f, 0.11f, 0.13f, 1.0f);

    int wx = 0, wy = 0;
    SDL_GetWindowPosition(window_, &wx, &wy);
    log_.set_clock(0, sim_->state().time);
    log_.event("start", "\"scene\":" + json_string(sim_->scene().name) +
                            ",\"particles\":" + std::to_string(sim_->state().size()) +
                            ",\"gl\":" + json_string(render::gl_description(gl_)));
}

void GuiApp::restart_tracking() {
    const State& s = sim_->state();
    tracker_ = TauTracker(sim_->scene().run);  // the threshold and run.ubar_reference
    tracker_.start(s.time, mean_speed(s));
    history_.clear();
    const Energies ke = kinetic_energy(s);
    history_.add(s.time, tracker_.ubar(mean_speed(s)).value_or(NAN), ke.translational, ke.rotational,
                     sim_->potential_energy());
    // the frames' colour scale, from this state on (physics.md-free: render/run_frame)
    color_scale_ = render::RunColorScale(static_cast<render::ColorMode>(std::clamp(color_mode_, 0, 3)));
    update_draw_options();
    pressure_ = NAN;
    wall_pressure_.clear();
    sim_->reset_interval();
    last_pressure_ = Clock::now();
    field_t_ = -1.0;
    sim_debt_ = 0;
    rate_samples_.clear();
    drag_id_ = -1;
    wall_drag_ = -1;
}

Layout GuiApp::compute_layout(float width, float height) const {
    Layout L;
    const float panel_w = std::clamp(std::round(width * 0.27f), 300.0f, 380.0f);
    const float plots_w = show_plots_ ? std::clamp(std::round(width * 0.31f), 260.0f, 480.0f) : 0.0f;
    const float status_h = 48.0f;
    L.panel = {0, 0, panel_w, height};
    L.status = {panel_w, height - status_h, width, height};
    L.plots = {width - plots_w, 0, width, height - status_h};
    L.box = {panel_w, 0, width - plots_w, height - status_h};
    return L;
}

void GuiApp::update_draw_options() {
    const State& s = sim_->state();
    draw_ = color_scale_.next(s, s.time);
    render::add_group_legend(sim_->scene(), s, draw_);
    draw_.outside = render::Rgb{0.075f, 0.08f, 0.095f};
    // small disks as GL points (cheaper on software GL); PARTICLEBOX_GUI_QUADS=1
    // keeps the frames' quads, to compare (docs/performance.md, "The window")
    static const bool quads = [] {
        const char* v = std::getenv("PARTICLEBOX_GUI_QUADS");
        return v && *v && std::string(v) != "0";
    }();
    draw_.small_disks_as_points = !quads;
}

const render::DrawOptions& GuiApp::draw_options() const { return draw_; }

void GuiApp::draw_frame() {
    int dw = 0, dh = 0;
    SDL_GL_GetDrawableSize(window_, &dw, &dh);
    const Rect& b = layout_.box;
    const int bx = static_cast<int>(std::round(b.x0 * fb_scale_));
    const int by = static_cast<int>(std::round(b.y0 * fb_scale_));
    const int bw = std::max(1, static_cast<int>(std::round(b.w() * fb_scale_)));
    const int bh = std::max(1, static_cast<int>(std::round(b.h() * fb_scale_)));
    g_box_x = bx;
    g_box_y = dh - (by + bh);
    // clears the whole window (the panels cover the rest), then the box
    render::DrawOptions options = draw_options();
    render::FlowSamples flow;  // a flowing fluid: its arrows beneath the particles
    if (sim_->forces().has_flow()) {
        flow = render::sample_flow(sim_->forces().flow(), sim_->scene().box, sim_->state().time);
        options.flow = &flow;
    }
    view_ = particles_.draw(sim_->state(), sim_->scene(), options, bw, bh);
    gl_.Viewport(0, 0, dw, dh);
    imgui_renderer_.render(ImGui::GetDrawData());
}

void GuiApp::take_screenshot(const std::string& path) {
    int dw = 0, dh = 0;
    SDL_GL_GetDrawableSize(window_, &dw, &dh);
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(dw) * dh * 4);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.ReadPixels(0, 0, dw, dh, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    // GL rows run bottom to top; PNG rows top to bottom
    const std::size_t row = static_cast<std::size_t>(dw) * 4;
    std::vector<std::uint8_t> line(row);
    for (int y = 0; y < dh / 2; ++y) {
        std::uint8_t* a = rgba.data() + y * row;
        std::uint8_t* c = rgba.data() + (dh - 1 - y) * row;
        std::copy(a, a + row, line.data());
        std::copy(c, c + row, a);
        std::copy(line.data(), line.data() + row, c);
    }
    for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
    try {
        render::write_png(path, dw, dh, rgba);
        notice_ = "screenshot: " + path;
        log_.event("screenshot", "\"file\":" + json_string(path) + ",\"width\":" + std::to_string(dw) +
                                     ",\"height\":" + std::to_string(dh));
    } catch (const render::PngError& e) {
        notice_ = e.what();
        log_.event("screenshot_failed", "\"file\":" + json_string(path));
    }
    notice_until_ = Clock::now() + std::chrono::seconds(4);
}

void GuiApp::save_on_exit() {
    if (!opt_.dump_state.empty()) write_state_csv(opt_.dump_state, sim_->state());
    if (config_dir_.empty()) return;
    int w = 0, h = 0;
    SDL_GetWindowSize(window_, &w, &h);
    if (!(SDL_GetWindowFlags(window_) & (SDL_WINDOW_MAXIMIZED | SDL_WINDOW_FULLSCREEN))) {
        settings_.window_w = w;
        settings_.window_h = h;
    }
    settings_.scene = scene_ref_;
    settings_.color_mode = color_mode_;
    settings_.history = history_choice_;
    settings_.speed = fast_ ? 0.0 : speed_;
    settings_.show_plots = show_plots_;
    try {
        std::filesystem::create_directories(config_dir_);
        save_settings(config_dir_ / "gui.ini", settings_);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "particlebox gui: settings not saved: %s\n", e.what());
    }
}

}  // namespace gui

int gui_command(const GuiOptions& options) {
    const char* hint = "without a display, render frames off-screen with 'particlebox run --frames SCENE'";
    if (!display_available()) {
        std::fprintf(stderr, "particlebox gui: no display (DISPLAY and WAYLAND_DISPLAY are unset); %s\n", hint);
        return 2;
    }
    if (options.panel_layout != "default" && options.panel_layout != "test") {
        std::fprintf(stderr, "particlebox gui: --panel-layout '%s': accepted: default | test\n",
                     options.panel_layout.c_str());
        return 2;
    }
    try {
        gui::GuiApp app(options);
        app.open();
        return app.run();
    } catch (const gui::WindowError& e) {
        std::fprintf(stderr, "particlebox gui: %s; %s\n", e.what(), hint);
        return 2;
    }
}

}  // namespace pb
