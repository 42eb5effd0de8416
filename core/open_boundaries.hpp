// Open boundaries (physics.md 10.4): particles leave through open box sides
// and outlets, and enter at inlets, recirculated or new. The time-stepped
// stepper calls begin_step before it moves the particles and end_step after
// its contacts, so particles leave and enter only at step boundaries.
//
// Leaving: a particle whose centre is beyond an open side of the box, or
// whose centre's path over the step (the segment from where it was at the
// start of the step to where it is at the end) crosses an outlet segment in
// either direction. It is counted as discharged (number and mass) and its id
// is never given again; through an outlet with reinsert = "<inlet>" it waits
// in the queue of that inlet and re-enters there, with its id, radius, mass
// and inertia, at the inlet's velocity and no spin.
//
// Entering: at the end of the step that ends at time t an inlet has made
// min(count, floor(rate (min(t, t_stop) - t_start))) new particles in all
// (count 0: no limit), t >= t_start -- the rate integrated exactly rather than
// summed step by step, so that no round-off loses a particle. Queued
// (recirculated) particles go first, whatever the rate and the time window.
// Each is placed by the one generator (generator.hpp) where it overlaps
// nothing; when it finds no room, it and the rest of that inlet's particles
// wait for a later step. New particles take their radius from [particles]
// (its size spread), their mass from particles.density, velocity the inlet's.
//
// Counts: at every step boundary, particles in the box + discharged =
// initial + inserted (a recirculated particle is discharged once and inserted
// once each time round; one waiting in a queue is discharged, not inserted).
//
// The inlets' random numbers come from their own stream, seeded from
// particles.seed (so the initial state's draws are untouched); its state,
// the per-inlet counts, the queue and the counters are saved by checkpoints.
#pragma once

#include "boundary.hpp"
#include "generator.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace pb {

// A recirculated particle waiting to re-enter.
struct QueuedParticle {
    std::int32_t id = 0;
    std::int32_t inlet = 0;  // index into Scene::inlets
    double radius = 0.0;     // m
    double mass = 0.0;       // kg
    double inertia = 0.0;    // kg m^2
    std::int32_t group = 0;  // its population (State::group)
};

// Everything the open boundaries carry from step to step (for checkpoints),
// except the random-number state (OpenBoundaries::rng_words).
struct OpenBoundaryState {
    std::int64_t discharged = 0;          // particles that left, recirculated ones included
    double discharged_mass = 0.0;         // kg, their mass
    std::int64_t inserted = 0;            // particles that entered, re-inserted ones included
    std::optional<double> first_outflow;  // s, the end of the step in which the first one left
    std::vector<std::int64_t> made;       // per inlet: new (not re-inserted) particles made so far
    std::vector<QueuedParticle> queue;    // in the order they left
};

class OpenBoundaries {
public:
    // True when the scene has an open side, an outlet or an inlet: then the
    // run's outputs gain the flow columns and fields.
    static bool in_scene(const Scene& scene);

    // Takes the scene's outlets and inlets (again after a scene change: the
    // counts, queue and random state are kept). The random stream starts at
    // the first configure.
    void configure(const Scene& scene);
    bool active() const { return active_; }

    // The centres at the start of a step (with outlets only: their crossing test).
    void begin_step(const State& s);
    // Removes what left and adds what enters; true when the particles changed
    // (the caller rebuilds what it derived from them).
    bool end_step(State& s, const BoundaryModel& boundary);

    // A centre beyond an open side: leaving in this step, not invalid.
    bool beyond_open_side(const Vec2& x) const;

    const OpenBoundaryState& state() const { return state_; }
    std::size_t queued() const { return state_.queue.size(); }
    // The inlets' random-number state as words (Rng::save_state's fields in
    // its order: the engine, the spare's flag, the spare's bits); empty
    // without inlets.
    std::vector<std::uint64_t> rng_words() const;
    // Throws std::runtime_error when the words or the state do not fit the scene.
    void restore(const OpenBoundaryState& state, const std::vector<std::uint64_t>& rng_words);

private:
    bool leaves(const State& s, std::size_t i, std::int32_t& reinsert_at) const;
    void remove_leaving(State& s, bool& changed);
    void insert_entering(State& s, bool& changed);

    Scene scene_;
    bool active_ = false;
    bool open_side_[4] = {false, false, false, false};  // BoxSide order
    std::vector<std::int32_t> reinsert_;                // per outlet: inlet index, -1 none
    std::optional<ParticleGenerator> generator_;        // with inlets
    std::vector<Vec2> start_;                           // centres at the start of the step
    OpenBoundaryState state_;
};

}  // namespace pb
