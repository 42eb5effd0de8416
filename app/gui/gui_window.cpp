// The window: SDL2 for the window, GL 3.3 core context and input; ImGui's
// SDL2 platform backend for the panel's input; render/ for all drawing.
//
// The frame: events -> physics (paced to real time, capped at kPhysicsBudget
// of wall time) -> the ImGui panel, plots and status -> the box drawn by
// ParticleRenderer into its rect -> ImGui drawn by ImGuiGlRenderer -> swap.
#include "gui_app.hpp"

#include "core/parallel.hpp"
#include "core/init.hpp"
#include "core/scene_file.hpp"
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

// Physics wall time allowed per frame: beyond it the loop drops what it owes
// and says "slower than real time" instead of spiralling.
constexpr double kPhysicsBudget = 0.025;  // s
// Most real time a frame may owe (a stalled frame, e.g. a window drag, is not
// caught up).
constexpr double kMaxFrameDebt = 0.1;     // s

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

std::string timestamp() {
    std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
    return buf;
}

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
    sim_ = std::make_unique<Simulation>(scene);
    sim_->set_threads(hardware_threads());  // the particle loops on all cores
    edit_ = scene;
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
    tracker_ = TauTracker(sim_->scene().run.tau_threshold);
    tracker_.start(s.time, mean_speed(s));
    history_.clear();
    const Energies ke = kinetic_energy(s);
    history_.add(s.time, tracker_.ubar(mean_speed(s)).value_or(NAN), ke.translational, ke.rotational);
    // fixed colour scales, so colours mean the same speed all run
    const auto& pp = sim_->scene().particles;
    double vmax = 0, wmax = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        vmax = std::max(vmax, s.velocity[i].norm());
        wmax = std::max(wmax, std::abs(s.omega[i]));
    }
    speed_max_ = std::max(vmax, pp.velocity_distribution == VelocityDistribution::Maxwell ? 2.5 * pp.max_speed
                                                                                          : pp.max_speed);
    omega_max_ = std::max(wmax, pp.max_omega);
    sim_debt_ = 0;
    rate_samples_.clear();
    drag_id_ = -1;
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

render::DrawOptions GuiApp::draw_options() const {
    render::DrawOptions o;
    o.color_mode = static_cast<render::ColorMode>(std::clamp(color_mode_, 0, 2));
    o.speed_max = speed_max_;
    o.omega_max = omega_max_;
    o.outside = render::Rgb{0.075f, 0.08f, 0.095f};
    return o;
}

void GuiApp::set_paused(bool paused) {
    if (paused == paused_) return;
    paused_ = paused;
    sim_debt_ = 0;
    log_.event(paused ? "pause" : "resume");
}

void GuiApp::single_step() {
    if (!paused_) set_paused(true);
    step_once_ = true;
}

void GuiApp::handle_key(int sym) {
    switch (sym) {
        case SDLK_SPACE: set_paused(!paused_); break;
        case SDLK_s:
            if (paused_) single_step();
            break;
        case SDLK_r: reset("key"); break;
        case SDLK_p: pending_screenshot_ = "particlebox-" + sim_->scene().name + "-" + timestamp() + ".png"; break;
        case SDLK_ESCAPE: quit_ = true; break;
        default: break;
    }
}

void GuiApp::handle_event(const SDL_Event& e) {
    const ImGuiIO& io = ImGui::GetIO();
    switch (e.type) {
        case SDL_QUIT: quit_ = true; break;
        case SDL_WINDOWEVENT:
            if (e.window.event == SDL_WINDOWEVENT_CLOSE && e.window.windowID == SDL_GetWindowID(window_)) quit_ = true;
            break;
        case SDL_KEYDOWN:
            if (!e.key.repeat && !io.WantCaptureKeyboard) handle_key(e.key.keysym.sym);
            break;
        case SDL_MOUSEMOTION:
            mouse_x_ = static_cast<float>(e.motion.x);
            mouse_y_ = static_cast<float>(e.motion.y);
            break;
        case SDL_MOUSEBUTTONDOWN:
            mouse_x_ = static_cast<float>(e.button.x);
            mouse_y_ = static_cast<float>(e.button.y);
            if (e.button.button == SDL_BUTTON_LEFT && !io.WantCaptureMouse &&
                layout_.box.contains(mouse_x_, mouse_y_)) {
                const Vec2 p = view_.to_box(Vec2((mouse_x_ - layout_.box.x0) * fb_scale_,
                                                 (mouse_y_ - layout_.box.y0) * fb_scale_));
                const State& s = sim_->state();
                // a little slack so that small particles can be caught
                const long i = particle_at(s, p, 3.0 * fb_scale_ / view_.scale);
                if (i >= 0) {
                    drag_id_ = s.id[i];
                    drag_target_ = p;
                    log_.event("drag", "\"id\":" + std::to_string(drag_id_));
                }
            }
            break;
        case SDL_MOUSEBUTTONUP:
            if (e.button.button == SDL_BUTTON_LEFT && drag_id_ >= 0) {
                const long i = index_of_id(sim_->state(), drag_id_);
                const double v = i >= 0 ? sim_->state().velocity[i].norm() : 0.0;
                log_.event("release", "\"id\":" + std::to_string(drag_id_) + ",\"speed\":" + json_short(v));
                drag_id_ = -1;
            }
            break;
        default: break;
    }
}

void GuiApp::apply_drag(double h_s) {
    if (drag_id_ < 0) return;
    // the target follows the mouse, kept inside the box
    drag_target_ = view_.to_box(Vec2((mouse_x_ - layout_.box.x0) * fb_scale_, (mouse_y_ - layout_.box.y0) * fb_scale_));
    State& s = sim_->edit_state();
    const long i = index_of_id(s, drag_id_);
    if (i < 0) {
        drag_id_ = -1;
        sim_->state_changed();
        return;
    }
    const Scene& sc = sim_->scene();
    const double r = s.radius[i];
    Vec2 target = drag_target_;
    target.x() = std::clamp(target.x(), r, std::max(r, sc.box.width - r));
    target.y() = std::clamp(target.y(), r, std::max(r, sc.box.height - r));
    // fast enough to follow a hand, never more than half a radius per step
    const double diag = std::hypot(sc.box.width, sc.box.height);
    const double max_speed = std::min(3.0 * diag, 0.5 * r / sc.step_dt());
    apply_drag_spring(s, static_cast<std::size_t>(i), target, h_s, 12.0, max_speed);
    sim_->state_changed();
}

void GuiApp::advance_simulation(double real_dt) {
    const auto start = Clock::now();
    const double dt = sim_->scene().integrator.dt;
    auto one_step = [&] {
        sim_->step();
        tracker_.update(sim_->state().time, mean_speed(sim_->state()));
    };
    if (step_once_) {
        step_once_ = false;
        apply_drag(dt);
        one_step();
        log_.event("step", "\"steps\":" + std::to_string(sim_->state().steps));
    } else if (!paused_) {
        if (fast_) {
            // as fast as possible: the whole budget, whatever it buys
            apply_drag(std::max(dt, sim_per_real_ * real_dt));
            do {
                one_step();
            } while (std::chrono::duration<double>(Clock::now() - start).count() < kPhysicsBudget);
        } else {
            sim_debt_ += std::min(real_dt, kMaxFrameDebt) * speed_;
            apply_drag(sim_debt_);
            while (sim_debt_ >= dt) {
                if (std::chrono::duration<double>(Clock::now() - start).count() >= kPhysicsBudget) {
                    // cannot keep up: drop what is owed (re-sync) and say so
                    sim_debt_ = 0;
                    ++resyncs_;
                    behind_ = true;
                    behind_until_ = Clock::now() + std::chrono::milliseconds(1500);
                    break;
                }
                one_step();
                sim_debt_ -= dt;
            }
        }
    }
    if (behind_ && Clock::now() > behind_until_) behind_ = false;

    // plot history and rates
    const State& s = sim_->state();
    if (s.time > history_.t.back()) {
        const Energies ke = kinetic_energy(s);
        history_.add(s.time, tracker_.ubar(mean_speed(s)).value_or(NAN), ke.translational, ke.rotational);
    }
    const auto now = Clock::now();
    rate_samples_.push_back({now, s.steps, sim_->counters().collisions, s.time, s.size()});
    while (rate_samples_.size() > 2 &&
           std::chrono::duration<double>(now - rate_samples_.front().when).count() > 1.0)
        rate_samples_.pop_front();
    const RateSample& a = rate_samples_.front();
    const double span = std::chrono::duration<double>(now - a.when).count();
    if (span > 0.2) {
        steps_per_s_ = (s.steps - a.steps) / span;
        particle_steps_per_s_ = steps_per_s_ * s.size();  // state.steps counts sub-steps
        collisions_per_s_ = (sim_->counters().collisions - a.collisions) / span;
        sim_per_real_ = (s.time - a.t) / span;
    }
}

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
    view_ = particles_.draw(sim_->state(), sim_->scene().box, draw_options(), bw, bh);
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

int GuiApp::run() {
    auto last = Clock::now();
    const double min_frame = opt_.max_fps > 0 ? 1.0 / opt_.max_fps : 0.0;
    while (!quit_) {
        const auto frame_start = Clock::now();
        const double real_dt = std::chrono::duration<double>(frame_start - last).count();
        last = frame_start;
        log_.set_clock(frame_, sim_->state().time);

        SDL_Event e;
        while (SDL_PollEvent(&e)) {
            ImGui_ImplSDL2_ProcessEvent(&e);
            handle_event(e);
        }
        if (frame_ == opt_.set_count_frame) set_count(opt_.set_count_value, "option");

        int ww = 0, wh = 0, dw = 0, dh = 0;
        SDL_GetWindowSize(window_, &ww, &wh);
        SDL_GL_GetDrawableSize(window_, &dw, &dh);
        fb_scale_ = ww > 0 ? static_cast<float>(dw) / ww : 1.0f;
        layout_ = compute_layout(static_cast<float>(ww), static_cast<float>(wh));
        view_ = render::fit_box(sim_->scene().box, std::max(1, static_cast<int>(std::round(layout_.box.w() * fb_scale_))),
                                std::max(1, static_cast<int>(std::round(layout_.box.h() * fb_scale_))), draw_options());

        const auto t0 = Clock::now();
        advance_simulation(real_dt);
        log_.set_clock(frame_, sim_->state().time);
        const auto t1 = Clock::now();
        ImGui_ImplSDL2_NewFrame();
        {
            // While a button is held, ImGui 1.86's SDL backend reads the pointer
            // from SDL_GetGlobalMouseState, which SDL 2.26 on X11 refreshes only
            // on XInput2 raw motion -- never sent for synthetic (XTEST) input,
            // so drags froze under xdotool. SDL's motion events are right.
            ImGuiIO& io = ImGui::GetIO();
            if ((io.MouseDown[0] || io.MouseDown[1] || io.MouseDown[2]) && mouse_x_ >= 0)
                io.MousePos = ImVec2(mouse_x_, mouse_y_);
        }
        ImGui::NewFrame();
        build_ui();
        ImGui::Render();
        const auto t2 = Clock::now();
        draw_frame();
        if (frame_ == opt_.screenshot_frame && !opt_.screenshot_file.empty()) take_screenshot(opt_.screenshot_file);
        if (!pending_screenshot_.empty()) {
            take_screenshot(pending_screenshot_);
            pending_screenshot_.clear();
        }
        const auto t3 = Clock::now();
        SDL_GL_SwapWindow(window_);
        const auto t4 = Clock::now();

        auto sec = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
        times_ = {sec(t0, t1), sec(t1, t2), sec(t2, t3), sec(t3, t4), real_dt};
        // smoothed for display (about 0.5 s at 60 Hz)
        const double k = frame_ == 0 ? 1.0 : 0.05;
        times_avg_.sim += k * (times_.sim - times_avg_.sim);
        times_avg_.ui += k * (times_.ui - times_avg_.ui);
        times_avg_.draw += k * (times_.draw - times_avg_.draw);
        times_avg_.swap += k * (times_.swap - times_avg_.swap);
        if (frame_ > 0) times_avg_.total += (frame_ == 1 ? 1.0 : k) * (real_dt - times_avg_.total);

        ++frame_;
        if (opt_.exit_after_frames >= 0 && frame_ >= opt_.exit_after_frames) quit_ = true;
        if (min_frame > 0) {
            const double spent = sec(frame_start, Clock::now());
            if (spent < min_frame)
                std::this_thread::sleep_for(std::chrono::duration<double>(min_frame - spent));
        }
    }
    log_.set_clock(frame_, sim_->state().time);
    log_.event("exit", "\"frames\":" + std::to_string(frame_) + ",\"steps\":" + std::to_string(sim_->state().steps) +
                           ",\"particles\":" + std::to_string(sim_->state().size()) +
                           ",\"resyncs\":" + std::to_string(resyncs_) +
                           ",\"ms\":{\"frame\":" + json_short(times_avg_.total * 1e3) + ",\"sim\":" +
                           json_short(times_avg_.sim * 1e3) + ",\"ui\":" + json_short(times_avg_.ui * 1e3) +
                           ",\"draw\":" + json_short(times_avg_.draw * 1e3) + ",\"swap\":" +
                           json_short(times_avg_.swap * 1e3) + "}" + ",\"steps_per_s\":" +
                           json_short(steps_per_s_) + ",\"sim_per_real\":" + json_short(sim_per_real_));
    save_on_exit();
    return 0;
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
