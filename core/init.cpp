#include "init.hpp"

#include "format.hpp"
#include "generator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace pb {

namespace {

// What a "does not fit" message adds when the scene has obstacles.
const char* obstacles_note(const Scene& scene) {
    return scene.walls.empty() ? "" : ", none touching a [[wall]] obstacle or inside a polygon";
}

// The grid layout, or a SceneError when n particles of radius r do not fit it.
// With [[wall]] obstacles, the sites that touch one (or lie inside a polygon)
// are skipped and the next sites of the full grid taken instead; without, or
// when none of the first n touches, the layout is the plain grid's.
std::vector<Vec2> grid_layout(const Scene& scene, long n, double r) {
    const long capacity = grid_capacity(scene.box, r);
    auto does_not_fit = [&](long fits) {
        std::ostringstream msg;
        msg << scene.source << ": particles.count = " << n << " does not fit the grid layout: at most " << fits
            << " particles of radius " << r << " m fit a " << scene.box.width << " x " << scene.box.height
            << " m box (centres one diameter from the walls" << obstacles_note(scene) << ")";
        throw SceneError(msg.str());
    };
    if (n > capacity) does_not_fit(capacity);
    std::vector<Vec2> sites = grid_positions(scene.box, n, r);
    if (scene.walls.empty()) return sites;
    Occupancy obstacles(scene.box, r, 1);
    obstacles.avoid_obstacles(scene);
    auto free = [&](const Vec2& x) { return !obstacles.obstacle_overlap(x, r); };
    if (std::all_of(sites.begin(), sites.end(), free)) return sites;
    // the densest grid, and the free sites on it; a grid of tiny particles
    // can have more sites than memory holds (radius 1e-300: found by the
    // fuzzer), so above kMaxSites the grid is refined by doubling from there
    constexpr long kMaxSites = 1L << 20;
    std::vector<Vec2> out;
    for (long m = std::min(capacity, kMaxSites);; m = std::min(capacity, 2 * m)) {
        out.clear();
        for (const Vec2& x : grid_positions(scene.box, m, r))
            if (free(x)) out.push_back(x);
        if (static_cast<long>(out.size()) >= n || m == capacity || m >= 8 * kMaxSites) break;
    }
    if (static_cast<long>(out.size()) < n) does_not_fit(static_cast<long>(out.size()));
    out.resize(static_cast<std::size_t>(n));
    return out;
}

// Random sequential placement without overlaps, or a SceneError when the
// particles do not fit.
std::vector<Vec2> random_layout(const Scene& scene, const std::vector<double>& radii, ParticleGenerator& generator) {
    const double r_max = *std::max_element(radii.begin(), radii.end());
    Occupancy occupied(scene.box, r_max, radii.size());
    occupied.avoid_obstacles(scene);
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
                << " does not fit the random layout: placed " << i << " without overlaps"
                << obstacles_note(scene) << ", then gave up"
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

// Generated particles in a box with Lees-Edwards images start in the steady
// simple-shear profile u_x = shear_rate (y - height/2) on top of their drawn
// velocities (physics.md 10.4), so a run measures the sheared state rather
// than the time the shear takes to reach the middle of the box.
void add_shear_profile(const Scene& scene, State& s) {
    if (scene.box.boundary != Boundary::LeesEdwards) return;
    for (std::size_t i = 0; i < s.size(); ++i)
        s.velocity[i].x() += scene.box.shear_rate * (s.position[i].y() - 0.5 * scene.box.height);
}

// Each [[group]] after the particles already there: its radii (counts exact
// for a discrete mixture), its places in its region -- the grid of the
// region, or random, never overlapping anything placed before -- then its
// velocities and spins, from a stream of its own.
void add_groups(const Scene& scene, State& s) {
    if (scene.groups.empty()) return;
    double r_max = 0.0;
    std::size_t total = s.size();
    for (double r : s.radius) r_max = std::max(r_max, r);
    for (const GroupParams& g : scene.groups) {
        r_max = std::max(r_max, g.particles.largest_radius());
        total += static_cast<std::size_t>(g.particles.count);
    }
    Occupancy occupied(scene.box, r_max, total);
    occupied.add_all(s);
    occupied.avoid_obstacles(scene);
    const double kappa = scene.inertia_factor();
    for (std::size_t k = 0; k < scene.groups.size(); ++k) {
        const GroupParams& group = scene.groups[k];
        const ParticleParams& pp = group.particles;
        const std::int32_t id = static_cast<std::int32_t>(k) + 1;
        // a stream per group, apart from the [particles] one and the inlets'
        ParticleGenerator generator(scene.box, pp, Rng(pp.seed + kGroupSeedStride * std::uint64_t(id)));
        const std::vector<double> radii = generator.draw_radii(static_cast<std::size_t>(pp.count));
        if (radii.empty()) continue;
        const Region region = group.has_region() ? Region{group.region_lo, group.region_hi} : whole_box(scene.box);
        std::vector<Vec2> centres;
        centres.reserve(radii.size());
        auto does_not_fit = [&](std::size_t placed) {
            std::ostringstream msg;
            msg << scene.source << ": [[group]] #" << (k + 1) << " (" << quoted_string(group.name)
                << ") count = " << pp.count << " does not fit its region: placed " << placed
                << " without overlaps" << obstacles_note(scene) << ", then found no room (accepted a count, sizes and region with room for "
                   "them; random layout jams near area fraction 0.5)";
            throw SceneError(msg.str());
        };
        if (pp.layout == Layout::Grid) {
            // the grid of the region tiled as a periodic box would be (centres at
            // least r from its edges), shifted into place; sites that overlap
            // particles already there are skipped
            const double r_big = *std::max_element(radii.begin(), radii.end());
            BoxParams sub;
            sub.width = region.hi.x() - region.lo.x();
            sub.height = region.hi.y() - region.lo.y();
            sub.set_boundary(Boundary::Periodic);
            const long capacity = grid_capacity(sub, r_big);
            std::vector<Vec2> sites = grid_positions(sub, std::min<long>(capacity, pp.count), r_big);
            bool all_free = true;
            for (const Vec2& x : sites) all_free = all_free && !occupied.overlaps(x + region.lo, r_big);
            if (!all_free) sites = grid_positions(sub, capacity, r_big);
            for (const Vec2& x : sites) {
                if (centres.size() == radii.size()) break;
                const Vec2 centre = x + region.lo;
                if (occupied.overlaps(centre, r_big)) continue;
                occupied.add(centre, radii[centres.size()]);
                centres.push_back(centre);
            }
            if (centres.size() < radii.size()) does_not_fit(centres.size());
        } else {
            for (double r : radii) {
                const std::optional<Vec2> centre = generator.place_in_region(region, r, occupied);
                if (!centre) does_not_fit(centres.size());
                centres.push_back(*centre);
            }
        }
        std::vector<double> masses(radii.size());
        for (std::size_t i = 0; i < radii.size(); ++i) masses[i] = particle_mass(scene, radii[i], pp.density);
        const std::vector<Motion> motions = generator.draw_motions(masses);
        for (std::size_t i = 0; i < radii.size(); ++i)
            s.add(centres[i], motions[i].velocity, radii[i], masses[i], kappa, 0.0, motions[i].omega, id);
    }
    check_masses(scene, s, "[[group]] radius and density");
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
        add_groups(scene, s);
        return s;
    }

    // the draws, in this order: radii, places (random layout), then per
    // particle its velocity and spin
    const auto& pp = scene.particles;
    ParticleGenerator generator(scene);
    const long n = pp.count;
    // none generated: the particles come from groups or inlets (validation allows 0 only then)
    if (n == 0) {
        add_groups(scene, s);
        return s;
    }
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
    add_groups(scene, s);
    add_shear_profile(scene, s);
    return s;
}

}  // namespace pb
