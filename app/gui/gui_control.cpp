// The simulation controls the panel calls: every applied change goes
// through apply_scene (validate, then Simulation::set_scene) and is logged.
#include "gui_app.hpp"
#include "gui_widgets.hpp"

#include "core/parallel.hpp"
#include "core/init.hpp"
#include "core/scene_file.hpp"

#include <SDL.h>

#include <algorithm>

namespace pb::gui {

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

void GuiApp::restart_slider(const char* label, double* value, double lo, double hi, const char* format,
                            bool log_scale, const char* key) {
    bool committed = false;
    slider_double(label, value, lo, hi, format, log_scale, &committed);
    log_widget(key);
    if (committed) restart_with(key, json_short(*value));
}

bool GuiApp::restart_with(const std::string& key, const std::string& value_json) {
    if (!reset(key.c_str())) {
        edit_ = sim_->scene();
        return false;
    }
    log_.event("set", "\"key\":" + json_string(key) + ",\"value\":" + value_json + ",\"restarted\":true");
    return true;
}

void GuiApp::set_density(double density) {
    const double old = sim_->scene().particles.density;
    Scene edited = edit_;
    edited.particles.density = density;
    try {
        validate_scene(edited);
    } catch (const SceneError& e) {
        error_ = e.what();
        return;
    }
    // the [particles] population (group 0): mass and moment of inertia go as the density
    const double k = density / old;
    State& s = sim_->edit_state();
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (i < s.group.size() && s.group[i] != 0) continue;
        s.mass[i] *= k;
        s.inv_mass[i] = 1.0 / s.mass[i];
        s.inertia[i] *= k;
        s.inv_inertia[i] = 1.0 / s.inertia[i];
    }
    sim_->state_changed();
    edit_.particles.density = density;
    apply_scene(edit_, "particles.density", json_short(density), "rho_p = " + num(density, "%.3g"));
}

void GuiApp::set_radius(double radius) {
    auto& p = edit_.particles;
    const double largest = p.largest_radius();
    if (!(radius > 0) || !(largest > 0)) return;
    // every size key of the distribution by the same factor: its shape is kept
    const double k = radius / largest;
    p.radius *= k;
    p.radius_min *= k;
    p.radius_max *= k;
    p.radius_median *= k;
    for (double& r : p.radii) r *= k;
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

void GuiApp::reset_outlets(const Scene& loaded) {
    all_outlets_ = loaded.outlets;
    outlet_open_.assign(all_outlets_.size(), 1);
}

void GuiApp::set_outlet_open(std::size_t i, bool open) {
    if (i >= all_outlets_.size()) return;
    outlet_open_[i] = open;
    // the scene keeps the loaded order of the open ones
    edit_.outlets.clear();
    for (std::size_t k = 0; k < all_outlets_.size(); ++k)
        if (outlet_open_[k]) edit_.outlets.push_back(all_outlets_[k]);
    if (!apply_scene(edit_, "outlets[" + std::to_string(i) + "].open", open ? "true" : "false",
                     "outlet " + std::to_string(i) + (open ? " open" : " shut"))) {
        outlet_open_[i] = !open;  // rejected: as it was
        edit_.outlets = sim_->scene().outlets;
    }
}

bool GuiApp::reset(const char* why) {
    // the initial state of the panel's scene (its current values and seed)
    Scene scene = edit_;
    try {
        validate_scene(scene);
        State s = make_initial_state(scene);
        sim_ = std::make_unique<Simulation>(scene, std::move(s));
        sim_->set_threads(kAutoThreads);
    } catch (const SceneError& e) {
        error_ = std::string("reset: ") + e.what();
        return false;
    }
    error_.clear();
    count_rng_ = count_rng_for(scene);
    restart_tracking();
    log_.set_clock(frame_, sim_->state().time);
    log_.event("reset", "\"why\":" + json_string(why) + ",\"particles\":" + std::to_string(sim_->state().size()));
    return true;
}

bool GuiApp::load_new_scene(const std::string& name_or_path) {
    Scene scene;
    try {
        scene = load_scene(name_or_path);
        scene.measure.pressure = true;  // as open() does
        sim_ = std::make_unique<Simulation>(scene);
        sim_->set_threads(kAutoThreads);
    } catch (const SceneError& e) {
        error_ = e.what();
        return false;
    }
    error_.clear();
    scene_ref_ = name_or_path;
    edit_ = scene;
    reset_outlets(scene);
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
}  // namespace pb::gui
