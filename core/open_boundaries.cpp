#include "open_boundaries.hpp"

#include "init.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pb {

namespace {

// The inlets' stream is not the initial state's: a fixed offset of the seed.
constexpr std::uint64_t kInletSeedOffset = 0x9E3779B97F4A7C15ull;
// Placement draws per particle and step: a full inlet costs this much each
// step it stays full, and the particle simply tries again at the next step.
constexpr long kInletPlacementTries = 200;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Does the path p0 -> p1 cross the segment a -> b (from one side of its line
// to the other, at a point of the segment)?
bool crosses(const Vec2& p0, const Vec2& p1, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double s0 = cross(ab, p0 - a), s1 = cross(ab, p1 - a);
    if ((s0 > 0.0) == (s1 > 0.0)) return false;  // the same side (on the line counts as the negative side)
    const double u = s0 / (s0 - s1);               // where along p0 -> p1 the line is met
    const Vec2 hit = p0 + (p1 - p0) * u;
    const double along = (hit - a).dot(ab);
    return along >= 0.0 && along <= ab.squaredNorm();
}

}  // namespace

bool OpenBoundaries::in_scene(const Scene& scene) {
    const BoxParams& b = scene.box;
    const bool open_side = b.left.kind == SideKind::Open || b.right.kind == SideKind::Open ||
                           b.floor.kind == SideKind::Open || b.ceiling.kind == SideKind::Open;
    return open_side || !scene.outlets.empty() || !scene.inlets.empty();
}

void OpenBoundaries::configure(const Scene& scene) {
    scene_ = scene;
    active_ = in_scene(scene);
    const BoxParams& b = scene.box;
    open_side_[0] = b.left.kind == SideKind::Open;
    open_side_[1] = b.right.kind == SideKind::Open;
    open_side_[2] = b.floor.kind == SideKind::Open;
    open_side_[3] = b.ceiling.kind == SideKind::Open;
    reinsert_.assign(scene.outlets.size(), -1);
    for (std::size_t k = 0; k < scene.outlets.size(); ++k) {
        const std::string& name = scene.outlets[k].reinsert;
        if (name.empty()) continue;
        for (std::size_t j = 0; j < scene.inlets.size(); ++j)
            if (scene.inlets[j].name == name) reinsert_[k] = static_cast<std::int32_t>(j);
        if (reinsert_[k] < 0)
            throw SceneError(scene.source + ": outlet " + std::to_string(k + 1) + ": reinsert = \"" + name +
                             "\" names no [[inlet]]; accepted: the name of an inlet, or \"\"");
    }
    state_.made.resize(scene.inlets.size(), 0);
    if (scene.inlets.empty()) {
        generator_.reset();
    } else {
        const Rng rng = generator_ ? generator_->rng() : Rng(scene.particles.seed + kInletSeedOffset);
        generator_.emplace(scene, rng);
    }
}

bool OpenBoundaries::beyond_open_side(const Vec2& x) const {
    return (open_side_[0] && x.x() < 0.0) || (open_side_[1] && x.x() > scene_.box.width) ||
           (open_side_[2] && x.y() < 0.0) || (open_side_[3] && x.y() > scene_.box.height);
}

void OpenBoundaries::begin_step(const State& s) {
    if (!scene_.outlets.empty()) start_ = s.position;
}

bool OpenBoundaries::leaves(const State& s, std::size_t i, std::int32_t& reinsert_at) const {
    reinsert_at = -1;
    const Vec2& x = s.position[i];
    if (beyond_open_side(x)) return true;
    if (start_.size() != s.size()) return false;  // no step started from these particles
    // the path through the nearest periodic image: a wrap is no jump across the box
    const BoxParams& b = scene_.box;
    const Vec2 from = start_[i];
    const Vec2 to = from + minimum_image(Vec2(x - from), b.width, b.height, b.periodic_x(), b.periodic_y());
    for (std::size_t k = 0; k < scene_.outlets.size(); ++k)
        if (crosses(from, to, scene_.outlets[k].a, scene_.outlets[k].b)) {
            reinsert_at = reinsert_[k];
            return true;
        }
    return false;
}

void OpenBoundaries::remove_leaving(State& s, bool& changed) {
    // a stable compaction: the particles that stay keep their order
    std::size_t kept = 0;
    s.group.resize(s.size(), 0);
    for (std::size_t i = 0; i < s.size(); ++i) {
        std::int32_t reinsert_at = -1;
        if (leaves(s, i, reinsert_at)) {
            ++state_.discharged;
            state_.discharged_mass += s.mass[i];
            if (!state_.first_outflow) state_.first_outflow = s.time;
            if (reinsert_at >= 0)
                state_.queue.push_back({s.id[i], reinsert_at, s.radius[i], s.mass[i], s.inertia[i], s.group[i]});
            continue;
        }
        if (kept != i) {
            s.position[kept] = s.position[i];
            s.velocity[kept] = s.velocity[i];
            s.angle[kept] = s.angle[i];
            s.omega[kept] = s.omega[i];
            s.radius[kept] = s.radius[i];
            s.mass[kept] = s.mass[i];
            s.inv_mass[kept] = s.inv_mass[i];
            s.inertia[kept] = s.inertia[i];
            s.inv_inertia[kept] = s.inv_inertia[i];
            s.id[kept] = s.id[i];
            s.group[kept] = s.group[i];
        }
        ++kept;
    }
    if (kept == s.size()) return;
    auto shrink = [&](auto& a) { a.resize(kept); };
    shrink(s.position); shrink(s.velocity); shrink(s.angle); shrink(s.omega); shrink(s.radius);
    shrink(s.mass); shrink(s.inv_mass); shrink(s.inertia); shrink(s.inv_inertia); shrink(s.id);
    shrink(s.group);
    changed = true;
}

void OpenBoundaries::insert_entering(State& s, bool& changed) {
    const auto& inlets = scene_.inlets;
    // how many new particles each inlet owes by now (the rate integrated exactly)
    std::vector<std::int64_t> owed(inlets.size(), 0);
    bool any = !state_.queue.empty();
    for (std::size_t k = 0; k < inlets.size(); ++k) {
        const InletParams& in = inlets[k];
        if (in.rate <= 0.0 || s.time < in.t_start) continue;
        const double made = in.rate * (std::min(s.time, in.t_stop) - in.t_start);
        // a relative 1e-9 absorbs the round-off of the accumulated time; an
        // absurd rate is capped (no inlet owes more than 2^53 particles) so the
        // count stays an integer
        const double made_whole = std::floor(made + 1e-9 * std::max(1.0, made));
        std::int64_t due = static_cast<std::int64_t>(std::min(made_whole, 9007199254740992.0));
        if (in.count > 0) due = std::min<std::int64_t>(due, in.count);
        owed[k] = std::max<std::int64_t>(0, due - state_.made[k]);
        any |= owed[k] > 0;
    }
    if (!any) return;

    // what is there: every particle present, and each new one as it is placed
    const ParticleParams& pp = scene_.particles;
    double r_max = std::max({pp.radius, pp.radius_max, pp.largest_radius()});
    for (const GroupParams& g : scene_.groups) r_max = std::max(r_max, g.particles.largest_radius());
    for (double r : s.radius) r_max = std::max(r_max, r);
    for (const auto& q : state_.queue) r_max = std::max(r_max, q.radius);
    Occupancy occupied(scene_.box, r_max, s.size() + 16);
    // Only the particles that can touch a place drawn in an inlet: within two
    // of the largest radii of its region (a walled box; through periodic
    // images every particle). The same answers as with all of them, for a
    // fraction of the work: in a silo the inlet is a strip above the bed.
    const BoxParams& box = scene_.box;
    if (box.periodic_x() || box.periodic_y()) {
        occupied.add_all(s);
    } else {
        const double reach = 2.0 * r_max * (1.0 + 1e-3);
        auto near_an_inlet = [&](const Vec2& x) {
            for (const InletParams& in : inlets)
                if (x.x() > in.region_lo.x() - reach && x.x() < in.region_hi.x() + reach &&
                    x.y() > in.region_lo.y() - reach && x.y() < in.region_hi.y() + reach)
                    return true;
            return false;
        };
        for (std::size_t i = 0; i < s.size(); ++i)
            if (near_an_inlet(s.position[i])) occupied.add(s.position[i], s.radius[i]);
    }
    occupied.avoid_obstacles(scene_, s.time);  // where the obstacles are now (they may move)
    const double kappa = scene_.inertia_factor();
    std::vector<char> full(inlets.size(), 0);  // an inlet that found no room waits for the next step

    // the queue first, in the order the particles left
    std::vector<QueuedParticle> waiting;
    for (const QueuedParticle& q : state_.queue) {
        const InletParams& in = inlets[q.inlet];
        std::optional<Vec2> x;
        if (!full[q.inlet])
            x = generator_->place_in_region({in.region_lo, in.region_hi}, q.radius, occupied, kInletPlacementTries);
        if (!x) {
            full[q.inlet] = 1;
            waiting.push_back(q);
            continue;
        }
        s.add(*x, in.velocity, q.radius, q.mass, kappa, 0.0, 0.0, q.group);
        s.id.back() = q.id;  // the same particle again: its id, and its inertia exactly
        s.inertia.back() = q.inertia;
        s.inv_inertia.back() = 1.0 / q.inertia;
        --s.next_id;  // add() took a fresh id that was not used
        ++state_.inserted;
        changed = true;
    }
    state_.queue.swap(waiting);

    for (std::size_t k = 0; k < inlets.size(); ++k) {
        const InletParams& in = inlets[k];
        // validation makes the group name one of the scene's populations
        const int g = std::max(0, scene_.find_population(in.group));
        const ParticleParams& population = scene_.population(g);
        for (std::int64_t n = 0; n < owed[k] && !full[k]; ++n) {
            const double r = generator_->draw_radius(population);
            const std::optional<Vec2> x =
                generator_->place_in_region({in.region_lo, in.region_hi}, r, occupied, kInletPlacementTries);
            if (!x) break;
            s.add(*x, in.velocity, r, particle_mass(scene_, r, population.density), kappa, 0.0, 0.0, g);
            ++state_.made[k];
            ++state_.inserted;
            changed = true;
        }
    }
}

bool OpenBoundaries::end_step(State& s, const BoundaryModel& /*boundary*/) {
    if (!active_) return false;
    bool changed = false;
    remove_leaving(s, changed);
    if (generator_) insert_entering(s, changed);
    start_.clear();
    return changed;
}

std::vector<std::uint64_t> OpenBoundaries::rng_words() const {
    std::vector<std::uint64_t> words;
    if (!generator_) return words;
    std::istringstream in(generator_->rng().save_state());
    std::uint64_t w = 0;
    while (in >> w) words.push_back(w);
    return words;
}

void OpenBoundaries::restore(const OpenBoundaryState& state, const std::vector<std::uint64_t>& rng_words) {
    if (state.made.size() != scene_.inlets.size())
        throw std::runtime_error("the open-boundary state is for " + std::to_string(state.made.size()) +
                                 " inlets, the scene has " + std::to_string(scene_.inlets.size()));
    for (const auto& q : state.queue)
        if (q.inlet < 0 || std::size_t(q.inlet) >= scene_.inlets.size() || !(q.radius > 0.0) || !(q.mass > 0.0) ||
            !(q.inertia > 0.0))
            throw std::runtime_error("a queued particle does not fit the scene's inlets");
    if (generator_) {
        std::ostringstream text;
        for (std::size_t k = 0; k < rng_words.size(); ++k) text << (k ? " " : "") << rng_words[k];
        try {
            generator_->rng().restore_state(text.str());
        } catch (const std::invalid_argument&) {
            throw std::runtime_error("the inlets' random-number state is malformed");
        }
    }
    state_ = state;
    start_.clear();
}

}  // namespace pb
