#include "gui_model.hpp"

#include "app/cli/output_files.hpp"

#include "core/init.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_map>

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

namespace {

// A hash grid of disks for "does a new disk overlap anything" queries. Cells
// are at least one largest diameter wide, so any overlapping pair lies in
// neighbouring cells.
class FreeSpace {
public:
    FreeSpace(const Scene& scene, const State& state, double max_radius)
        : W_(scene.box.width), H_(scene.box.height),
          periodic_(scene.box.boundary == Boundary::Periodic) {
        cell_ = std::max(2.0 * max_radius, 1e-9);
        nx_ = std::max(1L, static_cast<long>(W_ / cell_));
        ny_ = std::max(1L, static_cast<long>(H_ / cell_));
        // cells may be a little wider than cell_ (a whole number fill the box)
        cw_ = W_ / nx_;
        ch_ = H_ / ny_;
        for (std::size_t i = 0; i < state.size(); ++i) insert(state.position[i], state.radius[i]);
    }

    bool free(const Vec2& x, double r) const {
        const long cx = cell_x(x.x()), cy = cell_y(x.y());
        for (long dy = -1; dy <= 1; ++dy) {
            for (long dx = -1; dx <= 1; ++dx) {
                long ix = cx + dx, iy = cy + dy;
                if (periodic_) {
                    ix = (ix + nx_) % nx_;
                    iy = (iy + ny_) % ny_;
                } else if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) {
                    continue;
                }
                auto it = cells_.find(ix + iy * nx_);
                if (it == cells_.end()) continue;
                for (const auto& d : it->second) {
                    double ddx = d.x.x() - x.x(), ddy = d.x.y() - x.y();
                    if (periodic_) {
                        ddx -= W_ * std::round(ddx / W_);
                        ddy -= H_ * std::round(ddy / H_);
                    }
                    const double reach = d.r + r;
                    if (ddx * ddx + ddy * ddy < reach * reach) return false;
                }
            }
        }
        return true;
    }

    void insert(const Vec2& x, double r) { cells_[cell_x(x.x()) + cell_y(x.y()) * nx_].push_back({x, r}); }

private:
    struct Disk {
        Vec2 x;
        double r;
    };
    long cell_x(double x) const { return std::clamp(static_cast<long>(std::floor(x / cw_)), 0L, nx_ - 1); }
    long cell_y(double y) const { return std::clamp(static_cast<long>(std::floor(y / ch_)), 0L, ny_ - 1); }

    double W_, H_;
    bool periodic_;
    double cell_ = 1.0, cw_ = 1.0, ch_ = 1.0;
    long nx_ = 1, ny_ = 1;
    std::unordered_map<long, std::vector<Disk>> cells_;
};

}  // namespace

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
        const bool spread = pp.radius_min > 0 && pp.radius_max > 0;
        double max_r = spread ? pp.radius_max : pp.radius;
        for (double r : s.radius) max_r = std::max(max_r, r);
        FreeSpace space(scene, s, max_r);
        const double W = scene.box.width, H = scene.box.height;
        const bool periodic = scene.box.boundary == Boundary::Periodic;
        // State::add numbers the new particle by size: ids stay 0..N-1 because
        // removals always take the highest ids
        constexpr int kAttempts = 4000;
        while (s.size() < target) {
            const double r = spread ? rng.uniform(pp.radius_min, pp.radius_max) : pp.radius;
            bool placed = false;
            for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
                Vec2 x = periodic ? Vec2(rng.uniform(0.0, W), rng.uniform(0.0, H))
                                  : Vec2(rng.uniform(r, W - r), rng.uniform(r, H - r));
                if (!periodic && (W < 2 * r || H < 2 * r)) break;
                if (!space.free(x, r)) continue;
                // speed and spin as the scene's generator draws them
                Vec2 v;
                if (pp.velocity_distribution == VelocityDistribution::Maxwell) {
                    // 2D Maxwell: mean speed = sigma sqrt(pi/2)
                    const double sigma = pp.max_speed / std::sqrt(kPi / 2.0);
                    v = Vec2(sigma * rng.normal(), sigma * rng.normal());
                } else {
                    const double speed = rng.uniform(0.0, pp.max_speed);
                    const double theta = rng.uniform(0.0, 2.0 * kPi);
                    v = Vec2(speed * std::cos(theta), speed * std::sin(theta));
                }
                const double omega = rng.uniform(-pp.max_omega, pp.max_omega);
                s.add(x, v, r, particle_mass(scene, r, pp.density), scene.inertia_factor(), 0.0, omega);
                space.insert(x, r);
                placed = true;
            }
            if (!placed) {
                change.fitted = false;
                break;
            }
        }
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

void write_state_csv(const std::string& path, const State& state) {
    std::vector<std::size_t> order(state.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return state.id[a] < state.id[b]; });
    std::string text = "id,x,y,vx,vy,angle,omega,radius,mass\n";
    char buf[512];
    for (std::size_t i : order) {
        std::snprintf(buf, sizeof buf, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", state.id[i],
                      state.position[i].x(), state.position[i].y(), state.velocity[i].x(), state.velocity[i].y(),
                      angle_at(state, i), state.omega[i], state.radius[i], state.mass[i]);
        text += buf;
    }
    write_file_atomic(path, text);
}

}  // namespace pb::gui
