// New particles: where they go (grid, or random places that overlap nothing),
// their radii, velocities and spins. One generator serves the initial state
// (init.cpp), the window's N slider and inlets: each asks it for particles in
// a region of the box, against the particles already there.
//
// Its random numbers come from one Rng whose state can be saved and restored
// (for checkpoints): the same state and the same requests give the same
// particles, bit for bit.
#pragma once

#include "rng.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pb {

class BoundaryModel;

// An axis-aligned rectangle of the box, m. Parts outside the box do not count.
struct Region {
    Vec2 lo = Vec2::Zero();
    Vec2 hi = Vec2::Zero();
};
Region whole_box(const BoxParams& box);

// Where particles are, for "does a new disk overlap anything" while placing
// more: a cell grid over the box (cells at least the largest diameter wide)
// that grows as particles are added -- and, once asked to, the scene's
// [[wall]] obstacles.
class Occupancy {
public:
    // max_radius: the largest radius expected (a larger one still works, more
    // slowly); expected_count sizes the grid.
    Occupancy(const BoxParams& box, double max_radius, std::size_t expected_count);

    void add(const Vec2& centre, double radius);
    void add_all(const State& state);
    // From now on a disk also overlaps when it touches one of the scene's
    // [[wall]] obstacles (placed where they are at time t) or lies inside a
    // closed polygon: the obstacles' contact query of the steppers
    // (BoundaryModel::for_each_obstacle_contact, physics.md 10.1), with the
    // radius enlarged by the same relative gap of 1e-6. Nothing without
    // obstacles (placements stay bit for bit as before).
    void avoid_obstacles(const Scene& scene, double t = 0.0);
    // True when a disk at `centre` would overlap one already added (closer
    // than the sum of the radii, with a relative gap of 1e-6 so that no pair
    // starts touching); through the periodic images in a periodic box. And,
    // after avoid_obstacles, when it touches an obstacle (obstacle_overlap).
    bool overlaps(const Vec2& centre, double radius) const;
    // The obstacle part alone: false without avoid_obstacles.
    bool obstacle_overlap(const Vec2& centre, double radius) const;
    bool avoids_obstacles() const { return obstacles_ != nullptr; }
    std::size_t size() const { return centres_.size(); }

private:
    long cell_of(const Vec2& x) const;

    BoxParams box_;
    double max_radius_;
    long nx_ = 1, ny_ = 1;
    std::vector<std::int32_t> head_;  // first disk of each cell, -1: none
    std::vector<std::int32_t> next_;  // next disk of the same cell, per disk
    std::vector<Vec2> centres_;
    std::vector<double> radii_;
    std::shared_ptr<const BoundaryModel> obstacles_;  // null: particles only
    // the closed polygons among them: their first element and segment count
    std::vector<std::pair<std::size_t, std::size_t>> polygons_;
};

// A new particle's motion.
struct Motion {
    Vec2 velocity = Vec2::Zero();  // m/s
    double omega = 0.0;            // rad/s
};

// The random stream of [[group]] k (from 1) starts at its seed + k times this.
constexpr std::uint64_t kGroupSeedStride = 0xD1B54A32D192ED03ull;

// Placement tries per particle before place_in_region gives up.
constexpr long kDefaultPlacementTries = 20000;

class ParticleGenerator {
public:
    // Draws as the scene's [particles] table says, from particles.seed.
    explicit ParticleGenerator(const Scene& scene);
    // The same from another seed (the window's N slider uses its own stream).
    ParticleGenerator(const Scene& scene, std::uint64_t seed);
    // Continuing a random-number stream (kept by the caller, or restored
    // from a checkpoint).
    ParticleGenerator(const Scene& scene, const Rng& rng);
    // From explicit parameters: a population other than the scene's
    // [particles] table (a group's sizes and speeds) in the scene's box.
    ParticleGenerator(const BoxParams& box, const ParticleParams& particles, const Rng& rng);

    // One radius of the size distribution (physics.md 11.1): single, no draw;
    // uniform, one draw; discrete, one draw picking a radius with its number
    // fraction; lognormal, normal draws until one falls inside the truncation.
    // (An inlet's stream: the fractions hold on average.)
    double draw_radius() { return draw_radius(particles_); }
    // The same for another population's sizes, from this generator's stream
    // (an inlet of a [[group]]).
    double draw_radius(const ParticleParams& population);
    // The radii of a population of n at once. A discrete mixture gets its
    // counts exactly (discrete_counts), in an order shuffled with the
    // generator's stream so that the population is well mixed; the others
    // are n draw_radius() in turn.
    std::vector<double> draw_radii(std::size_t n);

    // A random centre in `region` where a disk of `radius` overlaps nothing in
    // `occupied`, and lies inside the region -- except along a periodic axis
    // that the region spans whole, where the centre may be anywhere and the
    // disk wraps. On success the disk is added to `occupied`. Empty when the
    // disk does not fit the region (no draw made) or after max_tries draws
    // found no free place.
    std::optional<Vec2> place_in_region(const Region& region, double radius, Occupancy& occupied,
                                        long max_tries = kDefaultPlacementTries);

    // Up to `count` new particles in `region`: for each a radius, then its
    // place; stops at the first that finds no place (fewer come back).
    struct Placed {
        std::vector<Vec2> centres;  // m
        std::vector<double> radii;  // m
    };
    Placed place_particles(const Region& region, std::size_t count, Occupancy& occupied,
                           long max_tries = kDefaultPlacementTries);

    // Velocities and spins of a batch of new particles of these masses (kg).
    // uniform: speed uniform in [0, max_speed] at a uniform angle; maxwell:
    // Gaussian components, then (2 or more particles) the batch's momentum
    // removed, then all scaled so that the batch's mean speed is max_speed.
    // Spins uniform in [-max_omega, max_omega]. Per particle: velocity, then
    // spin.
    std::vector<Motion> draw_motions(const std::vector<double>& masses);

    // The random-number state, to save (Rng::save_state) and restore.
    Rng& rng() { return rng_; }
    const Rng& rng() const { return rng_; }

private:
    BoxParams box_;
    ParticleParams particles_;
    Rng rng_;
};

// The counts of a discrete mixture of n particles with these number
// fractions (summing to 1): n f_k rounded down, then the particles left over
// one each to the largest remainders n f_k - floor(n f_k) (ties: the first
// radius). The counts sum to n exactly and each is within 1 of n f_k.
std::vector<std::size_t> discrete_counts(std::size_t n, const std::vector<double>& fractions);

// The grid layout: the most particles of radius r it places in the box, and
// the first n of its centres (n at most that capacity). Walls: centres at
// least one diameter from each wall (as the report); a periodic box is tiled.
long grid_capacity(const BoxParams& box, double radius);
std::vector<Vec2> grid_positions(const BoxParams& box, long n, double radius);

}  // namespace pb
