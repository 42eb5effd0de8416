// Time stepping: smooth forces, motion, then hard-sphere contacts resolved as
// impulses. The step is a function of the scene (parameters, constant during a
// step) and the state (arrays, changed by the step).
//
// Contacts in a time-stepped hard-sphere code (physics.md 7.3). After the
// particles move, every overlapping pair and wall is a contact. Velocities:
// sequential binary collisions (Gauss-Seidel) over the contacts, each applied
// only while the contact approaches, repeated until none approaches or the
// pass limit is reached -- so a pair never sticks or vibrates. Impacts slower
// than the rest velocity (a few |g| dt) are perfectly inelastic, and under
// gravity a last pass from the floor up (propagate_support) removes what
// approach the passes left, so a column comes to rest within the step. Positions: the overlap beyond a tiny allowance is
// removed by moving the pair apart along n (mass-weighted), and wall
// penetration by moving the particle back to contact; velocities are not
// touched, so no kinetic energy is injected. The allowance keeps a resting
// contact detected from one step to the next.
#pragma once

#include "boundary.hpp"
#include "collision.hpp"
#include "energy_budget.hpp"
#include "event_driven.hpp"
#include "forces.hpp"
#include "open_boundaries.hpp"
#include "pair_search.hpp"
#include "scene.hpp"
#include "state.hpp"
#include "thread_policy.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace pb {

struct Counters {
    std::int64_t collisions = 0;      // pair impacts (approach speed at least the rest velocity)
    std::int64_t wall_hits = 0;       // wall impacts, likewise
    double max_overlap = 0.0;         // largest overlap of the run, relative to the smaller radius
    double interval_max_overlap = 0.0;  // the same since reset_interval()
    std::int64_t fast_steps = 0;      // steps in which a particle moved more than the smallest radius
    // The work each wall element did on the particles, W = sum J . (V_w + s_w t_w)
    // over its impacts and contact impulses (physics.md 10.2), J, indexed like
    // BoundaryModel::walls(); zero for walls at rest. (Not in checkpoints of
    // format 2: a resumed run counts from zero.)
    std::vector<double> wall_work;
    // [measure] pressure: the impulses since reset_interval() (an output
    // interval), and the time that interval began (physics.md 11.2)
    ImpulseTally interval_impulses;
    double interval_start = 0.0;
    double total_wall_work() const {
        double sum = 0.0;
        for (double w : wall_work) sum += w;
        return sum;
    }
};

// A particle touching a wall element of the boundary (BoundaryModel::walls()).
struct WallContact {
    std::int32_t i = 0;              // particle
    std::int32_t wall = 0;           // index of the wall element
    Vec2 normal = Vec2::Zero();      // unit, from the particle towards the wall
    double overlap = 0.0;            // m (> 0)
};

class Simulation {
public:
    // The initial state from the scene (throws SceneError if it cannot be built).
    explicit Simulation(const Scene& scene);
    Simulation(const Scene& scene, State state);

    // Advances by integrator.dt (integrator.substeps steps of dt/substeps).
    void step();
    // One step of dt/substeps.
    void substep();

    const Scene& scene() const { return scene_; }
    // New parameters for the same particles (the window's sliders): takes
    // effect from the next step.
    void set_scene(const Scene& scene);

    // The particles, as stored: angles may refer to state().angle_time (read
    // them with angle_at). A pure getter.
    const State& state() const { return state_; }
    // For edits of the state (particles added, moved, removed); brings the
    // angles up to date first. Call state_changed() afterwards.
    State& edit_state();
    void state_changed();
    // Brings the stored angles up to the current time (angle_time = time):
    // one pass over the particles while nothing changes spins, nothing
    // otherwise. The run loop calls it after every step (its outputs are
    // pinned bit for bit with angles advanced step by step); the bench and the
    // window leave the angles lazy.
    void advance_angles();

    // Everything a step depends on beyond the scene, for checkpoints: the
    // particles, the counters, the report-original model's memory of the pairs
    // in contact (sorted id keys), the event-driven stepper's state (with
    // integrator.method = "event-driven") and the inlets' generator state.
    // restore() puts all of it back; a run continues bit for bit.
    const Counters& counters() const { return counters_; }
    const std::vector<std::uint64_t>& report_contacts() const { return previous_pairs_; }
    const EventDrivenState* event_driven_state() const { return event_driven_ ? &event_driven_->state() : nullptr; }
    // The event-driven stepper itself (nullptr when time-stepped), e.g. for its event log.
    EventDrivenStepper* event_driven_stepper() { return event_driven_.get(); }
    // The state of the inlets' random generator (core/rng.hpp: the mt19937_64
    // words, then the Box-Muller spare's flag and bits); empty without inlets.
    std::vector<std::uint64_t> inlet_rng() const { return open_.rng_words(); }
    // Open sides, outlets and inlets: their counts and queue (open_boundaries.hpp).
    const OpenBoundaries& open_boundaries() const { return open_; }
    // Throws std::runtime_error if the event-driven state does not fit the
    // particles (or is missing for an event-driven scene), or the open-boundary
    // state the scene's inlets.
    void restore(State state, const Counters& counters, std::vector<std::uint64_t> report_contacts,
                 const std::optional<EventDrivenState>& event_driven = std::nullopt,
                 std::vector<std::uint64_t> inlet_rng = {},
                 const std::optional<OpenBoundaryState>& open_boundaries = std::nullopt);
    void reset_interval() {
        counters_.interval_max_overlap = 0.0;
        counters_.interval_impulses.clear();
        counters_.interval_start = state_.time;
    }
    const ForceModel& forces() const { return forces_; }
    const std::vector<PairContact>& pair_contacts() const { return pairs_; }
    const std::vector<WallContact>& wall_contacts() const { return walls_; }
    const BoundaryModel& boundary() const { return boundary_; }

    void set_pair_search(PairSearch method) { pair_search_ = method; }
    // Threads for the particle loops (default 1); the result is the same bit
    // for bit with any number. kAutoThreads: chosen step by step from what
    // is free, between one and all cores (thread_policy.hpp).
    void set_threads(int threads);
    // The threads asked for (all cores under kAutoThreads).
    int threads() const { return auto_threads_ ? policy_.max_threads() : threads_; }
    // The threads the last step used.
    int threads_in_use() const { return threads_; }
    PairSearch last_pair_search() const { return finder_.last_method(); }
    // Dense beds colour their contacts (kColourMinContacts); off: always in
    // contact order (for comparison in tests; the result differs, not its physics).
    // min_contacts: the fewest contacts that are coloured (tests lower it to
    // colour a small bed).
    void set_colouring(bool on, std::size_t min_contacts = kColourMinContacts) {
        colouring_ = on;
        colour_min_contacts_ = min_contacts;
    }
    bool colours_active() const { return colours_active_; }
    // Neighbour lists built so far (a diagnostic of the bench).
    std::int64_t list_builds() const { return finder_.list_builds(); }

    // Bytes held for the particles and the work arrays of a step (capacities).
    std::size_t memory_bytes() const;

    // Potential energy of gravity, J.
    double potential_energy() const { return forces_.potential_energy(state_); }
    // [measure] energy_budget (physics.md 11.3): the terms since the run (or
    // the last edit of the state or scene) started; nullptr when off.
    const EnergyBudget* energy_budget() const { return budget_.get(); }
    // The same to continue it from a checkpoint's sums (restore_checkpoint).
    EnergyBudget* energy_budget() { return budget_.get(); }

private:
    void rebuild();
    void use_threads(int threads);
    void reorder_by_cell();
    void drift(double h);
    void wrap_periodic();
    void find_contacts();
    void resolve_velocities();
    // One Gauss-Seidel pass over the contacts; with kMaterials each contact
    // takes e and f from the tables of the particles' groups (scenes with
    // [[group]]), else collision.* and the wall's. True if any impulse changed.
    template <bool kMaterials, bool kMeasure>
    bool velocity_pass(double rest_velocity, double velocity_tolerance, std::size_t n_pairs, std::size_t n_walls);
    // The same passes over the contacts of a dense bed, colour by colour
    // (colour_contacts), each colour's contacts on all threads: up to `passes`
    // while any changed an impulse; true if the last one did.
    template <bool kMaterials, bool kMeasure>
    bool coloured_velocity_passes(double rest_velocity, double velocity_tolerance, std::size_t n_pairs, int passes);
    // One collision of pair contact k / wall contact k (the body of both passes);
    // true if it changed a velocity by more than the tolerance.
    template <bool kMaterials>
    bool collide_pair_contact(std::size_t k, double rest_velocity, double velocity_tolerance, double& push,
                              double& tangential);
    // [measure]: pair contact k's impulse into the virial (and the cells' stress)
    void tally_pair(std::size_t k, double push, double tangential);
    template <bool kMaterials>
    bool collide_wall_contact(std::size_t k, double rest_velocity, double velocity_tolerance, double& push,
                              double& work);
    // Greedy colouring of the contacts (pairs, then walls, in order): the
    // first colour neither particle has yet. Sets colours_active_.
    void colour_contacts(std::size_t n_pairs, std::size_t n_walls);
    // A step with this many contacts colours them (colour_contacts).
    bool colouring_applies(std::size_t contacts) const {
        return colouring_ && contacts >= colour_min_contacts_ && !boundary_.lees_edwards();
    }
    bool overlap_pass_pair(std::size_t k, bool obstacles);
    void build_materials();
    void propagate_support();
    // support_order_ for this step's contacts and heights (propagate_support's
    // order), and which of each pair is the lower
    void order_support();
    bool support_ordered_ = false;  // order_support ran this step, beside the colouring
    bool support_pending_ = false;  // this step, resolve_velocities left the support pass to remove_overlaps
    std::vector<char> support_i_lower_;  // (support_order_) the pair's i is the lower particle
    void resolve_report_original_pairs();
    void remove_overlaps();
    void clamp_to_walls(std::size_t i) {
        // Crowe walls: back to contact. The report's rule let centres sit within r
        // of the wall; it still never leaves the box. (Inline: twice per pair and
        // overlap pass.)
        boundary_.clamp_to_walls(state_.position[i], boundary_.report_walls() ? 0.0 : state_.radius[i]);
    }
    void keep_off_obstacles(std::size_t i);
    void add_wall_work(std::int32_t wall, const Vec2& normal, const ContactAccumulator& collision,
                       const Vec2& wall_velocity);
    Vec2 step_start(std::size_t i) const;

    Scene scene_;
    State state_;
    ForceModel forces_;
    BoundaryModel boundary_;
    PairFinder finder_;
    PairSearch pair_search_ = PairSearch::Auto;
    std::vector<PairContact> pairs_;
    std::vector<WallContact> walls_;
    PerWorker<WallContact> worker_walls_;  // wall contacts found by each worker
    bool walls_found_in_drift_ = false;  // worker_walls_ filled by this step's drift (walls standing still)
    int threads_ = 1;
    bool auto_threads_ = false;
    ThreadPolicy policy_;
    std::vector<char> pair_impact_, wall_impact_;  // (contacts) got an impact this step
    // Dense beds (at least kColourMinContacts contacts): the contacts in
    // colours that share no particle, so that each colour's collisions are
    // independent and run on all threads -- with any number of threads the
    // same result (the order within a colour does not matter). The colouring
    // is the pass order (colour by colour), fixed by the contacts alone.
    static constexpr std::size_t kColourMinContacts = 4096;
    bool colouring_ = true;
    std::size_t colour_min_contacts_ = kColourMinContacts;
    bool colours_active_ = false;
    std::vector<std::int32_t> colour_order_;   // contact ids (pairs 0.., then walls n_pairs..) by colour
    std::vector<std::int32_t> colour_start_;   // (colours + 1) offsets into colour_order_
    std::vector<std::int32_t> pair_colour_start_;  // the same for the pair contacts alone (overlap removal)
    std::vector<std::int32_t> pair_colour_order_;
    std::vector<std::uint64_t> colour_mask_;   // (N) scratch: the colours a particle has
    std::vector<std::int8_t> colour_scratch_;  // (contacts) scratch: each contact's colour
    // (contacts) the impulses of a coloured pass, tallied afterwards in contact order
    std::vector<double> contact_pair_push_, contact_pair_tangential_, contact_push_, contact_work_;
    // This step's contacts as keys (pairs (i, j), then walls (i, element)),
    // and a count that changes whenever they change (or the particles are
    // rebuilt or reordered): what is derived from the contact list alone --
    // the colouring, the support pass's order -- is kept while it stands.
    std::vector<std::uint64_t> contact_keys_;
    std::size_t contact_key_pairs_ = 0;
    std::uint64_t contact_set_ = 0;
    void note_contact_set();
    bool colours_valid_ = false;  // colour_order_ etc. are those of contact set coloured_set_
    std::uint64_t coloured_set_ = 0;
    std::size_t coloured_pairs_ = 0, coloured_walls_ = 0;
    // (height, pair) of propagate_support, last in the order of contact set support_set_
    std::vector<std::pair<double, std::int32_t>> support_order_, support_scratch_;
    std::vector<std::uint32_t> support_counts_;  // scratch of the radix sort
    std::uint64_t support_set_ = 0;
    std::vector<std::uint64_t> previous_pairs_;  // report-original: pairs in contact last step (id keys)
    // with obstacles: the centres at the start of the step, for the swept
    // contact test (BoundaryModel::segment_contact), and the particles the
    // overlap removal moved
    std::vector<Vec2> step_start_;
    std::vector<char> moved_;
    Counters counters_;
    OpenBoundaries open_;  // particles leaving and entering at step ends
    // integrator.method = "event-driven": the stepper (created by rebuild())
    std::unique_ptr<EventDrivenStepper> event_driven_;
    // [measure] energy_budget: the hooks around the stages of a step run only
    // when it is on (it survives rebuild(); set_scene, state_changed and
    // restore start it again)
    std::unique_ptr<EnergyBudget> budget_;
    double* shear_work_ = nullptr;  // the budget's tally of the Lees-Edwards images' work, or null
    void kick_with_budget(double h, double t, bool midpoint);
    void start_budget();

    // derived from scene and state by rebuild()
    // Particles are re-sorted by grid cell every so often, so that neighbours
    // in space are neighbours in memory (above this many particles).
    static constexpr std::size_t kReorderMinParticles = 4096;
    static constexpr std::int64_t kReorderInterval = 1000;  // steps
    std::vector<std::int32_t> order_;  // scratch of reorder_by_cell

    bool rotation_active_ = false;  // omega can change (friction, spin drag, report walls)
    // scenes with [[group]]: e and f per pair of populations (G x G) and per
    // population and wall element (G x walls), physics.md 11.1
    bool materials_ = false;
    bool measure_impulses_ = false;  // [measure] pressure: tally the impulses (counters_.interval_impulses)
    int populations_ = 1;
    std::vector<Material> pair_materials_, wall_materials_;
    double min_radius_ = 0.0;
};

}  // namespace pb
