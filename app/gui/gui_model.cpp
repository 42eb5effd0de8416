#include "gui_model.hpp"

#include "app/cli/output_files.hpp"
#include "studies/run_directory.hpp"

#include "core/generator.hpp"
#include "core/init.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace pb::gui {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::string json_short(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// ---- event log ----------------------------------------------------------------

EventLog::~EventLog() {
    if (file_) std::fclose(file_);
}

void EventLog::open(const std::string& path) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw SceneError("--log-events: cannot create '" + path + "'");
}

void EventLog::event(const std::string& name, const std::string& fields) {
    if (!file_) return;
    std::string line = "{\"frame\":" + std::to_string(frame_) + ",\"t\":" + json_short(t_) +
                       ",\"event\":" + json_string(name);
    if (!fields.empty()) line += "," + fields;
    line += "}\n";
    std::fputs(line.c_str(), file_);
    std::fflush(file_);
}

void EventLog::set(const std::string& key, double value) {
    event("set", "\"key\":" + json_string(key) + ",\"value\":" + json_short(value));
}

void EventLog::set(const std::string& key, const std::string& value) {
    event("set", "\"key\":" + json_string(key) + ",\"value\":" + json_string(value));
}

void EventLog::set_bool(const std::string& key, bool value) {
    event("set", "\"key\":" + json_string(key) + ",\"value\":" + (value ? "true" : "false"));
}

// ---- particle count ---------------------------------------------------------------

Rng count_rng_for(const Scene& scene) { return Rng(scene.particles.seed ^ 0x9e3779b97f4a7c15ULL); }

long count_capacity(const Scene& scene) {
    const auto& p = scene.particles;
    const double r = (p.radius_min > 0 && p.radius_max > 0) ? 0.5 * (p.radius_min + p.radius_max) : p.radius;
    if (!(r > 0)) return 1;
    const double area = scene.box.width * scene.box.height;
    return std::max(1L, static_cast<long>(0.5 * area / (kPi * r * r)));
}

CountChange set_particle_count(Simulation& sim, std::size_t target, Rng& rng) {
    CountChange change;
    State& s = sim.edit_state();
    change.before = s.size();
    const Scene& scene = sim.scene();
    const auto& pp = scene.particles;

    if (target < s.size()) {
        // remove the last ones added: the highest ids, largest index first so
        // that remove_swap never moves a particle that is still to go
        std::vector<std::size_t> doomed;
        for (std::size_t i = 0; i < s.size(); ++i)
            if (s.id[i] >= static_cast<std::int32_t>(target)) doomed.push_back(i);
        std::sort(doomed.rbegin(), doomed.rend());
        for (std::size_t i : doomed) s.remove_swap(i);
    } else if (target > s.size()) {
        // the scene's generator, continuing the slider's own random stream
        ParticleGenerator generator(scene, rng);
        const bool spread = pp.radius_min > 0 && pp.radius_max > 0;
        double max_r = spread ? pp.radius_max : pp.radius;
        for (double r : s.radius) max_r = std::max(max_r, r);
        Occupancy occupied(scene.box, max_r, target);
        occupied.add_all(s);
        // fewer tries than a scene start: the window must not stall on a full box
        constexpr long kTries = 4000;
        const auto placed = generator.place_particles(whole_box(scene.box), target - s.size(), occupied, kTries);
        change.fitted = s.size() + placed.centres.size() == target;
        std::vector<double> masses;
        for (double r : placed.radii) masses.push_back(particle_mass(scene, r, pp.density));
        // the new ones move as a scene's generated particles start
        const std::vector<Motion> motions = generator.draw_motions(masses);
        // State::add numbers the new particle by size: ids stay 0..N-1 because
        // removals always take the highest ids
        for (std::size_t k = 0; k < masses.size(); ++k)
            s.add(placed.centres[k], motions[k].velocity, placed.radii[k], masses[k], scene.inertia_factor(), 0.0,
                  motions[k].omega);
        rng = generator.rng();
    }
    change.after = s.size();
    sim.state_changed();
    return change;
}

// ---- mouse spring ---------------------------------------------------------------

void apply_drag_spring(State& state, std::size_t i, const Vec2& target, double h_s,
                       double rate_per_s, double max_speed) {
    if (i >= state.size() || !(h_s > 0)) return;
    const Vec2 wanted = rate_per_s * (target - state.position[i]);
    const double keep = std::exp(-2.0 * rate_per_s * h_s);
    Vec2 v = wanted + (state.velocity[i] - wanted) * keep;
    const double speed = v.norm();
    if (speed > max_speed && speed > 0) v *= max_speed / speed;
    state.velocity[i] = v;
}

long particle_at(const State& state, const Vec2& p, double slack_m) {
    long best = -1;
    double best_d2 = 0.0;
    for (std::size_t i = 0; i < state.size(); ++i) {
        const double d2 = (state.position[i] - p).squaredNorm();
        const double reach = state.radius[i] + slack_m;
        if (d2 <= reach * reach && (best < 0 || d2 < best_d2)) {
            best = static_cast<long>(i);
            best_d2 = d2;
        }
    }
    return best;
}

long index_of_id(const State& state, std::int32_t id) {
    for (std::size_t i = 0; i < state.size(); ++i)
        if (state.id[i] == id) return static_cast<long>(i);
    return -1;
}

// ---- history --------------------------------------------------------------------

void History::clear() {
    t.clear();
    ubar.clear();
    ke_trans.clear();
    ke_rot.clear();
    marks.clear();
    min_spacing = 0.0;
}

void History::add(double t_s, double ubar_value, double ke_t, double ke_r, std::size_t max_points) {
    if (!t.empty() && t_s - t.back() < min_spacing) return;
    t.push_back(t_s);
    ubar.push_back(ubar_value);
    ke_trans.push_back(ke_t);
    ke_rot.push_back(ke_r);
    if (t.size() < std::max<std::size_t>(max_points, 4)) return;
    // thin to every other point and keep that spacing from now on
    auto halve = [](std::vector<double>& a) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < a.size(); i += 2) a[k++] = a[i];
        a.resize(k);
    };
    const bool keep_last = (t.size() % 2) == 0;  // the newest point survives either way
    const double last[4] = {t.back(), ubar.back(), ke_trans.back(), ke_rot.back()};
    halve(t);
    halve(ubar);
    halve(ke_trans);
    halve(ke_rot);
    if (keep_last) {
        t.push_back(last[0]);
        ubar.push_back(last[1]);
        ke_trans.push_back(last[2]);
        ke_rot.push_back(last[3]);
    }
    min_spacing = t.size() > 1 ? (t.back() - t.front()) / (t.size() - 1) : 0.0;
}

std::size_t History::first_at(double t_from) const {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_from) - t.begin());
}

// ---- settings ---------------------------------------------------------------------

std::filesystem::path config_dir() {
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    if (xdg && *xdg && std::filesystem::path(xdg).is_absolute()) return std::filesystem::path(xdg) / "particlebox";
    const char* home = std::getenv("HOME");
    if (home && *home) return std::filesystem::path(home) / ".config" / "particlebox";
    return {};
}

Settings load_settings(const std::filesystem::path& file) {
    Settings s;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        const auto eq = line.find('=');
        if (eq == std::string::npos || line[0] == '#') continue;
        auto trim = [](std::string x) {
            const auto a = x.find_first_not_of(" \t\r");
            const auto b = x.find_last_not_of(" \t\r");
            return a == std::string::npos ? std::string() : x.substr(a, b - a + 1);
        };
        const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
        try {
            if (key == "window_w") s.window_w = std::clamp(std::stoi(value), 320, 16384);
            else if (key == "window_h") s.window_h = std::clamp(std::stoi(value), 240, 16384);
            else if (key == "scene") s.scene = value;
            else if (key == "color_mode") s.color_mode = std::clamp(std::stoi(value), 0, 2);
            else if (key == "history") s.history = std::max(0, std::stoi(value));
            else if (key == "speed") s.speed = std::max(0.0, std::stod(value));
            else if (key == "show_plots") s.show_plots = value == "1" || value == "true";
        } catch (const std::exception&) {
            // a damaged line keeps its default
        }
    }
    return s;
}

void save_settings(const std::filesystem::path& file, const Settings& s) {
    std::ostringstream out;
    out << "# particlebox window settings (rewritten on exit)\n"
        << "window_w = " << s.window_w << "\n"
        << "window_h = " << s.window_h << "\n"
        << "scene = " << s.scene << "\n"
        << "color_mode = " << s.color_mode << "\n"
        << "history = " << s.history << "\n"
        << "speed = " << json_short(s.speed) << "\n"
        << "show_plots = " << (s.show_plots ? "true" : "false") << "\n";
    write_file_atomic(file.string(), out.str());
}

// ---- state dump --------------------------------------------------------------------

void write_state_csv(const std::string& path, const State& state) { studies::write_final_state(path, state); }

}  // namespace pb::gui
