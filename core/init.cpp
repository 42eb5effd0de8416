#include "init.hpp"

#include "generator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace pb {

namespace {

// The grid layout, or a SceneError when n particles of radius r do not fit it.
std::vector<Vec2> grid_layout(const Scene& scene, long n, double r) {
    const long capacity = grid_capacity(scene.box, r);
    if (n > capacity) {
        std::ostringstream msg;
        msg << scene.source << ": particles.count = " << n << " does not fit the grid layout: at most "
            << capacity << " particles of radius " << r << " m fit a " << scene.box.width
            << " x " << scene.box.height << " m box (centres one diameter from the walls)";
        throw SceneError(msg.str());
    }
    return grid_positions(scene.box, n, r);
}

// Random sequential placement without overlaps, or a SceneError when the
// particles do not fit.
std::vector<Vec2> random_layout(const Scene& scene, const std::vector<double>& radii, ParticleGenerator& generator) {
    const double r_max = *std::max_element(radii.begin(), radii.end());
    Occupancy occupied(scene.box, r_max, radii.size());
    const Region box = whole_box(scene.box);
    std::vector<Vec2> out;
    out.reserve(radii.size());
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const std::optional<Vec2> centre = generator.place_in_region(box, radii[i], occupied);
        if (!centre) {
            double area = 0.0;
            for (double rr : radii) area += 3.141592653589793 * rr * rr;
            std::ostringstream msg;
            msg << scene.source << ": particles.count = " << radii.size()
                << " does not fit the random layout: placed " << i << " without overlaps, then gave up"
                << " (area fraction " << area / (scene.box.width * scene.box.height)
                << "; random placement jams near 0.5; use layout = \"grid\" or a larger box)";
            throw SceneError(msg.str());
        }
        out.push_back(*centre);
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

long grid_capacity(const Scene& scene, double radius) { return grid_capacity(scene.box, radius); }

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

    // the draws, in this order: radii, places (random layout), then per
    // particle its velocity and spin
    const auto& pp = scene.particles;
    ParticleGenerator generator(scene);
    const long n = pp.count;
    // none generated: the particles come from inlets (validation allows 0 only then)
    if (n == 0) return s;
    const std::vector<double> radii = generator.draw_radii(static_cast<std::size_t>(n));
    const double r_max = *std::max_element(radii.begin(), radii.end());

    const std::vector<Vec2> positions =
        pp.layout == Layout::Grid ? grid_layout(scene, n, r_max) : random_layout(scene, radii, generator);

    std::vector<double> masses(n);
    for (long i = 0; i < n; ++i) masses[i] = particle_mass(scene, radii[i], pp.density);
    const std::vector<Motion> motions = generator.draw_motions(masses);

    for (long i = 0; i < n; ++i)
        s.add(positions[i], motions[i].velocity, radii[i], masses[i], kappa, 0.0, motions[i].omega);
    check_masses(scene, s, "particles.radius and particles.density");
    return s;
}

}  // namespace pb
