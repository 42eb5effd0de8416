// The particles of a simulation: parallel arrays, one entry per particle.
// Everything a step changes about a particle lives here; everything it does not
// change lives in the Scene (parameters) or in per-particle constants derived
// from it. The rest of what a step depends on (counters, the report model's
// contact memory, the event-driven stepper's queue) is in the structs of
// simulation.hpp and event_driven.hpp, and a checkpoint copies all of them.
//
// Angles are advanced lazily while nothing changes a spin: then the stored
// angle[i] is the angle at angle_time, and angle_at(s, i) is the angle now.
// Read angles through angle_at.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace pb {

using Vec2 = Eigen::Vector2d;

struct State {
    double time = 0.0;        // s of simulated time
    std::int64_t steps = 0;   // steps taken since t = 0
    double angle_time = 0.0;  // s: the time the stored angles refer to (<= time)

    std::vector<Vec2> position;       // (N x 2) m, box corner at the origin
    std::vector<Vec2> velocity;       // (N x 2) m/s
    std::vector<double> angle;        // (N) rad, counter-clockwise
    std::vector<double> omega;        // (N) rad/s, + is counter-clockwise (z out of screen)
    std::vector<double> radius;       // (N) m
    std::vector<double> mass;         // (N) kg
    std::vector<double> inv_mass;     // (N) 1/kg
    std::vector<double> inertia;      // (N) kg m^2 about the centre
    std::vector<double> inv_inertia;  // (N) 1/(kg m^2)
    std::vector<std::int32_t> id;     // (N) stable identity (rows of final_state.csv)
    std::vector<std::int32_t> group;  // (N) population: 0 [particles], 1 + k the scene's [[group]] k
    // The id the next new particle gets. Ids are never reused, also once
    // particles have left (open boundaries); while none has left, ids are
    // 0 .. N-1 as they always were.
    std::int32_t next_id = 0;

    std::size_t size() const { return position.size(); }

    // Appends one particle; inertia = kappa m r^2 (kappa 2/5 sphere, 1/2 disk).
    void add(const Vec2& x, const Vec2& v, double radius_m, double mass_kg,
             double kappa, double angle_rad = 0.0, double omega_rad_s = 0.0, std::int32_t group_id = 0) {
        position.push_back(x);
        velocity.push_back(v);
        angle.push_back(angle_rad);
        omega.push_back(omega_rad_s);
        radius.push_back(radius_m);
        mass.push_back(mass_kg);
        inv_mass.push_back(1.0 / mass_kg);
        const double I = kappa * mass_kg * radius_m * radius_m;
        inertia.push_back(I);
        inv_inertia.push_back(1.0 / I);
        // a state assembled array by array (tests) may not have set next_id
        next_id = std::max(next_id, static_cast<std::int32_t>(id.size()));
        id.push_back(next_id++);
        // a state assembled array by array may have left the groups out
        group.resize(id.size() - 1, 0);
        group.push_back(group_id);
    }

    // Removes particle i by moving the last one into its place (ids are kept).
    void remove_swap(std::size_t i) {
        const std::size_t last = size() - 1;
        auto swap_pop = [&](auto& a) { a[i] = a[last]; a.pop_back(); };
        swap_pop(position); swap_pop(velocity); swap_pop(angle); swap_pop(omega);
        swap_pop(radius); swap_pop(mass); swap_pop(inv_mass); swap_pop(inertia);
        swap_pop(inv_inertia); swap_pop(id);
        if (group.size() == last + 1) swap_pop(group);
    }
};

// The angle of particle i at s.time, rad: the stored angle advanced with the
// (constant) spin since angle_time.
inline double angle_at(const State& s, std::size_t i) {
    if (s.time == s.angle_time) return s.angle[i];
    return s.angle[i] + s.omega[i] * (s.time - s.angle_time);
}

}  // namespace pb
