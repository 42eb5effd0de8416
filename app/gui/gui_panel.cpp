// The control panel (run control and the parameter sliders) and the layout
// log the gui test reads. Applied changes go through gui_control.cpp.
#include "gui_app.hpp"
#include "gui_widgets.hpp"

#include "core/builtin_scenes.hpp"
#include "core/flow_field.hpp"
#include "core/init.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace pb::gui {

void GuiApp::log_widget(const char* key) {
    if (!log_.enabled()) return;
    // the frame only (sliders, combos: the label to its right is not part of it)
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float frame_x1 = std::min(b.x, a.x + std::max(ImGui::CalcItemWidth(), 1.0f));
    widget_rects_.emplace_back(key, Rect{a.x, a.y, std::max(frame_x1, a.x + 1), b.y});
}

void GuiApp::build_ui() {
    widget_rects_.clear();
    build_box_overlay();
    build_panel();
    if (show_plots_) build_plots();
    build_status();

    // the widget rects, once the layout has settled and after each resize,
    // so that a test can click them
    const int w = static_cast<int>(ImGui::GetIO().DisplaySize.x), h = static_cast<int>(ImGui::GetIO().DisplaySize.y);
    if (log_.enabled() && frame_ >= 2 && (!layout_logged_ || w != logged_w_ || h != logged_h_)) {
        layout_logged_ = true;
        logged_w_ = w;
        logged_h_ = h;
        log_.event("layout", "\"width\":" + std::to_string(w) + ",\"height\":" + std::to_string(h) +
                                 ",\"scale\":" + json_short(fb_scale_) + ",\"box\":[" + num(layout_.box.x0, "%.1f") +
                                 "," + num(layout_.box.y0, "%.1f") + "," + num(layout_.box.x1, "%.1f") + "," +
                                 num(layout_.box.y1, "%.1f") + "],\"interior\":[" +
                                 num(layout_.box.x0 + view_.left / fb_scale_, "%.1f") + "," +
                                 num(layout_.box.y0 + view_.top / fb_scale_, "%.1f") + "," +
                                 num(layout_.box.x0 + view_.right / fb_scale_, "%.1f") + "," +
                                 num(layout_.box.y0 + view_.bottom / fb_scale_, "%.1f") + "]");
        for (const auto& [key, r] : widget_rects_)
            log_.event("widget", "\"key\":" + json_string(key) + ",\"x0\":" + num(r.x0, "%.1f") +
                                     ",\"y0\":" + num(r.y0, "%.1f") + ",\"x1\":" + num(r.x1, "%.1f") +
                                     ",\"y1\":" + num(r.y1, "%.1f"));
    }
}

std::string GuiApp::real_time_text() const {
    if (paused_) return "paused";
    if (!(sim_per_real_ > 0)) return "running (measuring the rate)";
    const std::string x = render::has_glyph(ImGui::GetFont(), 0xD7) ? "\xC3\x97" : "x";
    const double f = sim_per_real_;
    const std::string factor = f >= 10 ? num(f, "%.0f") : f >= 0.1 ? num(f, "%.2f") : num(f, "%.2g");
    return "running at " + factor + x + " real time" + (fast_ ? " (as fast as possible)" : "");
}

void GuiApp::build_panel() {
    begin_fixed_window("Controls", layout_.panel, ImGuiWindowFlags_None);
    ImGui::PushItemWidth(-ImGui::GetFontSize() * 7.5f);
    const bool test = opt_.panel_layout == "test";
    const ImGuiCond open_cond = test ? ImGuiCond_Always : ImGuiCond_FirstUseEver;

    ImGui::TextColored(ImVec4(0.55f, 0.78f, 1.0f, 1.0f), "particlebox");
    ImGui::SameLine();
    ImGui::TextColored(kDimColor, "%s  N = %zu", sim_->scene().name.c_str(), sim_->state().size());

    // run control
    if (ImGui::Button(paused_ ? "  Play  " : " Pause  ")) set_paused(!paused_);
    log_widget("button.play_pause");
    ImGui::SameLine();
    if (ImGui::Button("Step")) single_step();
    log_widget("button.step");
    ImGui::SameLine();
    if (ImGui::Button("Reset")) reset("button");
    log_widget("button.reset");
    ImGui::SameLine();
    if (ImGui::Button("Screenshot"))
        pending_screenshot_ = "particlebox-" + sim_->scene().name + "-" + std::to_string(frame_) + ".png";
    log_widget("button.screenshot");

    if (ImGui::Checkbox("as fast as possible", &fast_)) {
        sim_debt_ = 0;
        log_.set_bool("view.fast", fast_);
    }
    log_widget("view.fast");
    if (!fast_) {
        if (slider_double("speed", &speed_, 0.01, 100.0, "%.3g x", true)) {
            sim_debt_ = 0;
            log_.set("view.speed", speed_);
        }
        log_widget("view.speed");
        help_marker("simulated seconds per real second");
    }
    {
        // how fast the simulation really runs: it slows rather than the frame rate
        const std::string text = real_time_text();
        const bool slow = !paused_ && !fast_ && sim_per_real_ < 0.95 * speed_;
        ImGui::TextColored(slow ? kWarnColor : kDimColor, "%s", text.c_str());
        log_widget("view.real_time");
        if (slow) help_marker("the physics gets what the frame leaves of 1/36 s (drawing first), so the window "
                              "stays responsive and the simulation runs behind the speed asked for");
        if (log_.enabled() && Clock::now() - last_rate_log_ > std::chrono::seconds(1)) {
            last_rate_log_ = Clock::now();
            log_.event("real_time", "\"sim_per_real\":" + json_short(sim_per_real_) + ",\"text\":" + json_string(text) +
                                        ",\"budget_ms\":" + json_short(physics_budget_ * 1e3));
        }
    }

    if (!error_.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
        ImGui::TextWrapped("%s", error_.c_str());
        ImGui::PopStyleColor();
    }

    // the parameters: each edit goes live through apply_scene
    Scene& e = edit_;
    ImGui::SetNextItemOpen(true, open_cond);
    if (ImGui::CollapsingHeader("Collisions")) {
        scene_slider("restitution e", &e.collision.restitution, 0.0, 1.0, "%.3f", false,
                     "collision.restitution", "e", "%.2f");
        scene_slider("friction f", &e.collision.friction, 0.0, 1.0, "%.3f", false, "collision.friction", "f", "%.2f");
        scene_slider("wall e", &e.collision.wall_restitution, 0.0, 1.0, "%.3f", false,
                     "collision.wall_restitution", "wall e", "%.2f");
        scene_slider("wall f", &e.collision.wall_friction, 0.0, 1.0, "%.3f", false,
                     "collision.wall_friction", "wall f", "%.2f");
    }

    ImGui::SetNextItemOpen(true, open_cond);
    if (ImGui::CollapsingHeader("Particles")) {
        int n = static_cast<int>(sim_->state().size());
        const int n_max = static_cast<int>(std::max<long>({count_capacity(sim_->scene()), n, 2}));
        if (slider_int("count N", &n, 1, n_max, true)) set_count(n, "slider");
        log_widget("particles.count");
        // sizes and box: a new initial state on release (growing them live
        // would overlap the particles or leave them outside)
        double r_max = e.particles.largest_radius();
        const double r_hi = 0.1 * std::min(sim_->scene().box.width, sim_->scene().box.height);
        bool committed = false;
        if (slider_double("radius r", &r_max, std::min(1e-4, r_hi), r_hi, "%.3g m", true, &committed)) set_radius(r_max);
        log_widget("particles.radius");
        if (committed) restart_with("particles.radius", json_short(e.particles.radius));
        help_marker("the largest radius of [particles] (a spread keeps its shape); restarts on release");
        double rho_p = e.particles.density;
        if (slider_double("density", &rho_p, 10.0, 20000.0, "%.4g kg/m3", true)) set_density(rho_p);
        log_widget("particles.density");
        help_marker("the particles' density: live, the masses follow");
        if (ImGui::Combo("colour", &color_mode_, kColorModes, 4)) {
            color_scale_ = render::RunColorScale(static_cast<render::ColorMode>(color_mode_));
            log_.set("view.color_mode", kColorModes[color_mode_]);
        }
        log_widget("view.color_mode");
        if (ImGui::InputInt("seed", &seed_input_)) {
            seed_input_ = std::max(0, seed_input_);
            e.particles.seed = static_cast<std::uint64_t>(seed_input_);
            apply_scene(e, "particles.seed", std::to_string(seed_input_), "seed " + std::to_string(seed_input_));
        }
        log_widget("particles.seed");
        help_marker("the initial state's random seed: applies on Reset");
    }

    ImGui::SetNextItemOpen(true, open_cond);
    if (ImGui::CollapsingHeader("Fluid")) {
        // the preset combo shows "custom" once density or viscosity moved off it
        const auto preset = find_fluid_preset(e.fluid.preset);
        const bool matches = preset && preset->density == e.fluid.density && preset->viscosity == e.fluid.viscosity;
        if (ImGui::BeginCombo("fluid", matches ? e.fluid.preset.c_str() : "custom")) {
            for (const auto& p : fluid_presets()) {
                if (ImGui::Selectable(p.name, matches && e.fluid.preset == p.name)) {
                    e.fluid.preset = p.name;
                    e.fluid.density = p.density;
                    e.fluid.viscosity = p.viscosity;
                    apply_scene(e, "fluid.preset", json_string(p.name), p.name);
                }
            }
            ImGui::EndCombo();
        }
        log_widget("fluid.preset");
        scene_slider("density rho", &e.fluid.density, 0.0, 10000.0, "%.4g kg/m3", true,
                     "fluid.density", "rho", "%.3g");
        scene_slider("viscosity mu", &e.fluid.viscosity, 0.0, 20.0, "%.3e Pa s", true,
                     "fluid.viscosity", "mu", "%.3g");
        if (enum_combo("drag", &e.fluid.drag))
            apply_scene(e, "fluid.drag", json_string(to_string(e.fluid.drag)), std::string("drag ") + to_string(e.fluid.drag));
        log_widget("fluid.drag");
        if (ImGui::Checkbox("added mass", &e.fluid.added_mass))
            apply_scene(e, "fluid.added_mass", e.fluid.added_mass ? "true" : "false",
                        e.fluid.added_mass ? "added mass on" : "added mass off");
        log_widget("fluid.added_mass");
        help_marker("the fluid carried along with a particle, C_A m_fluid (physics.md 5.3)");
        if (ImGui::Checkbox("buoyancy", &e.fluid.buoyancy))
            apply_scene(e, "fluid.buoyancy", e.fluid.buoyancy ? "true" : "false",
                        e.fluid.buoyancy ? "buoyancy on" : "buoyancy off");
        log_widget("fluid.buoyancy");
        ImGui::SameLine();
        bool lift = e.fluid.lift == LiftModel::Magnus;
        if (ImGui::Checkbox("lift", &lift)) {
            e.fluid.lift = lift ? LiftModel::Magnus : LiftModel::Off;
            apply_scene(e, "fluid.lift", json_string(to_string(e.fluid.lift)), lift ? "lift on" : "lift off");
        }
        log_widget("fluid.lift");
        ImGui::SameLine();
        if (ImGui::Checkbox("spin drag", &e.fluid.spin_drag))
            apply_scene(e, "fluid.spin_drag", e.fluid.spin_drag ? "true" : "false",
                        e.fluid.spin_drag ? "spin drag on" : "spin drag off");
        log_widget("fluid.spin_drag");
        build_flow();
    }

    ImGui::SetNextItemOpen(true, open_cond);
    if (ImGui::CollapsingHeader("Gravity")) {
        bool on = e.forces.gravity.squaredNorm() > 0;
        if (on) gravity_g_ = e.forces.gravity.norm();
        auto gravity_json = [&] {
            return "[" + json_short(e.forces.gravity.x()) + "," + json_short(e.forces.gravity.y()) + "]";
        };
        if (ImGui::Checkbox("on", &on)) {
            e.forces.gravity = on ? Vec2(0.0, -gravity_g_) : Vec2(0.0, 0.0);
            apply_scene(e, "forces.gravity", gravity_json(), on ? "g on" : "g off");
        }
        log_widget("forces.gravity.on");
        ImGui::SameLine();
        ImGui::SetNextItemWidth(ImGui::CalcItemWidth() - ImGui::GetItemRectSize().x - ImGui::GetStyle().ItemSpacing.x);
        if (slider_double("g", &gravity_g_, 1e-4, 100.0, "%.4g m/s2", true) && on) {
            // keep the direction, change the magnitude
            const Vec2 dir = e.forces.gravity.norm() > 0 ? Vec2(e.forces.gravity.normalized()) : Vec2(0.0, -1.0);
            e.forces.gravity = dir * gravity_g_;
            apply_scene(e, "forces.gravity", gravity_json(), "g = " + num(gravity_g_, "%.3g"));
        }
        log_widget("forces.gravity.g");
    }

    ImGui::SetNextItemOpen(true, open_cond);
    if (ImGui::CollapsingHeader("Boundaries")) build_boundaries();

    ImGui::SetNextItemOpen(true, open_cond);
    if (ImGui::CollapsingHeader("Time step")) {
        scene_slider("dt", &e.integrator.dt, 1e-6, 1e-2, "%.2e s", true, "integrator.dt", "dt", "%.2g");
        if (slider_int("substeps", &e.integrator.substeps, 1, 50, false))
            apply_scene(e, "integrator.substeps", std::to_string(e.integrator.substeps),
                        "substeps " + std::to_string(e.integrator.substeps));
        log_widget("integrator.substeps");
        ImGui::TextColored(kDimColor, "integrator: %s", to_string(e.integrator.method));
    }

    ImGui::SetNextItemOpen(!test, open_cond);
    if (ImGui::CollapsingHeader("Scene")) {
        const auto& scenes = builtin_scenes();
        const bool builtin = std::any_of(scenes.begin(), scenes.end(), [&](const auto& s) { return s.name == scene_ref_; });
        if (ImGui::BeginCombo("built-in", builtin ? scene_ref_.c_str() : "(a file)")) {
            for (const auto& s : scenes)
                if (ImGui::Selectable(s.name.c_str(), s.name == scene_ref_)) load_new_scene(s.name);
            ImGui::EndCombo();
        }
        log_widget("scene.builtin");
        if (!builtin) {
            // the whole path, wrapped: a file scene is not a built-in one
            ImGui::PushStyleColor(ImGuiCol_Text, kDimColor);
            ImGui::TextWrapped("file: %s", scene_ref_.c_str());
            ImGui::PopStyleColor();
        }
        const bool enter = ImGui::InputTextWithHint("##file", "path/to/scene.toml", open_path_, sizeof open_path_,
                                                    ImGuiInputTextFlags_EnterReturnsTrue);
        log_widget("scene.file");
        ImGui::SameLine();
        if ((ImGui::Button("Open") || enter) && open_path_[0]) load_new_scene(open_path_);
        log_widget("scene.open");
        if (!sim_->scene().description.empty()) {
            ImGui::PushStyleColor(ImGuiCol_Text, kDimColor);
            ImGui::TextWrapped("%s", sim_->scene().description.c_str());
            ImGui::PopStyleColor();
        }
    }

    ImGui::SetNextItemOpen(!test, open_cond);
    if (ImGui::CollapsingHeader("Keys and mouse")) {
        ImGui::PushStyleColor(ImGuiCol_Text, kDimColor);
        ImGui::TextWrapped("space pause/play, S single step (paused), R reset, P screenshot, Esc quit. "
                           "Drag a particle with the left button (a spring pulls it; release to throw), "
                           "or an obstacle (it moves with the mouse); "
                           "hover one to see its speed and spin.");
        ImGui::PopStyleColor();
    }
    ImGui::PopItemWidth();
    ImGui::End();
}
// The flowing fluid (physics.md 12): the scene's kind of flow, a slider for
// its speed (or shear rate) and the Stokes number it makes.
void GuiApp::build_flow() {
    Scene& e = edit_;
    if (e.fluid.flow == FlowKind::Still) return;
    ImGui::TextColored(kDimColor, "flow: %s", to_string(e.fluid.flow));
    if (e.fluid.flow == FlowKind::TaylorGreen || e.fluid.flow == FlowKind::Poiseuille)
        scene_slider("flow speed", &e.fluid.flow_speed, 1e-4, 1.0, "%.3g m/s", true, "fluid.flow_speed", "U0",
                     "%.3g");
    else if (e.fluid.flow == FlowKind::Shear)
        scene_slider("shear rate", &e.fluid.flow_shear_rate, -20.0, 20.0, "%.3g 1/s", false,
                     "fluid.flow_shear_rate", "rate", "%.3g");
    const auto st = stokes_number(e);
    if (st) ImGui::TextColored(kDimColor, "Stokes number St = %.3g", *st);
    help_marker("St = tau_p / tau_f: the particles' response time against the flow's (physics.md 12)");
}

void GuiApp::build_boundaries() {
    Scene& e = edit_;

    // the floor's vibration, live; Gamma = A (2 pi f)^2 / g says whether a
    // resting layer leaves the floor (> 1)
    const double g = e.forces.gravity.norm();
    auto vibration = [&](const char* label, double* value, double hi, const char* fmt, const char* key,
                         const char* mark) {
        if (slider_double(label, value, 0.0, hi, fmt, false)) {
            const double gamma = vibration_gamma(e.box.floor.amplitude, e.box.floor.frequency, g);
            if (apply_scene(e, key, json_short(*value), std::string(mark) + " = " + num(*value, "%.3g")))
                log_.event("vibration", "\"amplitude\":" + json_short(e.box.floor.amplitude) +
                                            ",\"frequency\":" + json_short(e.box.floor.frequency) +
                                            ",\"g\":" + json_short(g) + ",\"gamma\":" + json_short(gamma));
        }
        log_widget(key);
    };
    const double a_max = 0.1 * std::min(e.box.width, e.box.height);
    vibration("floor A", &e.box.floor.amplitude, a_max, "%.4f m", "box.floor.amplitude", "A");
    vibration("floor f", &e.box.floor.frequency, 100.0, "%.3g Hz", "box.floor.frequency", "f");
    if (g > 0)
        ImGui::TextColored(kDimColor, "Gamma = A (2 pi f)^2 / g = %.3g",
                           vibration_gamma(e.box.floor.amplitude, e.box.floor.frequency, g));
    else
        ImGui::TextColored(kDimColor, "Gamma: - (no gravity)");
    help_marker("the floor oscillates along its normal, A sin(2 pi f t); a resting layer leaves it once Gamma > 1");


    // the box: a new initial state on release; the range from the applied box
    const BoxParams& applied = sim_->scene().box;
    restart_slider("box width", &e.box.width, applied.width / 5, applied.width * 5, "%.4g m", true, "box.width");
    restart_slider("box height", &e.box.height, applied.height / 5, applied.height * 5, "%.4g m", true, "box.height");

    for (std::size_t i = 0; i < all_outlets_.size(); ++i) {
        bool open = outlet_open_[i] != 0;
        const std::string label = "outlet " + std::to_string(i) + " open";
        if (ImGui::Checkbox(label.c_str(), &open)) set_outlet_open(i, open);
        log_widget(("outlets[" + std::to_string(i) + "].open").c_str());
    }
    if (!e.walls.empty())
        ImGui::TextColored(kDimColor, "%zu obstacle%s: drag one in the box to move it", e.walls.size(),
                           e.walls.size() == 1 ? "" : "s");
}

}  // namespace pb::gui
