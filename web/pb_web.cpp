// The page's window onto core/ (embind): load a scene, change keys live, step
// as `particlebox run` steps, and hand the page what it draws. Nothing of the
// physics is here; every change goes through the scene parser and validator,
// so the page accepts and refuses exactly what a scene file and --set do.
#include "core/builtin_scenes.hpp"
#include "core/format.hpp"
#include "core/metrics.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <emscripten/bind.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace pb;

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) out.push_back(line);
    return out;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

class Lab {
public:
    // A built-in scene's name or a scene file's text, with --set style
    // overrides one per line. Returns "" or the one-line SceneError.
    std::string load(const std::string& scene, const std::string& overrides) {
        try {
            const bool is_text = scene.find('\n') != std::string::npos || scene.find('=') != std::string::npos;
            Scene parsed = is_text ? parse_scene(scene, "scene.toml", split_lines(overrides))
                                   : load_scene(scene, split_lines(overrides));
            start(parsed);
        } catch (const std::exception& e) {
            return e.what();
        }
        return {};
    }

    // One key changed live, "key=value" as --set takes it (the window's
    // sliders): takes effect from the next step. A change of particles.count
    // (or of anything the initial state is made from) needs reset().
    std::string set(const std::string& assignment) {
        if (!sim_) return "no scene loaded";
        try {
            Scene edited = parse_scene(scene_to_toml(sim_->scene()), "slider", {assignment});
            edited.source = sim_->scene().source;
            sim_->set_scene(edited);
            changed_ = true;
        } catch (const std::exception& e) {
            return e.what();
        }
        return {};
    }

    // The current parameters from their initial state again (t = 0).
    std::string reset() {
        if (!sim_) return "no scene loaded";
        try {
            start(sim_->scene());
        } catch (const std::exception& e) {
            return e.what();
        }
        return {};
    }

    // Steps as the run loop takes them (step, angles, tau), at most until
    // t_max; returns the steps taken.
    int step(int count) {
        if (!sim_) return 0;
        int taken = 0;
        const double t_stop = sim_->scene().run.t_max - 0.5 * sim_->scene().integrator.dt;
        for (; taken < count && sim_->state().time < t_stop; ++taken) {
            sim_->step();
            sim_->advance_angles();
            if (!tracker_.reached()) tracker_.update(sim_->state().time, mean_speed(sim_->state()));
        }
        return taken;
    }

    // `particlebox run` in memory: the run loop from the current state to
    // t_max (or Ubar = run.stop_at_ubar), keeping the first ten columns of
    // each timeseries.csv row. Returns "" or the guard's failure.
    std::string run() {
        if (!sim_) return "no scene loaded";
        rows_.clear();
        RunHooks hooks;
        hooks.on_sample = [&](const Sample& s) { rows_ += timeseries_row(s); };
        const RunResult result = run_simulation_with_hooks(*sim_, hooks);
        run_tau_ = result.tau;
        return result.failure;
    }
    std::string timeseries() const { return rows_; }
    std::string run_tau() const { return json_number(run_tau_); }

    // final_state.csv as `particlebox run` writes it (studies/run_directory.cpp,
    // final_state_csv: id order, %.17g); the node test compares the two files
    // byte for byte, so any drift between them fails there.
    std::string final_state_csv() const {
        const State& s = sim_->state();
        std::vector<std::size_t> order(s.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });
        const bool groups = sim_->scene().has_groups();
        std::string out = groups ? "id,x,y,vx,vy,angle,omega,radius,mass,group\n" : "id,x,y,vx,vy,angle,omega,radius,mass\n";
        for (std::size_t i : order) {
            out += format("%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", s.id[i], s.position[i].x(),
                          s.position[i].y(), s.velocity[i].x(), s.velocity[i].y(), angle_at(s, i), s.omega[i],
                          s.radius[i], s.mass[i]);
            out += groups ? format(",%d\n", i < s.group.size() ? s.group[i] : 0) : std::string("\n");
        }
        return out;
    }

    // The scene as `particlebox run` writes scene.toml (core's writer): what
    // "download this scene" saves, sliders included.
    std::string scene_toml() const { return sim_ ? scene_to_toml(sim_->scene()) : std::string(); }
    std::string scene_name() const { return sim_ ? sim_->scene().name : std::string(); }
    std::string description() const { return sim_ ? sim_->scene().description : std::string(); }

    // A value of the current scene, by key, as the scene writer prints it
    // (the line `key = value` of its section), for the sliders' start values.
    std::string value(const std::string& key) const {
        if (!sim_) return {};
        const auto dot = key.find('.');
        const std::string section = "[" + key.substr(0, dot) + "]", name = key.substr(dot + 1) + " = ";
        std::istringstream in(scene_to_toml(sim_->scene()));
        bool inside = false;
        for (std::string line; std::getline(in, line);) {
            if (!line.empty() && line[0] == '[') inside = line == section;
            else if (inside && line.rfind(name, 0) == 0) return line.substr(name.size());
        }
        return {};
    }

    double time() const { return sim_ ? sim_->state().time : 0.0; }
    double dt() const { return sim_ ? sim_->scene().integrator.dt : 0.0; }
    double t_max() const { return sim_ ? sim_->scene().run.t_max : 0.0; }
    double box_width() const { return sim_ ? sim_->scene().box.width : 1.0; }
    double box_height() const { return sim_ ? sim_->scene().box.height : 1.0; }
    int count() const { return sim_ ? int(sim_->state().size()) : 0; }
    double mean_speed_now() const { return sim_ ? mean_speed(sim_->state()) : 0.0; }
    double ubar() const {
        const auto u = tracker_.ubar(mean_speed_now());
        return u ? *u : kNaN;
    }
    double tau() const { return tracker_.tau() ? *tracker_.tau() : kNaN; }
    double threshold() const { return tracker_.threshold(); }
    double kinetic_energy_now() const { return sim_ ? kinetic_energy(sim_->state()).total() : 0.0; }
    double potential_energy_now() const { return sim_ ? sim_->potential_energy() : 0.0; }
    bool has_gravity() const { return sim_ && sim_->scene().forces.gravity.squaredNorm() > 0.0; }
    double collisions() const { return sim_ ? double(sim_->counters().collisions) : 0.0; }
    // True once a key was changed since the last load or reset.
    bool changed() const { return changed_; }

    // The drawing buffer: x, y, radius, speed per particle (float32, in the
    // WASM memory; the page reads it as a Float32Array at this address).
    int particles_pointer() {
        const State& s = sim_->state();
        particles_.resize(4 * s.size());
        for (std::size_t i = 0; i < s.size(); ++i) {
            particles_[4 * i] = float(s.position[i].x());
            particles_[4 * i + 1] = float(s.position[i].y());
            particles_[4 * i + 2] = float(s.radius[i]);
            particles_[4 * i + 3] = float(s.velocity[i].norm());
        }
        return int(reinterpret_cast<std::uintptr_t>(particles_.data()));
    }
    // Obstacle segments as they are now: ax, ay, bx, by, thickness each.
    int segments_pointer() {
        segments_.clear();
        for (const WallElement& w : sim_->boundary().walls()) {
            if (w.kind != WallElement::Kind::Segment) continue;
            segments_.insert(segments_.end(), {float(w.a.x()), float(w.a.y()), float(w.b.x()), float(w.b.y()),
                                               float(w.thickness)});
        }
        return int(reinterpret_cast<std::uintptr_t>(segments_.data()));
    }
    int segment_count() const { return int(segments_.size() / 5); }

private:
    void start(const Scene& scene) {
        auto sim = std::make_unique<Simulation>(scene);
        sim_ = std::move(sim);
        tracker_ = TauTracker(scene.run.tau_threshold);
        tracker_.start(sim_->state().time, mean_speed(sim_->state()));
        changed_ = false;
    }

    // The first ten columns of studies/run_directory.cpp's timeseries_row
    // (the ones every scene writes), in its formats.
    static std::string timeseries_row(const Sample& s) {
        const std::string ubar = s.ubar ? format("%.9g", *s.ubar) : "";
        return format("%.9g,%s,%.9g,%.9g,%.9g,%.9g,%lld,%.6g,%lld,%.9g\n", s.t, ubar.c_str(), s.u_avg,
                      s.kinetic.translational, s.kinetic.rotational, s.kinetic.total(),
                      static_cast<long long>(s.collisions), s.max_overlap, static_cast<long long>(s.wall_hits),
                      s.potential);
    }

    std::unique_ptr<Simulation> sim_;
    TauTracker tracker_;
    bool changed_ = false;
    std::string rows_;
    std::optional<double> run_tau_;
    std::vector<float> particles_, segments_;
};

std::string builtin_scene_names() {
    std::string out;
    for (const auto& s : builtin_scenes()) out += s.name + "\n";
    return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(particlebox) {
    using namespace emscripten;
    function("builtinSceneNames", &builtin_scene_names);
    class_<Lab>("Lab")
        .constructor<>()
        .function("load", &Lab::load)
        .function("set", &Lab::set)
        .function("reset", &Lab::reset)
        .function("step", &Lab::step)
        .function("run", &Lab::run)
        .function("timeseries", &Lab::timeseries)
        .function("runTau", &Lab::run_tau)
        .function("finalStateCsv", &Lab::final_state_csv)
        .function("sceneToml", &Lab::scene_toml)
        .function("sceneName", &Lab::scene_name)
        .function("description", &Lab::description)
        .function("value", &Lab::value)
        .function("time", &Lab::time)
        .function("dt", &Lab::dt)
        .function("tMax", &Lab::t_max)
        .function("boxWidth", &Lab::box_width)
        .function("boxHeight", &Lab::box_height)
        .function("count", &Lab::count)
        .function("ubar", &Lab::ubar)
        .function("tau", &Lab::tau)
        .function("threshold", &Lab::threshold)
        .function("kineticEnergy", &Lab::kinetic_energy_now)
        .function("potentialEnergy", &Lab::potential_energy_now)
        .function("hasGravity", &Lab::has_gravity)
        .function("collisions", &Lab::collisions)
        .function("changed", &Lab::changed)
        .function("particlesPointer", &Lab::particles_pointer)
        .function("segmentsPointer", &Lab::segments_pointer)
        .function("segmentCount", &Lab::segment_count);
}
