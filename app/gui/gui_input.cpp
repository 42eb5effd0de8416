// Keyboard and mouse in the box: pause/step/reset keys, and dragging a
// particle with a spring.
#include "gui_app.hpp"

#include "core/init.hpp"
#include "render/wall_renderer.hpp"

#include <SDL.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <ctime>

namespace pb::gui {

namespace {

std::string timestamp() {
    std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
    return buf;
}

}  // namespace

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
            if (wall_drag_ >= 0) wall_moved_ = true;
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
                } else {
                    // no particle there: an obstacle, moved as a whole
                    const long k = render::wall_at(sim_->scene(), s.time, p, 3.0 * fb_scale_ / view_.scale);
                    if (k >= 0 && static_cast<std::size_t>(k) < edit_.walls.size()) {
                        wall_drag_ = k;
                        wall_grab_ = p;
                        wall_grab_points_ = edit_.walls[k].points;
                        wall_moved_ = false;
                        log_.event("wall_drag", "\"wall\":" + std::to_string(k));
                    }
                }
            }
            break;
        case SDL_MOUSEBUTTONUP:
            if (e.button.button == SDL_BUTTON_LEFT && wall_drag_ >= 0) {
                apply_wall_drag();
                log_.event("wall_release", "\"wall\":" + std::to_string(wall_drag_));
                wall_drag_ = -1;
            }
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

Vec2 GuiApp::mouse_box() const {
    return view_.to_box(Vec2((mouse_x_ - layout_.box.x0) * fb_scale_, (mouse_y_ - layout_.box.y0) * fb_scale_));
}

void GuiApp::apply_wall_drag() {
    if (wall_drag_ < 0 || !wall_moved_) return;
    wall_moved_ = false;
    if (static_cast<std::size_t>(wall_drag_) >= edit_.walls.size()) {
        wall_drag_ = -1;
        return;
    }
    WallParams& w = edit_.walls[wall_drag_];
    w.points = wall_grab_points_;
    const Vec2 delta = mouse_box() - wall_grab_;
    render::translate_wall(w, delta);
    const bool ok = apply_scene(edit_, "walls[" + std::to_string(wall_drag_) + "].points",
                                "{\"dx\":" + json_short(delta.x()) + ",\"dy\":" + json_short(delta.y()) + "}",
                                "wall " + std::to_string(wall_drag_) + " moved");
    // a place the scene rejects: the wall stays where it last was valid
    if (!ok && static_cast<std::size_t>(wall_drag_) < sim_->scene().walls.size())
        w = sim_->scene().walls[wall_drag_];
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
}  // namespace pb::gui
