#include "init.hpp"

#include "pair_search.hpp"
#include "rng.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pb {

namespace {

constexpr double kTwoPi = 6.283185307179586;
// Grid neighbours keep this much gap (relative), so no pair starts touching.
constexpr double kGridGap = 1e-6;

struct GridShape {
    long max_cols = 0, max_rows = 0;
    double margin = 0.0;  // centre distance kept from the walls, m
};

// Walls: centres at least one diameter from each wall (as the report); a
// periodic box has no walls, the grid cells tile it.
GridShape grid_shape(const Scene& scene, double r) {
    GridShape g;
    const double pitch = 2.0 * r * (1.0 + kGridGap);
    // counts are capped (a box 1e308 m wide would overflow a long): no scene
    // has more than 2^31 particles, so 2^31 rows or columns are as good as more
    const double cap = 2147483648.0;
    auto count = [&](double span) { return static_cast<long>(std::min(std::floor(span / pitch), cap)); };
    if (scene.box.boundary == Boundary::Periodic) {
        g.max_cols = count(scene.box.width);
        g.max_rows = count(scene.box.height);
    } else {
        g.margin = 2.0 * r;
        const double aw = scene.box.width - 2.0 * g.margin;
        const double ah = scene.box.height - 2.0 * g.margin;
        if (!(aw >= 0.0 && ah >= 0.0)) return g;
        g.max_cols = count(aw) + 1;
        g.max_rows = count(ah) + 1;
    }
    return g;
}

std::vector<Vec2> grid_positions(const Scene& scene, long n, double r) {
    const GridShape g = grid_shape(scene, r);
    if (n > g.max_cols * g.max_rows) {
        std::ostringstream msg;
        msg << scene.source << ": particles.count = " << n << " does not fit the grid layout: at most "
            << g.max_cols * g.max_rows << " particles of radius " << r << " m fit a " << scene.box.width
            << " x " << scene.box.height << " m box (centres one diameter from the walls)";
        throw SceneError(msg.str());
    }
    const double W = scene.box.width, H = scene.box.height;
    // clamped as a double first: n W / H can overflow (found by the fuzzer)
    const double ideal_cols = std::ceil(std::sqrt(double(n) * (W / H)));
    long cols = static_cast<long>(std::clamp(ideal_cols, 1.0, double(std::max(1L, g.max_cols))));
    long rows = (n + cols - 1) / cols;
    if (rows > g.max_rows) {
        rows = g.max_rows;
        cols = (n + rows - 1) / rows;
    }
    std::vector<Vec2> out;
    out.reserve(n);
    for (long k = 0; k < n; ++k) {
        const long col = k % cols, row = k / cols;
        double x, y;
        if (scene.box.boundary == Boundary::Periodic) {
            x = (col + 0.5) * W / cols;
            y = (row + 0.5) * H / rows;
        } else {
            const double aw = W - 2.0 * g.margin, ah = H - 2.0 * g.margin;
            // the fraction first: aw * col overflows in a 1e308 m box (fuzzer)
            x = cols > 1 ? g.margin + aw * (col / double(cols - 1)) : 0.5 * W;
            y = rows > 1 ? g.margin + ah * (row / double(rows - 1)) : 0.5 * H;
        }
        out.emplace_back(x, y);
    }
    return out;
}

// Random sequential placement without overlaps, checked on a cell grid.
std::vector<Vec2> random_positions(const Scene& scene, const std::vector<double>& radii, Rng& rng) {
    const double W = scene.box.width, H = scene.box.height;
    const bool periodic = scene.box.boundary == Boundary::Periodic;
    const double r_max = *std::max_element(radii.begin(), radii.end());
    // cells of at least a diameter, and not many more cells than particles
    // (a huge box must not mean a huge array)
    const GridDimensions dims = grid_dimensions(W, H, 2.0 * r_max, radii.size());
    const long ncx = dims.nx, ncy = dims.ny;
    // cells as linked lists in flat arrays: head of each cell, next of each particle
    std::vector<std::int32_t> head(static_cast<std::size_t>(ncx * ncy), -1);
    std::vector<std::int32_t> next;
    next.reserve(radii.size());
    std::vector<Vec2> out;
    out.reserve(radii.size());
    auto cell_of = [&](double v, double L, long nc) {
        return cell_index(v / L * nc, nc);
    };
    const long attempts_per_particle = 20000;
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const double r = radii[i];
        bool placed = false;
        for (long attempt = 0; attempt < attempts_per_particle && !placed; ++attempt) {
            Vec2 x = periodic ? Vec2(rng.uniform(0.0, W), rng.uniform(0.0, H))
                              : Vec2(rng.uniform(r, W - r), rng.uniform(r, H - r));
            const long cx = cell_of(x.x(), W, ncx), cy = cell_of(x.y(), H, ncy);
            bool free = true;
            for (long dy = -1; dy <= 1 && free; ++dy)
                for (long dx = -1; dx <= 1 && free; ++dx) {
                    long nx = cx + dx, ny = cy + dy;
                    if (periodic) {
                        nx = (nx + ncx) % ncx;
                        ny = (ny + ncy) % ncy;
                    } else if (nx < 0 || ny < 0 || nx >= ncx || ny >= ncy) {
                        continue;
                    }
                    for (std::int32_t j = head[ny * ncx + nx]; j >= 0; j = next[j]) {
                        Vec2 d = out[j] - x;
                        if (periodic) {
                            d.x() -= W * std::round(d.x() / W);
                            d.y() -= H * std::round(d.y() / H);
                        }
                        const double sigma = r + radii[j];
                        if (d.squaredNorm() < sigma * sigma * (1.0 + kGridGap)) {
                            free = false;
                            break;
                        }
                    }
                }
            if (free) {
                next.push_back(head[cy * ncx + cx]);
                head[cy * ncx + cx] = static_cast<std::int32_t>(out.size());
                out.push_back(x);
                placed = true;
            }
        }
        if (!placed) {
            double area = 0.0;
            for (double rr : radii) area += 3.141592653589793 * rr * rr;
            std::ostringstream msg;
            msg << scene.source << ": particles.count = " << radii.size()
                << " does not fit the random layout: placed " << i << " without overlaps, then gave up"
                << " (area fraction " << area / (W * H)
                << "; random placement jams near 0.5; use layout = \"grid\" or a larger box)";
            throw SceneError(msg.str());
        }
    }
    return out;
}

// Masses and moments of inertia must be ordinary positive numbers: a radius
// of 1e-300 m makes a mass of 0 kg and an infinite inverse mass.
void check_masses(const Scene& scene, const State& s, const char* keys) {
    for (std::size_t i = 0; i < s.size(); ++i)
        if (!(std::isnormal(s.mass[i]) && std::isnormal(s.inertia[i]) && std::isfinite(s.inv_mass[i]) &&
              std::isfinite(s.inv_inertia[i]))) {
            std::ostringstream msg;
            msg << scene.source << ": " << keys << " give particle " << i << " a mass of " << s.mass[i]
                << " kg and a moment of inertia of " << s.inertia[i]
                << " kg m^2: accepted values whose mass and inertia are positive normal numbers";
            throw SceneError(msg.str());
        }
}

}  // namespace

double particle_mass(const Scene& scene, double radius, double density) {
    return density * scene.volume(radius);
}

long grid_capacity(const Scene& scene, double radius) {
    const GridShape g = grid_shape(scene, radius);
    return g.max_cols * g.max_rows;
}

State make_initial_state(const Scene& scene) {
    State s;
    const double kappa = scene.inertia_factor();
    if (!scene.explicit_particles.empty()) {
        for (const auto& p : scene.explicit_particles) {
            const double r = p.radius > 0.0 ? p.radius : scene.particles.radius;
            const double rho = p.density > 0.0 ? p.density : scene.particles.density;
            const double m = p.mass > 0.0 ? p.mass : particle_mass(scene, r, rho);
            s.add(Vec2(p.x, p.y), Vec2(p.vx, p.vy), r, m, kappa, p.angle, p.omega);
        }
        check_masses(scene, s, "[[particle]] radius, density and mass");
        return s;
    }

    const auto& pp = scene.particles;
    Rng rng(pp.seed);
    const long n = pp.count;
    std::vector<double> radii(n, pp.radius);
    const bool spread = pp.radius_min > 0.0 && pp.radius_max > 0.0;
    if (spread)
        for (auto& r : radii) r = rng.uniform(pp.radius_min, pp.radius_max);
    const double r_max = *std::max_element(radii.begin(), radii.end());

    const std::vector<Vec2> positions =
        pp.layout == Layout::Grid ? grid_positions(scene, n, r_max) : random_positions(scene, radii, rng);

    std::vector<Vec2> velocities(n);
    std::vector<double> spins(n);
    if (pp.velocity_distribution == VelocityDistribution::Uniform) {
        // the report's start: speed uniform in [0, max], direction uniform
        for (long i = 0; i < n; ++i) {
            const double speed = rng.uniform(0.0, pp.max_speed);
            const double theta = rng.uniform(0.0, kTwoPi);
            velocities[i] = speed * Vec2(std::cos(theta), std::sin(theta));
            spins[i] = rng.uniform(-pp.max_omega, pp.max_omega);
        }
    } else {
        // Maxwellian components, zero total momentum, scaled to the asked mean speed
        for (long i = 0; i < n; ++i) {
            const double vx = rng.normal();
            const double vy = rng.normal();
            velocities[i] = Vec2(vx, vy);
            spins[i] = rng.uniform(-pp.max_omega, pp.max_omega);
        }
        if (n >= 2) {
            Vec2 momentum = Vec2::Zero();
            double total_mass = 0.0;
            for (long i = 0; i < n; ++i) {
                const double m = particle_mass(scene, radii[i], pp.density);
                momentum += m * velocities[i];
                total_mass += m;
            }
            const Vec2 drift = momentum / total_mass;
            for (auto& v : velocities) v -= drift;
        }
        double mean_speed = 0.0;
        for (const auto& v : velocities) mean_speed += v.norm();
        mean_speed /= double(n);
        const double scale = mean_speed > 0.0 ? pp.max_speed / mean_speed : 0.0;
        for (auto& v : velocities) v *= scale;
    }

    for (long i = 0; i < n; ++i)
        s.add(positions[i], velocities[i], radii[i], particle_mass(scene, radii[i], pp.density), kappa,
              0.0, spins[i]);
    check_masses(scene, s, "particles.radius and particles.density");
    return s;
}

}  // namespace pb
