// The control panel, the live plots, the status line and what is drawn over
// the box (colour bar, hover and drag marks); and the simulation controls
// they call. Every applied change goes through apply_scene (validate, then
// Simulation::set_scene) and is logged.
#include "gui_app.hpp"

#include "core/parallel.hpp"
#include "core/builtin_scenes.hpp"
#include "core/init.hpp"
#include "core/scene_file.hpp"
#include "render/overlay.hpp"
#include "render/plot.hpp"
#include "render/text.hpp"

#include <SDL.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pb::gui {

namespace {

constexpr ImU32 kChangeMark = IM_COL32(60, 100, 170, 255);
const ImVec4 kErrorColor(1.0f, 0.35f, 0.30f, 1.0f);
const ImVec4 kWarnColor(1.0f, 0.72f, 0.25f, 1.0f);
const ImVec4 kDimColor(0.62f, 0.64f, 0.68f, 1.0f);

struct HistoryChoice {
    const char* label;
    double seconds;  // 0: all
};
const HistoryChoice kHistory[] = {{"last 10 s", 10}, {"last 30 s", 30}, {"last 100 s", 100},
                                  {"last 300 s", 300}, {"whole run", 0}};
constexpr int kHistoryCount = static_cast<int>(sizeof kHistory / sizeof kHistory[0]);

const char* kColorModes[] = {"flat", "speed", "spin"};

// "Ū" and "τ" when the font has them (DejaVu), else ASCII.
std::string ubar_name() { return render::has_glyph(ImGui::GetFont(), 0x16A) ? "\xC5\xAA" : "Ubar"; }
std::string tau_name() { return render::has_glyph(ImGui::GetFont(), 0x3C4) ? "\xCF\x84" : "tau"; }

std::string num(double v, const char* fmt = "%.4g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

bool slider_double(const char* label, double* v, double lo, double hi, const char* fmt, bool log_scale) {
    ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
    if (log_scale) flags |= ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_NoRoundToFormat;
    return ImGui::SliderScalar(label, ImGuiDataType_Double, v, &lo, &hi, fmt, flags);
}

template <class E>
bool enum_combo(const char* label, E* value) {
    bool changed = false;
    if (ImGui::BeginCombo(label, to_string(*value))) {
        for (const auto& entry : enum_names<E>()) {
            const bool selected = entry.value == *value;
            if (ImGui::Selectable(entry.name, selected) && !selected) {
                *value = entry.value;
                changed = true;
            }
        }
        ImGui::EndCombo();
    }
    return changed;
}

// A window fixed at R, without title or decorations; `extra` adds flags.
void begin_fixed_window(const char* name, const Rect& R, ImGuiWindowFlags extra) {
    ImGui::SetNextWindowPos(ImVec2(R.x0, R.y0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(R.w(), R.h()), ImGuiCond_Always);
    ImGui::Begin(name, nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoBringToFrontOnFocus | extra);
}

void help_marker(const char* text) {
    ImGui::SameLine();
    ImGui::TextDisabled("(?)");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace

// ---- simulation control -----------------------------------------------------------

bool GuiApp::apply_scene(const Scene& edited, const std::string& key, const std::string& value_json,
                         const std::string& mark_label) {
    try {
        validate_scene(edited);
    } catch (const SceneError& e) {
        error_ = e.what();
        return false;
    }
    error_.clear();
    sim_->set_scene(edited);
    log_.event("set", "\"key\":" + json_string(key) + ",\"value\":" + value_json);
    mark_change(mark_label);
    return true;
}

void GuiApp::scene_slider(const char* label, double* value, double lo, double hi, const char* format,
                          bool log_scale, const char* key, const char* mark, const char* mark_format) {
    if (slider_double(label, value, lo, hi, format, log_scale))
        apply_scene(edit_, key, json_short(*value), std::string(mark) + " = " + num(*value, mark_format));
    log_widget(key);
}

void GuiApp::mark_change(const std::string& label) {
    // one plot mark per burst of edits (a slider drag makes many)
    const auto now = Clock::now();
    if (history_.marks.empty() || now - last_change_ > std::chrono::milliseconds(700))
        history_.marks.push_back({sim_->state().time, label});
    else
        history_.marks.back().label = label;
    last_change_ = now;
}

void GuiApp::set_count(long n, const char* source) {
    n = std::max(1L, n);
    const CountChange c = set_particle_count(*sim_, static_cast<std::size_t>(n), count_rng_);
    edit_.particles.count = static_cast<int>(c.after);
    // the scene's count follows (a reset regenerates this many)
    Scene applied = sim_->scene();
    applied.particles.count = static_cast<int>(c.after);
    try {
        validate_scene(applied);
        sim_->set_scene(applied);
    } catch (const SceneError& e) {
        error_ = e.what();
    }
    if (!c.fitted)
        error_ = "particles.count = " + std::to_string(n) + ": only " + std::to_string(c.after) +
                 " fit without overlaps (random placement)";
    else if (error_.rfind("particles.count", 0) == 0)
        error_.clear();
    if (c.after != c.before) {
        log_.event("count", "\"from\":" + std::to_string(c.before) + ",\"to\":" + std::to_string(c.after) +
                                ",\"requested\":" + std::to_string(n) + ",\"source\":" + json_string(source));
        mark_change("N = " + std::to_string(c.after));
    }
}

void GuiApp::reset(const char* why) {
    // the initial state of the panel's scene (its current values and seed)
    Scene scene = edit_;
    try {
        validate_scene(scene);
        State s = make_initial_state(scene);
        sim_ = std::make_unique<Simulation>(scene, std::move(s));
        sim_->set_threads(hardware_threads());
    } catch (const SceneError& e) {
        error_ = std::string("reset: ") + e.what();
        return;
    }
    error_.clear();
    count_rng_ = count_rng_for(scene);
    restart_tracking();
    log_.set_clock(frame_, sim_->state().time);
    log_.event("reset", "\"why\":" + json_string(why) + ",\"particles\":" + std::to_string(sim_->state().size()));
}

bool GuiApp::load_new_scene(const std::string& name_or_path) {
    Scene scene;
    try {
        scene = load_scene(name_or_path);
        sim_ = std::make_unique<Simulation>(scene);
        sim_->set_threads(hardware_threads());
    } catch (const SceneError& e) {
        error_ = e.what();
        return false;
    }
    error_.clear();
    scene_ref_ = name_or_path;
    edit_ = scene;
    seed_input_ = static_cast<int>(scene.particles.seed);
    count_rng_ = count_rng_for(scene);
    gravity_g_ = scene.forces.gravity.norm() > 0 ? scene.forces.gravity.norm() : 9.81;
    restart_tracking();
    SDL_SetWindowTitle(window_, ("particlebox - " + scene.name).c_str());
    log_.set_clock(frame_, sim_->state().time);
    log_.event("scene", "\"scene\":" + json_string(scene.name) + ",\"source\":" + json_string(name_or_path) +
                            ",\"particles\":" + std::to_string(sim_->state().size()));
    return true;
}

// ---- the UI -----------------------------------------------------------------------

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
        if (ImGui::SliderInt("count N", &n, 1, n_max, "%d", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
            set_count(n, "slider");
        log_widget("particles.count");
        if (ImGui::Combo("colour", &color_mode_, kColorModes, 3)) log_.set("view.color_mode", kColorModes[color_mode_]);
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
    if (ImGui::CollapsingHeader("Time step")) {
        scene_slider("dt", &e.integrator.dt, 1e-6, 1e-2, "%.2e s", true, "integrator.dt", "dt", "%.2g");
        if (ImGui::SliderInt("substeps", &e.integrator.substeps, 1, 50, "%d", ImGuiSliderFlags_AlwaysClamp))
            apply_scene(e, "integrator.substeps", std::to_string(e.integrator.substeps),
                        "substeps " + std::to_string(e.integrator.substeps));
        log_widget("integrator.substeps");
        ImGui::TextColored(kDimColor, "integrator: %s", to_string(e.integrator.method));
    }

    ImGui::SetNextItemOpen(!test, open_cond);
    if (ImGui::CollapsingHeader("Scene")) {
        const auto& scenes = builtin_scenes();
        if (ImGui::BeginCombo("built-in", scene_ref_.c_str())) {
            for (const auto& s : scenes)
                if (ImGui::Selectable(s.name.c_str(), s.name == scene_ref_)) load_new_scene(s.name);
            ImGui::EndCombo();
        }
        log_widget("scene.builtin");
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
                           "Drag a particle with the left button (a spring pulls it; release to throw); "
                           "hover one to see its speed and spin.");
        ImGui::PopStyleColor();
    }
    ImGui::PopItemWidth();
    ImGui::End();
}

void GuiApp::build_plots() {
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6, 6));
    begin_fixed_window("Plots", layout_.plots, ImGuiWindowFlags_NoScrollbar);
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
    history_choice_ = std::clamp(history_choice_, 0, kHistoryCount - 1);
    if (ImGui::BeginCombo("history", kHistory[history_choice_].label)) {
        for (int i = 0; i < kHistoryCount; ++i)
            if (ImGui::Selectable(kHistory[i].label, i == history_choice_)) {
                history_choice_ = i;
                log_.set("view.history", kHistory[i].label);
            }
        ImGui::EndCombo();
    }
    log_widget("view.history");
    ImGui::SameLine();
    if (ImGui::Checkbox("plots", &show_plots_)) log_.set_bool("view.plots", show_plots_);
    log_widget("view.plots");

    const double now = sim_->state().time;
    const double span = kHistory[history_choice_].seconds;
    const double t_from = span > 0 ? std::max(0.0, now - span) : (history_.t.empty() ? 0.0 : history_.t.front());
    const std::size_t first = history_.first_at(t_from);
    auto slice = [&](const std::vector<double>& a) { return std::vector<double>(a.begin() + first, a.end()); };
    auto add_marks = [&](render::PlotSpec& spec) {
        for (const auto& m : history_.marks)
            if (m.t >= t_from) spec.markers.push_back({m.t, m.label, kChangeMark});
        if (tracker_.reached() && *tracker_.tau() >= t_from)
            spec.markers.push_back({*tracker_.tau(), tau_name() + " = " + num(*tracker_.tau(), "%.3g") + " s", 0});
    };
    // the axis grows with the run until the history length is reached
    const double x_max = std::max(now, t_from + 10 * sim_->scene().integrator.dt);

    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float avail_w = ImGui::GetContentRegionAvail().x, avail_h = ImGui::GetContentRegionAvail().y;
    const float gap = 6.0f;
    const float ph = std::floor((avail_h - gap) / 2);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float font_px = std::clamp(std::round(std::min(avail_w, ph) / 24.0f), 13.0f, 16.0f);
    {
        render::PlotSpec spec;
        spec.title = ubar_name() + "(t)   mean-speed ratio";
        spec.x = {"t (s)", false, t_from, x_max};
        spec.y = {ubar_name(), false, 0.0, NAN};
        render::PlotCurve c;
        c.name = ubar_name();
        c.x = slice(history_.t);
        c.y = slice(history_.ubar);
        spec.curves.push_back(std::move(c));
        spec.ref_lines.push_back({tracker_.threshold(), num(tracker_.threshold(), "%.2g"), 0});
        add_marks(spec);
        spec.legend = false;
        render::draw_plot(dl, {origin.x, origin.y, origin.x + avail_w, origin.y + ph}, spec, font_px);
    }
    {
        render::PlotSpec spec;
        spec.title = "kinetic energy";
        spec.x = {"t (s)", false, t_from, x_max};
        spec.y = {"energy (J)", false, 0.0, NAN};
        render::PlotCurve tr, rot;
        tr.name = "translational";
        tr.x = slice(history_.t);
        tr.y = slice(history_.ke_trans);
        rot.name = "rotational";
        rot.x = tr.x;
        rot.y = slice(history_.ke_rot);
        spec.curves = {std::move(tr), std::move(rot)};
        add_marks(spec);
        render::draw_plot(dl, {origin.x, origin.y + ph + gap, origin.x + avail_w, origin.y + 2 * ph + gap}, spec, font_px);
    }
    ImGui::Dummy(ImVec2(avail_w, 2 * ph + gap));
    ImGui::End();
    ImGui::PopStyleVar();
}

void GuiApp::build_status() {
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(10, 5));
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(8, 3));
    begin_fixed_window("Status", layout_.status, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoInputs);
    const State& s = sim_->state();
    const auto& c = sim_->counters();
    const double u = mean_speed(s);
    const auto ub = tracker_.ubar(u);
    auto si = [](double v) {
        char buf[32];
        if (v >= 1e9) std::snprintf(buf, sizeof buf, "%.2f G", v / 1e9);
        else if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.2f M", v / 1e6);
        else if (v >= 1e4) std::snprintf(buf, sizeof buf, "%.1f k", v / 1e3);
        else std::snprintf(buf, sizeof buf, "%.0f", v);
        return std::string(buf);
    };
    ImGui::Text("t = %.3f s   %s = %s   %s   N = %zu   %s steps/s   %s particle-steps/s   %s collisions/s   "
                "max overlap %.3g %%",
                s.time, ubar_name().c_str(), ub ? num(*ub, "%.3f").c_str() : "-",
                tracker_.reached() ? (tau_name() + " = " + num(*tracker_.tau(), "%.3g") + " s").c_str() : "",
                s.size(), si(steps_per_s_).c_str(), si(particle_steps_per_s_).c_str(),
                si(collisions_per_s_).c_str(), c.max_overlap * 100.0);
    const double fps = times_avg_.total > 0 ? 1.0 / times_avg_.total : 0.0;
    ImGui::TextColored(kDimColor, "frame %.1f ms (%.0f fps): sim %.1f, ui %.1f, draw %.1f, swap %.1f ms   %s",
                       times_avg_.total * 1e3, fps, times_avg_.sim * 1e3, times_avg_.ui * 1e3, times_avg_.draw * 1e3,
                       times_avg_.swap * 1e3,
                       fast_ ? ("as fast as possible: " + num(sim_per_real_, "%.3g") + " sim s / real s").c_str()
                             : ("speed " + num(speed_, "%.3g") + "x").c_str());
    ImGui::SameLine();
    if (paused_) {
        ImGui::TextColored(kWarnColor, "   PAUSED");
    } else if (behind_) {
        ImGui::TextColored(kErrorColor, "   slower than real time (%.2gx), re-synced", sim_per_real_);
    }
    if (!notice_.empty() && Clock::now() < notice_until_) {
        ImGui::SameLine();
        ImGui::TextColored(kWarnColor, "   %s", notice_.c_str());
    }
    ImGui::End();
    ImGui::PopStyleVar(2);
}

void GuiApp::build_box_overlay() {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const Rect& B = layout_.box;
    const float inv = 1.0f / fb_scale_;
    // box-viewport pixels -> window points
    auto to_window = [&](const Vec2& px) { return ImVec2(B.x0 + static_cast<float>(px.x()) * inv, B.y0 + static_cast<float>(px.y()) * inv); };

    // the colour bar, in window points
    if (view_.has_color_bar) {
        render::BoxView v = view_;
        v.width = static_cast<int>(B.w());
        v.height = static_cast<int>(B.h());
        v.scale *= inv;
        v.left = B.x0 + v.left * inv;
        v.right = B.x0 + v.right * inv;
        v.top = B.y0 + v.top * inv;
        v.bottom = B.y0 + v.bottom * inv;
        v.bar_x0 = B.x0 + v.bar_x0 * inv;
        v.bar_x1 = B.x0 + v.bar_x1 * inv;
        v.bar_y0 = B.y0 + v.bar_y0 * inv;
        v.bar_y1 = B.y0 + v.bar_y1 * inv;
        v.wall_px *= inv;
        v.font_px = std::clamp(v.font_px * inv, 13.0f, 18.0f);
        render::draw_color_bar(dl, v, render::resolve_color_range(sim_->state(), draw_options()));
    }

    const State& s = sim_->state();
    const ImGuiIO& io = ImGui::GetIO();
    if (drag_id_ >= 0) {
        const long i = index_of_id(s, drag_id_);
        if (i >= 0) {
            const ImVec2 c = to_window(view_.to_pixel(s.position[i]));
            const float r = static_cast<float>(view_.to_pixels(s.radius[i])) * inv;
            dl->AddLine(c, ImVec2(mouse_x_, mouse_y_), IM_COL32(255, 210, 80, 220), 2.0f);
            dl->AddCircle(c, r + 2.0f, IM_COL32(255, 210, 80, 255), 0, 2.0f);
        }
    } else if (!io.WantCaptureMouse && B.contains(mouse_x_, mouse_y_)) {
        const Vec2 p = view_.to_box(Vec2((mouse_x_ - B.x0) * fb_scale_, (mouse_y_ - B.y0) * fb_scale_));
        const long i = particle_at(s, p, 3.0 * fb_scale_ / view_.scale);
        if (i >= 0) {
            const ImVec2 c = to_window(view_.to_pixel(s.position[i]));
            const float r = static_cast<float>(view_.to_pixels(s.radius[i])) * inv;
            dl->AddCircle(c, r + 2.0f, IM_COL32(255, 255, 255, 230), 0, 1.5f);
            ImGui::BeginTooltip();
            ImGui::Text("particle %d", s.id[i]);
            ImGui::Text("speed %.4g m/s", s.velocity[i].norm());
            ImGui::Text("spin  %.4g rad/s", s.omega[i]);
            ImGui::TextColored(kDimColor, "r = %.3g m, m = %.3g kg", s.radius[i], s.mass[i]);
            ImGui::EndTooltip();
        }
    }
}

}  // namespace pb::gui
