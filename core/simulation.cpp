#include "simulation.hpp"

#include "collision.hpp"
#include "init.hpp"
#include "parallel.hpp"
#include "sorting.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>
#include <stdexcept>

namespace pb {

Simulation::Simulation(const Scene& scene) : Simulation(scene, make_initial_state(scene)) {}

Simulation::Simulation(const Scene& scene, State state) : scene_(scene), state_(std::move(state)) {
    if (!(state_.angle_time <= state_.time)) state_.angle_time = state_.time;
    rebuild();
}

void Simulation::set_threads(int threads) {
    auto_threads_ = threads == kAutoThreads;
    policy_ = ThreadPolicy(auto_threads_ ? hardware_threads() : 1);
    use_threads(auto_threads_ ? policy_.threads() : threads);
}

void Simulation::use_threads(int threads) {
    threads_ = std::max(1, threads);
    forces_.set_threads(threads_);
    finder_.set_threads(threads_);
}

void Simulation::set_scene(const Scene& scene) {
    // the new scene may change spins: the lazy angles are brought up to date under the old one
    advance_angles();
    scene_ = scene;
    rebuild();
    start_budget();
}

State& Simulation::edit_state() {
    advance_angles();
    return state_;
}

void Simulation::state_changed() {
    state_.angle_time = state_.time;
    previous_pairs_.clear();
    rebuild();
    start_budget();
}

void Simulation::restore(State state, const Counters& counters, std::vector<std::uint64_t> report_contacts,
                         const std::optional<EventDrivenState>& event_driven, std::vector<std::uint64_t> inlet_rng,
                         const std::optional<OpenBoundaryState>& open_boundaries) {
    state_ = std::move(state);
    for (std::int32_t g : state_.group)
        if (g < 0 || g >= scene_.population_count())
            throw std::runtime_error("restore: a particle's group is not one of the scene's populations");
    rebuild();
    counters_ = counters;
    counters_.wall_work.resize(boundary_.wall_count(), 0.0);
    // a checkpoint is taken where an output interval begins
    counters_.interval_impulses.wall.assign(boundary_.wall_count(), 0.0);
    counters_.interval_impulses.virial = 0.0;
    if (scene_.measure.has_fields())
        counters_.interval_impulses.configure_cells(int(scene_.measure.fields.x()), int(scene_.measure.fields.y()),
                                                    scene_.box.width, scene_.box.height);
    counters_.interval_start = state_.time;
    previous_pairs_ = std::move(report_contacts);
    if (open_boundaries) open_.restore(*open_boundaries, inlet_rng);
    else if (open_.active() || !inlet_rng.empty())
        throw std::runtime_error("restore: a scene with open sides, outlets or inlets needs their state");
    if (event_driven_) {
        // the queue as it was, not predicted again: resumes bit for bit
        if (!event_driven)
            throw std::runtime_error("restore: an event-driven scene needs the event-driven stepper's state");
        event_driven_->restore(*event_driven);
    }
    start_budget();
}

void Simulation::rebuild() {
    forces_.build(scene_, state_);
    ++contact_set_;  // (the colouring and the support order are built again)
    contact_keys_.clear();
    boundary_.build(scene_, state_.time);
    counters_.wall_work.resize(boundary_.wall_count(), 0.0);
    if (!boundary_.has_obstacles()) step_start_.clear();
    finder_.invalidate();
    open_.configure(scene_);
    if (open_.active() && scene_.integrator.method == Integrator::EventDriven)
        throw SceneError(scene_.source + ": open sides, outlets and inlets need a time-stepped integrator, not event-driven");
    const auto& c = scene_.collision;
    const bool report_walls = boundary_.report_walls();
    const bool crowe_pairs = c.model == CollisionModel::Crowe;
    bool wall_friction = false;
    for (const WallElement& w : boundary_.walls()) wall_friction |= w.friction > 0.0;
    state_.group.resize(state_.size(), 0);  // a state assembled in code may have none
    build_materials();
    measure_impulses_ = scene_.measure.pressure || scene_.measure.has_fields();
    counters_.interval_impulses.wall.resize(boundary_.wall_count(), 0.0);
    {  // [measure] fields: the cells' virial (kept across the rebuilds of open boundaries)
        const int nx = int(scene_.measure.fields.x()), ny = int(scene_.measure.fields.y());
        ImpulseTally& tally = counters_.interval_impulses;
        if (tally.nx != nx || tally.ny != ny) tally.configure_cells(nx, ny, scene_.box.width, scene_.box.height);
    }
    bool pair_friction = c.friction > 0.0;
    for (const Material& m : pair_materials_) pair_friction |= m.friction > 0.0;
    for (const Material& m : wall_materials_) wall_friction |= m.friction > 0.0;
    rotation_active_ = (crowe_pairs && pair_friction) || forces_.changes_spin() || report_walls ||
                       (!report_walls && wall_friction);
    // lazy angles only while spins are constant and the time-stepped loop runs
    // (the event-driven stepper turns each particle's angle itself)
    if (rotation_active_ || scene_.integrator.method == Integrator::EventDriven) advance_angles();
    min_radius_ = state_.size() ? *std::min_element(state_.radius.begin(), state_.radius.end()) : 0.0;
    event_driven_.reset();
    if (scene_.integrator.method == Integrator::EventDriven) {
        event_driven_ = std::make_unique<EventDrivenStepper>(scene_, state_);
        if (measure_impulses_) event_driven_->set_impulse_tally(&counters_.interval_impulses);
    }
    if (!scene_.measure.energy_budget) budget_.reset();
    else if (!budget_) {
        budget_ = std::make_unique<EnergyBudget>();
        budget_->start(state_, forces_);
    }
    shear_work_ = budget_ && boundary_.lees_edwards() ? budget_->shear_work() : nullptr;
}

void Simulation::start_budget() {
    if (budget_) budget_->start(state_, forces_);
}

void Simulation::kick_with_budget(double h, double t, bool midpoint) {
    if (budget_) budget_->before_kick(state_);
    if (midpoint) forces_.kick_midpoint(state_, h, t);
    else forces_.kick(state_, h, t);
    if (budget_) budget_->after_kick(state_, forces_, t, h, scene_.has_fluid());
}

void Simulation::build_materials() {
    materials_ = scene_.has_groups();
    pair_materials_.clear();
    wall_materials_.clear();
    if (!materials_) return;
    populations_ = scene_.population_count();
    const int G = populations_;
    pair_materials_.resize(std::size_t(G) * G);
    for (int a = 0; a < G; ++a)
        for (int b = 0; b < G; ++b) pair_materials_[std::size_t(a) * G + b] = scene_.pair_material(a, b);
    // A wall that gives its own e or f keeps it; otherwise a group's own
    // value is its value with the walls too; otherwise collision.wall_*.
    const auto& elements = boundary_.walls();
    const std::size_t W = elements.size();
    wall_materials_.resize(std::size_t(G) * W);
    for (int g = 0; g < G; ++g) {
        const GroupParams* group = g > 0 ? &scene_.groups[g - 1] : nullptr;
        for (std::size_t k = 0; k < W; ++k) {
            const WallElement& w = elements[k];
            const bool side = w.kind == WallElement::Kind::BoxSide;
            const std::optional<double>& own_e = side ? scene_.box.side(int(w.side)).restitution
                                                      : scene_.walls[w.obstacle].restitution;
            const std::optional<double>& own_f = side ? scene_.box.side(int(w.side)).friction
                                                      : scene_.walls[w.obstacle].friction;
            Material m{w.restitution, w.friction};
            if (!own_e && group && group->restitution) m.restitution = *group->restitution;
            if (!own_f && group && group->friction) m.friction = *group->friction;
            wall_materials_[std::size_t(g) * W + k] = m;
        }
    }
}

void Simulation::advance_angles() {
    // Without anything that changes spins, angle(t) = angle(t0) + omega (t - t0):
    // no per-step rotation work. (While spins change, drift keeps the angles
    // current and angle_time = time.)
    if (state_.angle_time == state_.time) return;
    for (std::size_t i = 0; i < state_.size(); ++i) state_.angle[i] = angle_at(state_, i);
    state_.angle_time = state_.time;
}

namespace {
template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}
}  // namespace

std::size_t Simulation::memory_bytes() const {
    const State& s = state_;
    return bytes_of(s.position) + bytes_of(s.velocity) + bytes_of(s.angle) + bytes_of(s.omega) +
           bytes_of(s.radius) + bytes_of(s.mass) + bytes_of(s.inv_mass) + bytes_of(s.inertia) +
           bytes_of(s.inv_inertia) + bytes_of(s.id) + bytes_of(s.group) + forces_.memory_bytes() + finder_.memory_bytes() +
           bytes_of(pairs_) + bytes_of(walls_) + bytes_of(pair_impact_) + bytes_of(wall_impact_) +
           bytes_of(support_order_) + bytes_of(support_scratch_) + bytes_of(support_counts_) +
           bytes_of(previous_pairs_) + bytes_of(order_);
}

void Simulation::step() {
    if (event_driven_) {
        // exact free flight and collisions up to the end of the step (event_driven.hpp);
        // it keeps the angles itself
        const std::int64_t collisions = event_driven_->collisions(), wall_hits = event_driven_->wall_hits();
        // (free flight is exact: the energy changes only at impacts and rests)
        if (budget_) budget_->before_exchange(state_, forces_);
        event_driven_->advance_to(state_, state_.time + scene_.integrator.dt);
        if (budget_) budget_->after_exchange(state_, forces_, true);
        counters_.collisions += event_driven_->collisions() - collisions;
        counters_.wall_hits += event_driven_->wall_hits() - wall_hits;
        state_.angle_time = state_.time;
        ++state_.steps;
        return;
    }
    // (below kParallelMin particles every loop runs on one thread anyway)
    if (!auto_threads_ || state_.size() < kParallelMin) {
        for (int k = 0; k < scene_.integrator.substeps; ++k) substep();
        return;
    }
    if (policy_.threads() != threads_) use_threads(policy_.threads());
    const auto start = std::chrono::steady_clock::now();
    const std::int64_t builds = finder_.list_builds();
    for (int k = 0; k < scene_.integrator.substeps; ++k) substep();
    policy_.step_done(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                      finder_.list_builds() != builds);
}

void Simulation::substep() {
    const double h = scene_.step_dt();
    if (state_.size() >= kReorderMinParticles && state_.steps % kReorderInterval == 0) reorder_by_cell();
    if (boundary_.has_obstacles()) step_start_ = state_.position;  // for the swept obstacle test
    if (open_.active()) open_.begin_step(state_);
    if (budget_) budget_->begin_motion(state_);
    switch (scene_.integrator.method) {
        // a flowing fluid is taken where the particles are and at the time they are
        // there: after a drift, at t + h (the time moves with the drift)
        case Integrator::Euler:  // forward Euler: move with the old velocity, then kick
            drift(h);
            kick_with_budget(h, state_.time + h, false);
            break;
        case Integrator::VelocityVerlet:  // kick, drift, kick
            kick_with_budget(0.5 * h, state_.time, true);
            drift(h);
            kick_with_budget(0.5 * h, state_.time + h, true);
            break;
        case Integrator::SymplecticEuler:
        case Integrator::EventDriven:  // step() hands whole steps to the event-driven stepper
        default:
            kick_with_budget(h, state_.time, false);
            drift(h);
            break;
    }
    if (budget_ && forces_.has_spin_drag()) budget_->before_kick(state_);
    forces_.spin_decay(state_, h);
    if (budget_ && forces_.has_spin_drag()) budget_->after_kick(state_, forces_, state_.time, 0.0, true);
    boundary_.move_to(state_.time + h);  // moving walls and sheared images (nothing without)
    // (with the budget and Lees-Edwards images, a wrap's velocity jumps are the images' work)
    const bool budget_wraps = shear_work_ != nullptr;
    if (budget_wraps) budget_->before_wrap(state_);
    wrap_periodic();
    if (budget_wraps) budget_->after_wrap(state_);
    find_contacts();
    if (budget_) budget_->before_contacts(state_, counters_.total_wall_work());
    if (scene_.collision.model == CollisionModel::ReportOriginal) resolve_report_original_pairs();
    resolve_velocities();
    if (budget_) budget_->after_contacts(state_, counters_.total_wall_work());
    if (budget_wraps) budget_->before_wrap(state_);
    remove_overlaps();
    if (budget_wraps) budget_->after_wrap(state_);
    if (budget_) budget_->end_motion(state_, forces_, boundary_);
    state_.time += h;
    if (rotation_active_) state_.angle_time = state_.time;  // drift turned the angles
    ++state_.steps;
    // particles leave and enter between steps; what was derived from them is rebuilt
    if (open_.active()) {
        if (budget_) budget_->before_exchange(state_, forces_);
        if (open_.end_step(state_, boundary_)) rebuild();
        if (budget_) budget_->after_exchange(state_, forces_);
    }
}

void Simulation::reorder_by_cell() {
    // A counting sort by row-major cell of side 2 r_max; stable, so the order
    // (and so the result) depends only on the state.
    auto& s = state_;
    const std::size_t n = s.size();
    const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
    const GridDimensions dims = grid_dimensions(scene_.box.width, scene_.box.height, 2.0 * r_max, n);
    const long ncx = dims.nx, ncy = dims.ny;
    std::vector<std::int32_t> key(n);
    std::vector<std::int32_t> start(ncx * ncy + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const long cx = cell_index(s.position[i].x() / scene_.box.width * ncx, ncx);
        const long cy = cell_index(s.position[i].y() / scene_.box.height * ncy, ncy);
        key[i] = static_cast<std::int32_t>(cy * ncx + cx);
        ++start[key[i] + 1];
    }
    for (long c = 0; c < ncx * ncy; ++c) start[c + 1] += start[c];
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[start[key[i]]++] = static_cast<std::int32_t>(i);
    auto permute = [&](auto& a) {
        auto copy = a;
        for (std::size_t k = 0; k < n; ++k) a[k] = copy[order_[k]];
    };
    permute(s.position); permute(s.velocity); permute(s.angle); permute(s.omega);
    permute(s.radius); permute(s.mass); permute(s.inv_mass); permute(s.inertia);
    permute(s.inv_inertia); permute(s.id);
    if (s.group.size() == n) permute(s.group);
    forces_.build(scene_, state_);
    finder_.invalidate();
    ++contact_set_;
    contact_keys_.clear();
}

void Simulation::drift(double h) {
    auto& s = state_;
    const std::size_t n = s.size();
    std::vector<double> worker_max(std::max(1, threads_), 0.0);
    // In a walled box whose walls stand still (no images, no obstacles, no
    // vibrating sides) nothing moves a particle between the drift and the
    // contact search: the drift's sweep also does the neighbour list's
    // displacement check and finds the wall contacts, one pass over the
    // particles instead of three (the same figures, so the same results).
    const bool fused = pair_search_ != PairSearch::BruteForce && pair_search_ != PairSearch::Grid &&
                       !boundary_.periodic() && !boundary_.lees_edwards() && !boundary_.moving() &&
                       !boundary_.has_obstacles() && !boundary_.report_walls();
    const Vec2* origin = fused ? finder_.list_origin(n, scene_.box) : nullptr;
    std::vector<double> worker_moved(origin ? worker_max.size() : 0, 0.0);
    const Vec2 shift = origin ? finder_.list_shift() : Vec2::Zero();
    walls_found_in_drift_ = fused && boundary_.wall_count() > 0;
    if (walls_found_in_drift_) worker_walls_.resize(worker_max.size());
    auto sweep = [&](auto rotate, auto check, auto walls) {
        parallel_ranges(n, threads_, [&](std::size_t begin, std::size_t end, int w) {
            double max_speed2 = 0.0, moved2 = 0.0;
            auto* found = walls.value ? &worker_walls_[w] : nullptr;
            if constexpr (walls.value) found->clear();
            for (std::size_t i = begin; i < end; ++i) {
                Vec2& x = s.position[i];
                x += s.velocity[i] * h;
                max_speed2 = std::max(max_speed2, s.velocity[i].squaredNorm());
                if constexpr (rotate.value) s.angle[i] += s.omega[i] * h;
                if constexpr (check.value) {
                    // (the shift only where there is one: this sweep is most of a gas's step)
                    const Vec2 moved = check.value == 2 ? Vec2(x - origin[i] - shift) : Vec2(x - origin[i]);
                    moved2 = std::max(moved2, moved.squaredNorm());
                }
                if constexpr (walls.value)
                    boundary_.for_each_penetration(x, s.radius[i], [&](std::size_t k, double gap) {
                        found->push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(k),
                                          boundary_.normal(k, x), -gap});
                    });
            }
            worker_max[w] = max_speed2;
            if constexpr (check.value) worker_moved[w] = moved2;
        });
    };
    using T = std::true_type;
    using F = std::false_type;
    // the list's check: none, against the built positions, or against them and the list's shift
    using None = std::integral_constant<int, 0>;
    using Checked = std::integral_constant<int, 1>;
    using Shifted = std::integral_constant<int, 2>;
    // (origin and walls_found_in_drift_ are only set for the fused sweep)
    auto with_check = [&](auto rotate, auto check) {
        walls_found_in_drift_ ? sweep(rotate, check, T{}) : sweep(rotate, check, F{});
    };
    auto with_rotation = [&](auto rotate) {
        if (!origin) with_check(rotate, None{});
        else if (shift == Vec2::Zero()) with_check(rotate, Checked{});
        else with_check(rotate, Shifted{});
    };
    rotation_active_ ? with_rotation(T{}) : with_rotation(F{});
    if (origin) finder_.provide_displacement(*std::max_element(worker_moved.begin(), worker_moved.end()));
    const double max_speed2 = *std::max_element(worker_max.begin(), worker_max.end());
    // a particle that moves more than the smallest radius in one step can pass
    // through another unseen (tunnelling): count such steps
    if (max_speed2 * h * h > min_radius_ * min_radius_) ++counters_.fast_steps;
}

void Simulation::wrap_periodic() {
    if (!boundary_.periodic()) return;
    auto& s = state_;
    for (std::size_t i = 0; i < s.size(); ++i) boundary_.wrap(s.position[i], s.velocity[i]);
}

void Simulation::find_contacts() {
    auto& s = state_;
    finder_.find(s, scene_.box, pairs_, pair_search_, boundary_.shear_offset());
    double worst = 0.0;
    for (const auto& c : pairs_)
        worst = std::max(worst, c.overlap / std::min(s.radius[c.i], s.radius[c.j]));
    if (boundary_.wall_count() > 0) {
        // each worker finds the wall contacts of its range; joined in range order
        // (found by the drift's sweep already in a box whose walls stand still)
        const bool obstacles = boundary_.has_obstacles();
        if (!walls_found_in_drift_) {
          worker_walls_.resize(std::max(1, threads_));
          parallel_ranges(s.size(), threads_, [&](std::size_t begin, std::size_t end, int w) {
            auto& found = worker_walls_[w];
            found.clear();
            for (std::size_t i = begin; i < end; ++i) {
                const double r = s.radius[i];
                const Vec2& x = s.position[i];
                boundary_.for_each_penetration(x, r, [&](std::size_t k, double gap) {
                    found.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(k),
                                     boundary_.normal(k, x), -gap});
                });
                if (obstacles)
                    boundary_.for_each_obstacle_contact(step_start(i), x, r, [&](std::size_t k, const WallGap& c) {
                        found.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(k), c.normal, -c.gap});
                    });
            }
          });
        }
        worker_walls_.copy_into(walls_, threads_);
        // (a swept obstacle contact of a centre that crossed a segment counts
        // as deep as it went)
        for (const auto& w : walls_) worst = std::max(worst, w.overlap / s.radius[w.i]);
    } else {
        walls_.clear();
    }
    walls_found_in_drift_ = false;
    counters_.max_overlap = std::max(counters_.max_overlap, worst);
    counters_.interval_max_overlap = std::max(counters_.interval_max_overlap, worst);
    note_contact_set();
}

void Simulation::note_contact_set() {
    // The contacts as keys, pairs (i, j) then walls (i, element): compared
    // with last step's from the front, rewritten from the first difference.
    const std::size_t total = pairs_.size() + walls_.size();
    auto key_of = [&](std::size_t k) {
        return k < pairs_.size()
                   ? (std::uint64_t(std::uint32_t(pairs_[k].i)) << 32) | std::uint32_t(pairs_[k].j)
                   : (std::uint64_t(std::uint32_t(walls_[k - pairs_.size()].i)) << 32) |
                         std::uint32_t(walls_[k - pairs_.size()].wall);
    };
    std::size_t k = 0;
    if (contact_key_pairs_ == pairs_.size() && contact_keys_.size() == total)
        while (k < total && contact_keys_[k] == key_of(k)) ++k;
    if (k == total && contact_key_pairs_ == pairs_.size() && contact_keys_.size() == total) return;
    contact_keys_.resize(total);
    for (; k < total; ++k) contact_keys_[k] = key_of(k);
    contact_key_pairs_ = pairs_.size();
    ++contact_set_;
}


namespace {
// No work recorded (a wall at rest, or a contact that saw no approach).
constexpr double kNoWork = std::numeric_limits<double>::quiet_NaN();
// The work of a wall's impulse on the particle, J . V_w with J = J_n n + J_t t0,
// J_n = -push (physics.md 10.2); kNoWork if the contact saw no approach.
inline double wall_work_of(const Vec2& normal, const ContactAccumulator& collision, const Vec2& wall_velocity) {
    if (std::isnan(collision.target)) return kNoWork;
    const Vec2 impulse = normal * -collision.push + tangent_of(normal) * collision.tangential;
    return impulse.dot(wall_velocity);
}

// Calls resolve() with particle j's velocity that of its image nearest to i:
// with Lees-Edwards images the rows above and below move at +-shear_velocity,
// so a contact across the sheared edge sees that velocity (physics.md 10.4).
// Nothing changes without them.
// With the energy budget, shear_work adds the images' work, -shift m_j Δv_jx
// (physics.md 11.3).
template <class Resolve>
inline void with_image_velocity(State& s, const BoundaryModel& boundary, int i, int j, double* shear_work,
                                Resolve&& resolve) {
    const double shift = boundary.lees_edwards() ? sheared_image_velocity(s.position[j].y() - s.position[i].y(),
                                                                          boundary.height(), boundary.shear_velocity())
                                                 : 0.0;
    if (shift == 0.0) return resolve();
    s.velocity[j].x() += shift;
    const double before = s.velocity[j].x();
    resolve();
    if (shear_work) *shear_work -= shift * s.mass[j] * (s.velocity[j].x() - before);
    s.velocity[j].x() -= shift;
}
}  // namespace

void Simulation::resolve_velocities() {
    auto& s = state_;
    const auto& c = scene_.collision;
    const double rest_velocity = scene_.resolved_rest_velocity();
    const bool crowe_pairs = c.model == CollisionModel::Crowe;
    const bool report_walls = boundary_.report_walls();
    const auto& elements = boundary_.walls();

    if (report_walls) {
        // the seed's rule acts once per step on every particle within r of a wall
        for (auto& w : walls_) {
            if (w.normal.dot(s.velocity[w.i]) > 0.0) ++counters_.wall_hits;
            collide_wall_report(s.velocity[w.i], s.omega[w.i], w.normal, elements[w.wall].restitution);
        }
    }
    const std::size_t n_pairs = crowe_pairs ? pairs_.size() : 0;
    const std::size_t n_walls = report_walls ? 0 : walls_.size();
    pair_impact_.assign(n_pairs, 0);
    wall_impact_.assign(n_walls, 0);

    // Gauss-Seidel passes of binary collisions: whenever a contact is found
    // approaching, it gets a fresh Crowe collision (e for an impact at least
    // the rest velocity, 0 below), and nothing else -- no impulse is ever
    // carried over or taken back. Each collision can only lose energy, so the
    // passes together can only lose energy, and a chain hit at one end hands
    // the blow on as a sequence of binary collisions would (Newton's cradle).
    // Passes stop when nothing approaches (to 1e-9 of the rest velocity).
    const double velocity_tolerance = 1e-9 * std::max(rest_velocity, 1e-9);
    // The support pass's order (positions and contacts alone) is found on a
    // second thread while the first colours the contacts: both are serial.
    const bool support_follows = rest_velocity > 0.0 && scene_.forces.gravity != Vec2::Zero();
    support_ordered_ = support_follows && threads_ > 1 && colouring_applies(n_pairs + n_walls);
    if (support_ordered_)
        side_by_side(threads_, [&] { colour_contacts(n_pairs, n_walls); }, [&] { order_support(); });
    else
        colour_contacts(n_pairs, n_walls);
    const int passes = std::max(1, c.iterations);
    auto run = [&](auto materials, auto measure) {
        if (colours_active_)
            return coloured_velocity_passes<materials.value, measure.value>(rest_velocity, velocity_tolerance, n_pairs,
                                                                            passes);
        bool changed = true;
        for (int pass = 0; pass < passes && changed; ++pass)
            changed = velocity_pass<materials.value, measure.value>(rest_velocity, velocity_tolerance, n_pairs, n_walls);
        return changed;
    };
    const bool changed = measure_impulses_ ? (materials_ ? run(std::true_type{}, std::true_type{})
                                                         : run(std::false_type{}, std::true_type{}))
                                           : (materials_ ? run(std::true_type{}, std::false_type{})
                                                         : run(std::false_type{}, std::false_type{}));
    // (the support pass orders contacts along gravity: none without it)
    // Ordered beside the colouring, a dense bed's support pass (velocities)
    // runs beside the first overlap pass (positions): neither reads what the
    // other writes. Not with the energy budget or a measurement, which look
    // at the velocities or positions in between.
    const bool support_now = support_follows && changed;
    support_pending_ = support_now && support_ordered_ && colours_active_ && crowe_pairs &&
                       c.position_iterations > 0 && !budget_ && !measure_impulses_;
    if (support_now && !support_pending_) propagate_support();

    for (char impact : pair_impact_) counters_.collisions += impact;
    for (char impact : wall_impact_) counters_.wall_hits += impact;
}

// (flatten: the contact solve and its helpers inlined into the body of the
// passes, the hottest code of a dense bed; inlining changes no arithmetic)
template <bool kMaterials>
__attribute__((flatten)) bool Simulation::collide_pair_contact(std::size_t k, double rest_velocity, double velocity_tolerance,
                                      double& push, double& tangential) {
    auto& s = state_;
    const auto& c = scene_.collision;
    const auto& p = pairs_[k];
    const int i = p.i, j = p.j;
    double e = c.restitution, f = c.friction;
    if constexpr (kMaterials) {
        const Material& m = pair_materials_[std::size_t(s.group[i]) * populations_ + s.group[j]];
        e = m.restitution;
        f = m.friction;
    }
    ContactAccumulator collision;
    double d = 0.0;
    with_image_velocity(s, boundary_, i, j, shear_work_, [&] {
        d = solve_contact(s.velocity[i], s.omega[i], &s.velocity[j], &s.omega[j], p.normal, s.radius[i], s.radius[j],
                          s.inv_mass[i], s.inv_mass[j], s.inv_inertia[i], s.inv_inertia[j], e, f, rest_velocity,
                          collision);
    });
    push = collision.push;
    tangential = collision.tangential;
    pair_impact_[k] |= collision.impact;
    return d * std::max(s.inv_mass[i], s.inv_mass[j]) > velocity_tolerance;
}

template <bool kMaterials>
__attribute__((flatten)) bool Simulation::collide_wall_contact(std::size_t k, double rest_velocity, double velocity_tolerance, double& push,
                                      double& work) {
    auto& s = state_;
    const auto& w = walls_[k];
    const auto& elements = boundary_.walls();
    ContactAccumulator collision;
    const WallElement& element = elements[w.wall];
    double e = element.restitution, f = element.friction;
    if constexpr (kMaterials) {
        const Material& m = wall_materials_[std::size_t(s.group[w.i]) * elements.size() + w.wall];
        e = m.restitution;
        f = m.friction;
    }
    const double d = solve_contact(s.velocity[w.i], s.omega[w.i], nullptr, nullptr, w.normal, s.radius[w.i], 0.0,
                                   s.inv_mass[w.i], 0.0, s.inv_inertia[w.i], 0.0, e, f, rest_velocity, collision,
                                   element.point_velocity);
    work = element.moving ? wall_work_of(w.normal, collision, element.point_velocity) : kNoWork;
    push = collision.push;
    wall_impact_[k] |= collision.impact;
    return d * s.inv_mass[w.i] > velocity_tolerance;
}

void Simulation::tally_pair(std::size_t k, double push, double tangential) {
    // r_ij . J_j = |r_ij| push: the centres are r_i + r_j - overlap apart along n
    const auto& p = pairs_[k];
    counters_.interval_impulses.add_pair(state_.position[p.i], p.normal,
                                         state_.radius[p.i] + state_.radius[p.j] - p.overlap, push, tangential);
}

template <bool kMaterials, bool kMeasure>
bool Simulation::velocity_pass(double rest_velocity, double velocity_tolerance, std::size_t n_pairs,
                               std::size_t n_walls) {
    bool changed = false;
    for (std::size_t k = 0; k < n_pairs; ++k) {
        double push = 0.0, tangential = 0.0;
        changed |= collide_pair_contact<kMaterials>(k, rest_velocity, velocity_tolerance, push, tangential);
        if constexpr (kMeasure) tally_pair(k, push, tangential);
    }
    for (std::size_t k = 0; k < n_walls; ++k) {
        double push = 0.0, work = kNoWork;
        changed |= collide_wall_contact<kMaterials>(k, rest_velocity, velocity_tolerance, push, work);
        if (!std::isnan(work)) counters_.wall_work[walls_[k].wall] += work;
        if constexpr (kMeasure) counters_.interval_impulses.wall[walls_[k].wall] += push;
    }
    return changed;
}

template <bool kMaterials, bool kMeasure>
bool Simulation::coloured_velocity_passes(double rest_velocity, double velocity_tolerance, std::size_t n_pairs,
                                          int passes) {
    const std::size_t n_walls = walls_.size();
    std::vector<char> worker_changed(std::max(1, threads_), 0);
    if constexpr (kMeasure) {  // (the pairs' impulses are kept for the tallies only)
        contact_pair_push_.resize(n_pairs);
        contact_pair_tangential_.resize(n_pairs);
    }
    contact_push_.resize(n_walls);
    contact_work_.resize(n_walls);
    bool changed = false;  // by the last pass
    parallel_passes(
        colour_start_, threads_, passes,
        [&](std::size_t begin, std::size_t end, int w) {
            bool any = false;
            for (std::size_t q = begin; q < end; ++q) {
                const auto k = std::size_t(colour_order_[q]);
                if (k < n_pairs) {
                    double push, tangential;
                    any |= collide_pair_contact<kMaterials>(k, rest_velocity, velocity_tolerance,
                                                            kMeasure ? contact_pair_push_[k] : push,
                                                            kMeasure ? contact_pair_tangential_[k] : tangential);
                }
                else
                    any |= collide_wall_contact<kMaterials>(k - n_pairs, rest_velocity, velocity_tolerance,
                                                            contact_push_[k - n_pairs], contact_work_[k - n_pairs]);
            }
            worker_changed[w] |= any;
        },
        [&](int) {
            // the tallies in contact order, as the serial pass adds them
            if constexpr (kMeasure)
                for (std::size_t k = 0; k < n_pairs; ++k)
                    tally_pair(k, contact_pair_push_[k], contact_pair_tangential_[k]);
            for (std::size_t k = 0; k < n_walls; ++k) {
                if (!std::isnan(contact_work_[k])) counters_.wall_work[walls_[k].wall] += contact_work_[k];
                if constexpr (kMeasure) counters_.interval_impulses.wall[walls_[k].wall] += contact_push_[k];
            }
            changed = std::find(worker_changed.begin(), worker_changed.end(), 1) != worker_changed.end();
            std::fill(worker_changed.begin(), worker_changed.end(), 0);
            return changed;
        });
    return changed;
}

void Simulation::colour_contacts(std::size_t n_pairs, std::size_t n_walls) {
    colours_active_ = false;
    const std::size_t contacts = n_pairs + n_walls;
    if (!colouring_applies(contacts)) return;
    // The colouring is a function of the contact list alone: while the list is
    // the one last coloured (a bed at rest keeps its contacts for many steps),
    // last colouring is this one.
    if (colours_valid_ && coloured_set_ == contact_set_ && coloured_pairs_ == n_pairs && coloured_walls_ == n_walls) {
        colours_active_ = true;
        return;
    }
    colours_valid_ = false;
    auto& s = state_;
    colour_mask_.assign(s.size(), 0);
    std::vector<std::int8_t>& colour = colour_scratch_;
    colour.resize(contacts);
    constexpr int kColours = 64;
    std::int32_t count[kColours + 1] = {};
    std::int32_t pair_count[kColours + 1] = {};
    for (std::size_t k = 0; k < contacts; ++k) {
        const int i = k < n_pairs ? pairs_[k].i : walls_[k - n_pairs].i;
        const int j = k < n_pairs ? pairs_[k].j : i;
        const std::uint64_t used = colour_mask_[i] | colour_mask_[j];
        if (~used == 0) return;  // a particle in 64 contacts: this step runs in contact order
        const int c = __builtin_ctzll(~used);
        colour_mask_[i] |= std::uint64_t(1) << c;
        colour_mask_[j] |= std::uint64_t(1) << c;
        colour[k] = std::int8_t(c);
        ++count[c + 1];
        if (k < n_pairs) ++pair_count[c + 1];
    }
    int colours = 0;
    for (int c = 0; c < kColours; ++c)
        if (count[c + 1] > 0) colours = c + 1;
    colour_start_.assign(colours + 1, 0);
    pair_colour_start_.assign(colours + 1, 0);
    for (int c = 0; c < colours; ++c) {
        colour_start_[c + 1] = colour_start_[c] + count[c + 1];
        pair_colour_start_[c + 1] = pair_colour_start_[c] + pair_count[c + 1];
    }
    // stable counting sort by colour: within a colour, contact order
    colour_order_.resize(contacts);
    pair_colour_order_.resize(n_pairs);
    std::vector<std::int32_t> fill(colour_start_.begin(), colour_start_.end() - 1);
    std::vector<std::int32_t> pair_fill(pair_colour_start_.begin(), pair_colour_start_.end() - 1);
    for (std::size_t k = 0; k < contacts; ++k) {
        colour_order_[fill[colour[k]]++] = std::int32_t(k);
        if (k < n_pairs) pair_colour_order_[pair_fill[colour[k]]++] = std::int32_t(k);
    }
    colours_active_ = true;
    colours_valid_ = true;
    coloured_set_ = contact_set_;
    coloured_pairs_ = n_pairs;
    coloured_walls_ = n_walls;
}

void Simulation::order_support() {
    auto& s = state_;
    const Vec2 up = -scene_.forces.gravity.normalized();
    // The pairs by (height of the lower particle, pair): a strict order, so
    // any sort gives the same sequence. While the contacts are those of last
    // step, last step's sequence with this step's heights is nearly sorted (a
    // bed's heights change little a step) and an insertion sort finishes it,
    // unless that moves entries far (a flowing silo); otherwise the heights
    // are sorted afresh (sorting.hpp: a radix sort).
    auto height_of = [&](std::size_t k) {
        const auto& p = pairs_[k];
        return std::min(up.dot(s.position[p.i]), up.dot(s.position[p.j]));
    };
    const std::size_t n_pairs = pairs_.size();
    bool ordered = false;
    if (support_set_ == contact_set_ && support_order_.size() == n_pairs) {
        for (auto& entry : support_order_) entry.first = height_of(std::size_t(entry.second));
        ordered = insertion_sort_within(support_order_.data(), support_order_.data() + n_pairs,
                                        std::less<KeyedIndex>(), n_pairs);
    }
    if (!ordered) {
        support_order_.resize(n_pairs);
        for (std::size_t k = 0; k < n_pairs; ++k) support_order_[k] = {height_of(k), static_cast<std::int32_t>(k)};
        sort_by_key(support_order_, support_scratch_, support_counts_);
    }
    support_set_ = contact_set_;
    // which of each pair is the lower (the pass itself then reads no position)
    support_i_lower_.resize(n_pairs);
    for (std::size_t q = 0; q < n_pairs; ++q) {
        const auto& p = pairs_[support_order_[q].second];
        support_i_lower_[q] = up.dot(s.position[p.i]) <= up.dot(s.position[p.j]);
    }
}

void Simulation::propagate_support() {
    // Shock propagation (Guendelman, Bridson & Fedkiw 2003): Gauss-Seidel
    // passes carry the weight of a column down to the floor only slowly, and
    // the approach they leave would keep a bed jittering. One last pass, from
    // the floor up, treats the lower particle of each contact as immovable and
    // removes what approach is left (inelastically): nothing in a stack then
    // approaches, and kinetic energy can only go down.
    auto& s = state_;
    // walls are immovable: the approach relative to the wall's surface goes
    // (a vibrating floor carries its bed)
    const auto& elements = boundary_.walls();
    for (std::size_t k = 0; k < walls_.size(); ++k) {
        const auto& w = walls_[k];
        const WallElement& element = elements[w.wall];
        ContactAccumulator acc;
        solve_contact(s.velocity[w.i], s.omega[w.i], nullptr, nullptr, w.normal, s.radius[w.i], 0.0,
                      s.inv_mass[w.i], 0.0, s.inv_inertia[w.i], 0.0, 0.0, 0.0, 0.0, acc, element.point_velocity);
        if (element.moving) add_wall_work(w.wall, w.normal, acc, element.point_velocity);
        if (measure_impulses_) counters_.interval_impulses.wall[w.wall] += acc.push;
    }
    if (!support_ordered_) order_support();
    for (std::size_t q = 0; q < support_order_.size(); ++q) {
        const auto& p = pairs_[support_order_[q].second];
        const bool i_lower = support_i_lower_[q];
        const int i = p.i, j = p.j;
        // Holding the lower particle fixed only removes energy while it does not
        // itself move towards the upper one (then the upper one is merely
        // stopped relative to it); otherwise the pair is resolved two-body,
        // inelastically. The tangential part is left to the passes above.
        const int lower = i_lower ? i : j;
        const Vec2 lower_to_upper = i_lower ? p.normal : Vec2(-p.normal);
        const bool fixed_lower = lower_to_upper.dot(s.velocity[lower]) <= 0.0;
        const double inv_m_i = fixed_lower && i_lower ? 0.0 : s.inv_mass[i];
        const double inv_m_j = fixed_lower && !i_lower ? 0.0 : s.inv_mass[j];
        ContactAccumulator acc;
        solve_contact(s.velocity[i], s.omega[i], &s.velocity[j], &s.omega[j], p.normal, s.radius[i], s.radius[j],
                      inv_m_i, inv_m_j, s.inv_inertia[i], s.inv_inertia[j], 0.0, 0.0, 0.0, acc);
        // (with the lower one held, the impulse on the pair is not equal and
        // opposite: its virial counts the push on the upper particle)
        if (measure_impulses_)
            counters_.interval_impulses.add_pair(s.position[i], p.normal, s.radius[i] + s.radius[j] - p.overlap,
                                                 acc.push, acc.tangential);
    }
}

void Simulation::resolve_report_original_pairs() {
    // The seed's collision matrix: a pair is resolved once when it first
    // overlaps, then ignored until it separates (physics.md 2.7).
    auto& s = state_;
    std::vector<std::uint64_t> current;
    current.reserve(pairs_.size());
    for (const auto& p : pairs_) {
        const auto a = static_cast<std::uint32_t>(std::min(s.id[p.i], s.id[p.j]));
        const auto b = static_cast<std::uint32_t>(std::max(s.id[p.i], s.id[p.j]));
        const std::uint64_t key = (std::uint64_t(a) << 32) | b;
        current.push_back(key);
        if (std::binary_search(previous_pairs_.begin(), previous_pairs_.end(), key)) continue;
        collide_pair_report_original(s.velocity[p.i], s.velocity[p.j], p.normal);
        ++counters_.collisions;
    }
    std::sort(current.begin(), current.end());
    previous_pairs_.swap(current);
}

void Simulation::remove_overlaps() {
    auto& s = state_;
    const auto& c = scene_.collision;
    // the report's exchange never separated overlapping pairs
    const bool obstacles = boundary_.has_obstacles();
    if (obstacles) moved_.assign(s.size(), 0);
    if (c.model == CollisionModel::Crowe) {
        if (colours_active_) {
            // a dense bed: colour by colour, as the velocity passes
            std::vector<char> worker_moved(std::max(1, threads_), 0);
            auto pass = [&](std::size_t begin, std::size_t end, int w) {
                bool any = false;
                for (std::size_t q = begin; q < end; ++q)
                    any |= overlap_pass_pair(std::size_t(pair_colour_order_[q]), obstacles);
                worker_moved[w] |= any;
            };
            auto any_moved = [&](int) {
                const bool moved = std::find(worker_moved.begin(), worker_moved.end(), 1) != worker_moved.end();
                std::fill(worker_moved.begin(), worker_moved.end(), 0);
                return moved;
            };
            int passes = c.position_iterations;
            if (support_pending_) {
                // the first pass on one worker (its colours one after the
                // other are one range), the support pass on the other
                bool moved = false;
                side_by_side(threads_, [&] { propagate_support(); }, [&] {
                    pass(0, std::size_t(pair_colour_start_.back()), 0);
                    moved = any_moved(0);
                });
                passes = moved ? passes - 1 : 0;
            }
            if (passes > 0) parallel_passes(pair_colour_start_, threads_, passes, pass, any_moved);
        } else {
            for (int pass = 0; pass < c.position_iterations; ++pass) {
                bool moved = false;
                for (std::size_t k = 0; k < pairs_.size(); ++k) moved |= overlap_pass_pair(k, obstacles);
                if (!moved) break;
            }
        }
    }
    // only particles that touched a wall, or were just moved (clamped above), can be outside
    for (const auto& w : walls_) clamp_to_walls(w.i);
    if (obstacles) {
        for (const auto& w : walls_) moved_[w.i] = 1;
        for (std::size_t i = 0; i < s.size(); ++i)
            if (moved_[i]) keep_off_obstacles(i);
    }
    wrap_periodic();
}

__attribute__((flatten)) bool Simulation::overlap_pass_pair(std::size_t k, bool obstacles) {
    // the overlap beyond the allowance goes, the pair moved apart along n
    // (mass-weighted) and each kept inside the walls
    auto& s = state_;
    const auto& c = scene_.collision;
    const auto& p = pairs_[k];
    const int i = p.i, j = p.j;
    const Vec2 d = boundary_.min_image(s.position[j] - s.position[i]);
    const double allowed = c.allowed_overlap * std::min(s.radius[i], s.radius[j]);
    // Most pairs of a bed are within the allowance after the first pass: a
    // squared distance clearly beyond it (by a relative 1e-9, far above the
    // rounding of the test below) skips the square root; the rest are decided
    // exactly as always.
    const double reach = s.radius[i] + s.radius[j] - allowed;
    if (reach > 0.0 && d.squaredNorm() > reach * reach * (1.0 + 1e-9)) return false;
    Vec2 n;
    const double dist = normal_of(d, n);
    const double excess = s.radius[i] + s.radius[j] - dist - allowed;
    if (excess <= 0.0) return false;
    const double wi = s.inv_mass[i], wj = s.inv_mass[j];
    const double share = excess / (wi + wj);
    s.position[i] -= n * (share * wi);
    s.position[j] += n * (share * wj);
    clamp_to_walls(i);
    clamp_to_walls(j);
    if (obstacles) moved_[i] = moved_[j] = 1;
    return true;
}

Vec2 Simulation::step_start(std::size_t i) const {
    // the start of the step, as the nearest image of the centre now
    const Vec2& x = state_.position[i];
    return boundary_.periodic() ? Vec2(x - boundary_.min_image(x - step_start_[i])) : step_start_[i];
}

void Simulation::keep_off_obstacles(std::size_t i) {
    // Positions only, like the box sides' clamp: a centre in an obstacle goes
    // back to contact along the contact's normal (to the side it came from if
    // it crossed). Two segments of a concave corner may push in turn: a few
    // passes; a centre still beyond a segment after them goes back to where the
    // step started (outside every segment), so none ever passes through.
    Vec2& x = state_.position[i];
    const double r = state_.radius[i];
    const Vec2 start = step_start(i);
    for (int pass = 0; pass < 4; ++pass) {
        bool pushed = false;
        boundary_.for_each_obstacle_contact(start, x, r, [&](std::size_t, const WallGap& c) {
            x -= c.normal * -c.gap;
            pushed = true;
        });
        clamp_to_walls(i);
        if (!pushed) return;
    }
    const auto& elements = boundary_.walls();
    bool crossed = false;
    Vec2 back = start;
    boundary_.for_each_obstacle_contact(start, x, r, [&](std::size_t k, const WallGap& c) {
        if (c.gap < -(r + elements[k].thickness)) {
            crossed = true;
            back = start + elements[k].step_shift;
        }
    });
    if (crossed) x = back;
}

void Simulation::add_wall_work(std::int32_t wall, const Vec2& normal, const ContactAccumulator& collision,
                               const Vec2& wall_velocity) {
    const double work = wall_work_of(normal, collision, wall_velocity);
    if (!std::isnan(work)) counters_.wall_work[wall] += work;
}


}  // namespace pb
