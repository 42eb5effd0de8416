// Event-driven hard-sphere stepping (physics.md 7.4): between events every
// particle flies freely and exactly (a straight line, or a parabola
// x + v t + a t^2/2 under a uniform acceleration a); events are processed one
// at a time, in time order, at the exact instant of contact.
//
// Events
//   * pair contact: |d + w t + A t^2/2| = s12 with d = x_j - x_i, w = v_j - v_i,
//     A = a_j - a_i. With equal accelerations (the usual case: gravity acts on
//     every particle alike) A = 0 and the root is the cancellation-free
//     t* = (|d|^2 - s12^2)/(-b + sqrt(D)), b = d.w < 0, D > 0 of physics.md 7.4.
//     When A != 0 (one of the two rests on a wall, or buoyancy with unequal
//     densities) the first down-crossing of the quartic is bracketed between
//     the critical points (roots of its cubic derivative) and polished by
//     safeguarded Newton.
//   * wall contact (closed box): the signed gap s(t) = s0 + u t + alpha t^2/2
//     to each wall (s0 = x - r for the left wall, W - r - x right, y - r floor,
//     H - r - y ceiling), first zero with s decreasing, in the
//     cancellation-free forms of physics.md 7.4 -- for any gravity vector.
//   * obstacle contact ([[wall]] segments at rest, physics.md 10.1): the face
//     of a segment (thickness included) from either side -- each side's gap
//     n.(x - a) - (r + thickness) is a quadratic in t, its down-crossing taken
//     in the forms above and kept if the foot of the centre then lies on the
//     segment -- and each corner the segment owns (its end b; its start a
//     unless the previous segment of the chain ends there), a fixed point met
//     by the quartic of the pair contact. All obstacle elements are predicted
//     for every particle (scenes have few). A corner touched where a face of
//     the chain is as near counts as that face (no ghost collisions).
//   * cell crossing: particles live in a uniform grid of cells of side at least
//     the largest diameter; a pair is only predicted when the two are in
//     neighbouring cells, and a particle that crosses into another cell
//     predicts again against its new neighbours. Periodic boxes: crossing the
//     box edge wraps the position; pair predictions use the minimum image
//     (grids of fewer than 4 cells along an axis become one cell there, and
//     then the three images along that axis are all tried).
//
// Book-keeping: each particle owns at most one event, the earliest of its
// predictions, in its slot of the queue (core/event_queue.hpp, a tournament
// tree: a new prediction replaces the old one in place, so nothing stale is
// ever popped); events are processed in the order (time, owner). A pair event
// is out of date when the partner's velocity changed since the prediction
// (per-particle collision counter); it makes its owner predict again at that
// time, which is exact because the owner's own motion did not change. After a
// collision only the two partners predict again. Particles are synchronised
// lazily: each has its own time of last update and is brought to the event time
// only when it takes part; advance_to() synchronises everyone at its end.
//
// Collisions: collide_pair / collide_wall (Crowe model, physics.md 2 and 3)
// with e, f, e_w, f_w of the scene and rest_velocity 0, applied at the exact
// contact. collision.model = "report-original" uses the seed's exchange and
// box.wall_model = "report" the seed's wall rule, each once per contact.
//
// Inelastic collapse (physics.md 7.4)
//   * TC model (Luding & McNamara 1998): a pair collision in which either
//     particle collided (pair or wall) less than collision.tc_time ago is
//     elastic, e = 1 and f = 0 (no dissipation at all); tc_time = 0 turns it
//     off. Wall collisions always use e_w, f_w (the resting rule below ends a
//     sequence of bounces instead).
//   * Resting on a wall: when the acceleration pushes a particle towards a wall
//     (the floor under gravity; any wall for a tilted gravity) and an impact
//     would rebound slower than v_rest = sqrt(2 |alpha| h_rest), i.e. rise less
//     than h_rest = kRestHeight r = 1e-9 r (for r = 2 cm, g = 9.81: 2e-5 m/s),
//     the impact is made perfectly inelastic (friction as usual), the normal
//     velocity is set to exactly 0, the centre exactly to contact, and the
//     particle is constrained there: its normal acceleration is dropped, it
//     slides or rolls with its tangential velocity (no rolling resistance and
//     no continuous friction; a tangential component of gravity still acts)
//     until a collision gives it a normal velocity again (away: it leaves;
//     into the wall: an immediate wall impact).
//   * Contact slack: a pair that touches (or overlaps by round-off) but barely
//     approaches (normal approach below 1e-9 of the relative speed, e.g. after
//     an e = 0 impact) is not collided again at once; its next contact is when
//     the overlap has grown by kContactSlack = 1e-9 of s12 more. This keeps
//     zero-time event loops out.
//   * Obstacles: the TC rule applies to obstacle impacts too, and a particle
//     pushed onto an obstacle leaves it at least at v_rest (it rises
//     kRestHeight r): a grain lying on a slope is a sequence of bounces of
//     1e-9 r, far apart enough in time that they cannot pile up without end
//     (it adds at most m |alpha| kRestHeight r per bounce). There is no
//     resting constraint on obstacles.
// Not modelled: lasting multi-particle contacts. A pile resting under gravity
// becomes a sequence of tiny elastic TC bounces: it completes, but slowly (the
// built-in pile scene, 1000 spheres: ~10^7 events per simulated second once the
// bottom rows land, i.e. tens of seconds of wall time per simulated second);
// use a time-stepped integrator for resting beds (physics.md 7.3).
// Velocity-dependent forces (drag, lift, spin drag) are rejected: no free
// flight. Per-particle accelerations may differ (buoyancy with unequal
// densities): pairs then take the quartic branch.
//
// State: everything the next event depends on (local times, rest masks, TC
// clocks, counters, the cell lists and the heap itself) is one struct of flat
// arrays, EventDrivenState, that state() exposes and restore() puts back: a
// run resumed from a checkpoint processes exactly the events the uninterrupted
// run would have, in the same order (the queue is not predicted again).
//
// Speed (one core, Release, a loaded 2-core machine): elastic gases of
// 200-20000 particles run at 0.26-0.6 million impacts/s, 0.8-1.6 million
// events/s counting cell crossings; the gas of 10^4 at area fraction 0.1 at
// 3.3e5 impacts/s (docs/performance.md, event-driven stepping).
#pragma once

#include "boundary.hpp"
#include "collision.hpp"
#include "event_queue.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace pb {

struct EventDrivenStats {
    std::int64_t collisions = 0;      // pair impacts
    std::int64_t wall_hits = 0;       // wall impacts (including the ones that put a particle at rest)
    std::int64_t cell_crossings = 0;  // grid cells crossed (and periodic wraps)
    std::int64_t rests = 0;           // times a particle was put at rest on a wall
    std::int64_t elastic_tc = 0;      // pair collisions made elastic by the TC rule
    std::int64_t stale = 0;           // pending events replaced by a new prediction of their owner
    std::int64_t repredictions = 0;   // events whose partner had changed: the owner predicted again
    // Collisions plus wall hits plus crossings: the events that did work.
    std::int64_t events() const { return collisions + wall_hits + cell_crossings; }
};

// One processed impact, for tests and diagnostics (see set_event_log).
struct EventRecord {
    enum Kind : std::int8_t { Pair, Wall };
    Kind kind = Pair;
    bool rest = false;         // this wall impact put the particle at rest
    bool elastic_tc = false;   // this pair impact was made elastic by the TC rule
    double time = 0.0;         // s
    std::int32_t i = 0;        // particle
    std::int32_t other = 0;    // partner particle (Pair) or wall element (Wall, BoundaryModel::walls())
    double normal_speed = 0.0; // approach speed before the impact, m/s
};

// A predicted event in the queue.
struct EventDrivenEvent {
    enum Type : std::int8_t { Pair, Wall, Cross };
    double t;           // s
    std::int32_t i;     // owner
    std::int32_t j;     // Pair: partner; Wall: wall element; Cross: direction (0 -x, 1 +x, 2 -y, 3 +y)
    std::uint32_t seq;  // owner's prediction number
    std::uint32_t cj;   // Pair: partner's collision counter at prediction; Wall on an obstacle:
                        // the part touched (0 the face, 1 the end a, 2 the end b)
    Type type;
};

// The stepper's whole dynamic state: with the particles (State), the scene and
// the options it determines the rest of the run. Everything else the stepper
// holds is derived from the scene and the particles' constants (accelerations,
// grid dimensions, the boundary).
struct EventDrivenState {
    double now = 0.0;                         // s, time of the last processed event (or advance_to target)
    std::vector<double> t_local;              // (N) s, time the particle's arrays in State refer to
    std::vector<unsigned char> rest;          // (N) bit mask of the wall elements it rests on
    std::vector<double> last_collision;       // (N) s, time of its last impact (TC model)
    std::vector<std::uint32_t> count;         // (N) velocity changes
    std::vector<std::uint32_t> seq;           // (N) predictions
    std::vector<std::int32_t> cell;           // (N) grid cell
    std::vector<std::int32_t> next, prev;     // (N) neighbours in the cell's list (-1: none)
    std::vector<std::int32_t> head;           // (cells) first particle of each cell's list (-1: empty)
    // The queue: every particle's pending event, earliest first (ties: lower
    // owner first). Filled by EventDrivenStepper::state() for saving. Read
    // back, any list is accepted and only each owner's current prediction
    // (seq equal to the owner's) kept -- so the binary heaps of older versions,
    // stale entries included, resume as they would have run.
    std::vector<EventDrivenEvent> heap;
    EventDrivenStats stats;
};

class EventDrivenStepper {
public:
    static constexpr double kRestHeight = 1e-9;    // bounce height, fraction of the radius, below which a particle rests
    static constexpr double kContactSlack = 1e-9;  // fraction of s12, see the header comment
    static constexpr double kInfinity = std::numeric_limits<double>::infinity();

    struct Options {
        bool brute_force = false;  // one cell: every pair is predicted (for tests of the grid)
        double cells_per_particle = 1.0;  // grid density (cells of side >= the largest diameter regardless)
    };

    // Takes the particles as they are at state.time. Throws std::runtime_error
    // for forces without free flight (drag, lift, spin drag).
    EventDrivenStepper(const Scene& scene, State& state);
    EventDrivenStepper(const Scene& scene, State& state, Options options);

    // Processes every event up to t_target in time order, then brings every
    // particle to t_target exactly (s.time = t_target). s must be the state
    // given to the constructor, unchanged in between.
    void advance_to(State& s, double t_target);

    const EventDrivenStats& stats() const { return st_.stats; }
    std::int64_t collisions() const { return st_.stats.collisions; }
    std::int64_t wall_hits() const { return st_.stats.wall_hits; }
    // [measure] pressure: every impact's impulse is added here while set (nullptr: off).
    void set_impulse_tally(ImpulseTally* tally) { tally_ = tally; }
    // Every impact is appended here while set (nullptr: off).
    void set_event_log(std::vector<EventRecord>* log) { log_ = log; }
    // Wall elements (bit k: BoundaryModel::walls()[k]; for a walled box 0 left,
    // 1 right, 2 floor, 3 ceiling) particle i rests on.
    unsigned resting(std::size_t i) const { return st_.rest[i]; }
    int cells_x() const { return ncx_; }
    int cells_y() const { return ncy_; }

    // The dynamic state, to save; restore() puts a saved one back (same scene,
    // same particles as when it was saved). Throws std::runtime_error if its
    // arrays do not fit this stepper's particles and grid.
    const EventDrivenState& state() const;
    void restore(const EventDrivenState& saved);

private:
    using Event = EventDrivenEvent;

    void update(State& s, std::size_t i, double t);
    // every particle to st_.now, as update() does, and back into its range
    void synchronise(State& s);
    // keeps turning_ and turning_count_ up to date after particle i's spin or angle changed
    void note_turning(const State& s, std::size_t i);
    Vec2 position_at(const State& s, std::size_t j, double t) const;
    Vec2 velocity_at(const State& s, std::size_t j, double t) const;
    void predict(State& s, std::size_t i);
    double pair_time(const State& s, std::size_t i, std::size_t j, const Vec2& xi, const Vec2& vi) const;
    double wall_time(const State& s, std::size_t i, std::size_t wall) const;
    // Time from now to the first touch of obstacle element k, and which part
    // (kFace, kCornerA, kCornerB) it touches.
    double obstacle_time(const State& s, std::size_t i, std::size_t k, std::uint32_t& part) const;
    void process_obstacle(State& s, std::size_t i, std::size_t k, std::uint32_t part);
    double crossing_time(const State& s, std::size_t i, int& direction) const;
    void process_pair(State& s, std::size_t i, std::size_t j);
    void process_wall(State& s, std::size_t i, std::size_t wall);
    void process_crossing(State& s, std::size_t i, int direction);
    void after_velocity_change(State& s, std::size_t i);
    void set_acceleration(std::size_t i);
    int cell_index(int cx, int cy) const { return cy * ncx_ + cx; }
    void cell_insert(std::size_t i, int cell);
    void cell_remove(std::size_t i);
    // wall gap, its rate and the acceleration that drives it (physics.md 3.1 sides)
    void wall_gap(const State& s, std::size_t i, std::size_t wall, double& gap, double& rate, double& alpha) const;
    double wall_alpha(std::size_t i, std::size_t wall) const;

    // the part of an obstacle a Wall event touches (its cj)
    static constexpr std::uint32_t kFace = 0, kCornerA = 1, kCornerB = 2;

    // scene
    BoundaryModel boundary_;
    std::size_t box_sides_ = 0;  // wall elements 0 .. box_sides_-1 are box sides, the rest obstacle segments
    double width_ = 0.0, height_ = 0.0;
    bool report_pairs_ = false;
    double e_ = 1.0, f_ = 0.0, tc_ = 0.0;

    // per particle, derived from the scene (and st_.rest)
    std::size_t n_ = 0;
    std::vector<Vec2> base_accel_;         // acceleration in free flight
    std::vector<Vec2> accel_;              // the same with the components normal to rested walls removed
    // what synchronise() can skip reading: particles whose accel_ differs (in
    // its bits) from a0_; whether every radius is r0_; particles whose angle
    // can change in free flight (turning_[i] != 0)
    Vec2 a0_ = Vec2::Zero();
    std::ptrdiff_t accel_odd_ = 0;
    double r0_ = 0.0;
    bool uniform_radius_ = true;
    std::vector<unsigned char> turning_;
    std::ptrdiff_t turning_count_ = 0;

    // grid
    int ncx_ = 1, ncy_ = 1;
    double cw_ = 0.0, ch_ = 0.0;
    bool images_x_ = false, images_y_ = false;  // periodic axis with one cell: try the 3 images

    // mutable: state() writes the queue into st_.heap (the rest is always current)
    mutable EventDrivenState st_;
    std::vector<Event> pending_;     // (N) each particle's predicted event (t = infinity: none)
    EventQueue queue_;               // their times
    std::int64_t head_ = -1;         // the owner of the event being processed (-1: none)
    std::vector<EventRecord>* log_ = nullptr;
    ImpulseTally* tally_ = nullptr;
};

}  // namespace pb
