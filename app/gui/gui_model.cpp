#include "gui_model.hpp"

#include "app/cli/output_files.hpp"
#include "studies/run_directory.hpp"

#include "core/generator.hpp"
#include "core/init.hpp"
#include "core/metrics.hpp"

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
        occupied.avoid_obstacles(scene, s.time);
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
    pe.clear();
    marks.clear();
    min_spacing = 0.0;
}

void History::add(double t_s, double ubar_value, double ke_t, double ke_r, double pe_j, std::size_t max_points) {
    if (!t.empty() && t_s - t.back() < min_spacing) return;
    t.push_back(t_s);
    ubar.push_back(ubar_value);
    ke_trans.push_back(ke_t);
    ke_rot.push_back(ke_r);
    pe.push_back(pe_j);
    if (t.size() < std::max<std::size_t>(max_points, 4)) return;
    // thin to every other point and keep that spacing from now on
    auto halve = [](std::vector<double>& a) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < a.size(); i += 2) a[k++] = a[i];
        a.resize(k);
    };
    const bool keep_last = (t.size() % 2) == 0;  // the newest point survives either way
    const double last[5] = {t.back(), ubar.back(), ke_trans.back(), ke_rot.back(), pe.back()};
    halve(t);
    halve(ubar);
    halve(ke_trans);
    halve(ke_rot);
    halve(pe);
    if (keep_last) {
        t.push_back(last[0]);
        ubar.push_back(last[1]);
        ke_trans.push_back(last[2]);
        ke_rot.push_back(last[3]);
        pe.push_back(last[4]);
    }
    min_spacing = t.size() > 1 ? (t.back() - t.front()) / (t.size() - 1) : 0.0;
}

std::size_t History::first_at(double t_from) const {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_from) - t.begin());
}

// ---- live measurements ------------------------------------------------------------

SpeedHistogram speed_histogram(const State& s, int bins, double v_max) {
    SpeedHistogram h;
    bins = std::max(bins, 1);
    if (!(v_max > 0)) v_max = 1.0;
    h.n = s.size();
    h.kT = granular_temperature(s);
    h.edges.resize(bins + 1);
    for (int k = 0; k <= bins; ++k) h.edges[k] = v_max * k / bins;
    h.density.assign(bins, 0.0);
    if (s.size() == 0) return h;
    // the centre-of-mass velocity, as granular_temperature takes it
    const Vec2 u = centre_of_mass_velocity(s);
    const double per_bin = bins / v_max;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double v = (s.velocity[i] - u).norm();
        const long k = static_cast<long>(v * per_bin);
        if (k >= 0 && k < bins) h.density[k] += 1.0;
    }
    const double norm = per_bin / static_cast<double>(s.size());  // count -> 1/(N dv)
    for (double& d : h.density) d *= norm;
    return h;
}

double MaxwellCurve::operator()(double v) const {
    if (!(kT > 0) || v < 0) return 0.0;
    double p = 0.0;
    for (std::size_t k = 0; k < mass.size(); ++k)
        p += weight[k] * (mass[k] * v / kT) * std::exp(-mass[k] * v * v / (2.0 * kT));
    return p;
}

MaxwellCurve maxwell_curve(const State& s, double kT) {
    MaxwellCurve c;
    c.kT = kT;
    if (s.size() == 0) return c;
    const auto [lo_it, hi_it] = std::minmax_element(s.mass.begin(), s.mass.end());
    const double lo = *lo_it, hi = *hi_it;
    constexpr int kClasses = 24;
    // one class when every mass is the same (to rounding)
    const int classes = hi > lo * (1 + 1e-12) ? kClasses : 1;
    std::vector<double> count(classes, 0.0), sum(classes, 0.0);
    const double span = classes > 1 ? std::log(hi / lo) : 1.0;
    for (double m : s.mass) {
        const int k = classes > 1 ? std::min(classes - 1, static_cast<int>(std::log(m / lo) / span * classes)) : 0;
        count[k] += 1.0;
        sum[k] += m;
    }
    for (int k = 0; k < classes; ++k)
        if (count[k] > 0) {
            c.mass.push_back(sum[k] / count[k]);
            c.weight.push_back(count[k] / static_cast<double>(s.size()));
        }
    return c;
}

void FieldGrid::reset(int nx, int ny, double width, double height) {
    nx_ = std::max(nx, 1);
    ny_ = std::max(ny, 1);
    width_ = width > 0 ? width : 1.0;
    height_ = height > 0 ? height : 1.0;
    weight_ = 0.0;
    for (auto* a : {&count_, &speed_, &mass_, &px_, &py_, &ke_}) a->assign(static_cast<std::size_t>(nx_) * ny_, 0.0);
}

void FieldGrid::accumulate(const State& s, double keep) {
    keep = std::clamp(keep, 0.0, 1.0);
    for (auto* a : {&count_, &speed_, &mass_, &px_, &py_, &ke_})
        for (double& x : *a) x *= keep;
    weight_ = weight_ * keep + 1.0;
    const double sx = nx_ / width_, sy = ny_ / height_;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const int cx = std::clamp(static_cast<int>(s.position[i].x() * sx), 0, nx_ - 1);
        const int cy = std::clamp(static_cast<int>(s.position[i].y() * sy), 0, ny_ - 1);
        const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
        const Vec2& v = s.velocity[i];
        const double m = s.mass[i];
        count_[c] += 1.0;
        speed_[c] += v.norm();
        mass_[c] += m;
        px_[c] += m * v.x();
        py_[c] += m * v.y();
        ke_[c] += 0.5 * m * v.squaredNorm();
    }
}

double FieldGrid::value(FieldKind kind, int i, int j) const {
    if (i < 0 || j < 0 || i >= nx_ || j >= ny_ || weight_ <= 0) return NAN;
    const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
    const double cell_area = (width_ / nx_) * (height_ / ny_);
    switch (kind) {
        case FieldKind::Density: return count_[c] / weight_ / cell_area;
        case FieldKind::Speed: return count_[c] > 0 ? speed_[c] / count_[c] : NAN;
        case FieldKind::Temperature:
            // (1/n) [sum 1/2 m v^2 - |sum m v|^2 / (2 sum m)]: kT about the cell's mean velocity
            if (!(count_[c] > 0) || !(mass_[c] > 0)) return NAN;
            return std::max(0.0, ke_[c] - 0.5 * (px_[c] * px_[c] + py_[c] * py_[c]) / mass_[c]) / count_[c];
        case FieldKind::Off: break;
    }
    return NAN;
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
            else if (key == "color_mode") s.color_mode = std::clamp(std::stoi(value), 0, 3);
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
