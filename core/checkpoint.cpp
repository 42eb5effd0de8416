#include "checkpoint.hpp"

#include "format.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace pb {

namespace {

constexpr const char* kMagic = "particlebox-checkpoint 2";
constexpr const char* kMagicPrefix = "particlebox-checkpoint ";

std::string hex(double v) { return hex_double(v); }
// A long double exactly (the energy budget's sums): hexadecimal, %La.
std::string hex_long(long double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%La", v);
    return buffer;
}

// Reads whitespace-separated fields line by line; any error names the line.
class Reader {
public:
    Reader(const std::string& text, const std::string& source) : in_(text), source_(source) {}

    void line(const char* expected_key) {
        std::string l;
        if (!next(l)) fail(std::string("ends early, before '") + expected_key + "'");
        fields_.clear();
        fields_.str(l);
        fields_.clear();
        std::string key;
        fields_ >> key;
        if (key != expected_key) fail("expected '" + std::string(expected_key) + "', got '" + key + "'");
    }
    // Reads the line if its key is `key`; otherwise leaves it for the next line().
    bool line_if(const char* key) {
        std::string l;
        if (!next(l)) return false;
        std::istringstream probe(l);
        std::string first;
        probe >> first;
        pending_ = l;
        has_pending_ = true;
        --line_no_;
        if (first != key) return false;
        line(key);
        return true;
    }
    long double long_real() {
        std::string f;
        if (!(fields_ >> f)) fail("a number is missing");
        char* end = nullptr;
        const long double v = std::strtold(f.c_str(), &end);
        if (end == f.c_str() || *end) fail("'" + f + "' is not a number");
        if (!std::isfinite(v)) fail("has a budget term that is not finite");
        return v;
    }
    double real() {
        std::string f;
        if (!(fields_ >> f)) fail("a number is missing");
        char* end = nullptr;
        const double v = std::strtod(f.c_str(), &end);
        if (end == f.c_str() || *end) fail("'" + f + "' is not a number");
        return v;
    }
    std::int64_t integer() {
        std::string f;
        if (!(fields_ >> f)) fail("an integer is missing");
        char* end = nullptr;
        const long long v = std::strtoll(f.c_str(), &end, 10);
        if (end == f.c_str() || *end) fail("'" + f + "' is not an integer");
        return v;
    }
    std::uint64_t unsigned_integer() {
        std::string f;
        if (!(fields_ >> f)) fail("an integer is missing");
        char* end = nullptr;
        const unsigned long long v = std::strtoull(f.c_str(), &end, 10);
        if (end == f.c_str() || *end) fail("'" + f + "' is not an integer");
        return v;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw SceneError(source_ + ":" + std::to_string(line_no_) + ": checkpoint " + what);
    }

private:
    bool next(std::string& l) {
        ++line_no_;
        if (has_pending_) {
            has_pending_ = false;
            l = pending_;
            return true;
        }
        return static_cast<bool>(std::getline(in_, l));
    }

    std::string pending_;
    bool has_pending_ = false;
    std::istringstream in_;
    std::istringstream fields_;
    std::string source_;
    int line_no_ = 0;
};

}  // namespace

std::string checkpoint_to_text(const Simulation& sim, const RunProgress& progress, std::int64_t timeseries_bytes) {
    const State& s = sim.state();
    const Counters& c = sim.counters();
    const auto& t = progress.tracker;
    std::ostringstream out;
    out << kMagic << "\n";
    out << "time " << hex(s.time) << " " << s.steps << " " << hex(s.angle_time) << "\n";
    out << "counters " << c.collisions << " " << c.wall_hits << " " << hex(c.max_overlap) << " "
        << hex(c.interval_max_overlap) << " " << c.fast_steps << "\n";
    out << "wall_work " << c.wall_work.size();
    for (double w : c.wall_work) out << " " << hex(w);
    out << "\n";
    out << "tracker " << hex(t.threshold) << " " << hex(t.u_initial) << " " << hex(t.t_prev) << " "
        << hex(t.ubar_prev) << " " << (t.tau ? 1 : 0) << " " << hex(t.tau.value_or(0.0)) << "\n";
    out << "progress " << hex(progress.next_output) << " " << hex(progress.last_output) << " "
        << hex(progress.stepping_seconds) << " " << hex(progress.initial_energy) << " " << timeseries_bytes << "\n";
    out << "report_contacts " << sim.report_contacts().size();
    for (auto key : sim.report_contacts()) out << " " << key;
    out << "\n";
    out << "inlet_rng " << sim.inlet_rng().size();
    for (auto word : sim.inlet_rng()) out << " " << word;
    out << "\n";
    out << "particles " << s.size() << "\n";
    for (std::size_t i = 0; i < s.size(); ++i)
        out << "p " << s.id[i] << " " << hex(s.position[i].x()) << " " << hex(s.position[i].y()) << " "
            << hex(s.velocity[i].x()) << " " << hex(s.velocity[i].y()) << " " << hex(s.angle[i]) << " "
            << hex(s.omega[i]) << " " << hex(s.radius[i]) << " " << hex(s.mass[i]) << " " << hex(s.inertia[i])
            << "\n";
    const EventDrivenState* ed = sim.event_driven_state();
    out << "event_driven " << (ed ? 1 : 0) << "\n";
    if (ed) {
        const EventDrivenStats& st = ed->stats;
        out << "ed_time " << hex(ed->now) << "\n";
        out << "ed_stats " << st.collisions << " " << st.wall_hits << " " << st.cell_crossings << " " << st.rests << " "
            << st.elastic_tc << " " << st.stale << " " << st.repredictions << "\n";
        // per particle: local time, rest mask, last impact, velocity changes, predictions, cell, next, prev
        out << "ed_particles " << ed->t_local.size() << "\n";
        for (std::size_t i = 0; i < ed->t_local.size(); ++i)
            out << "e " << hex(ed->t_local[i]) << " " << unsigned(ed->rest[i]) << " " << hex(ed->last_collision[i])
                << " " << ed->count[i] << " " << ed->seq[i] << " " << ed->cell[i] << " " << ed->next[i] << " "
                << ed->prev[i] << "\n";
        out << "ed_cells " << ed->head.size();
        for (std::int32_t h : ed->head) out << " " << h;
        out << "\n";
        // the queue in heap order: time, owner, partner/wall/direction, seq, partner count, type
        out << "ed_heap " << ed->heap.size() << "\n";
        for (const EventDrivenEvent& e : ed->heap)
            out << "q " << hex(e.t) << " " << e.i << " " << e.j << " " << e.seq << " " << e.cj << " " << int(e.type)
                << "\n";
    }
    if (sim.open_boundaries().active()) {
        // open sides, outlets, inlets (written only for such scenes, so others' files are as before)
        const OpenBoundaryState& o = sim.open_boundaries().state();
        out << "open " << s.next_id << " " << o.discharged << " " << hex(o.discharged_mass) << " " << o.inserted << " "
            << (o.first_outflow ? 1 : 0) << " " << hex(o.first_outflow.value_or(0.0)) << "\n";
        out << "open_made " << o.made.size();
        for (auto m : o.made) out << " " << m;
        out << "\n";
        // the queue in order: id, inlet, radius, mass, inertia
        out << "open_queue " << o.queue.size() << "\n";
        for (const QueuedParticle& q : o.queue)
            out << "oq " << q.id << " " << q.inlet << " " << hex(q.radius) << " " << hex(q.mass) << " "
                << hex(q.inertia) << "\n";
    }
    if (sim.scene().has_groups()) {
        // each particle's population, then each queued one's (written only for
        // scenes with [[group]], so others' files are as before)
        out << "groups " << s.size();
        for (std::size_t i = 0; i < s.size(); ++i) out << " " << (i < s.group.size() ? s.group[i] : 0);
        const auto& queue = sim.open_boundaries().state().queue;
        out << " " << queue.size();
        for (const QueuedParticle& q : queue) out << " " << q.group;
        out << "\n";
    }
    if (const EnergyBudget* budget = sim.energy_budget()) {
        // the budget's running sums (written only for scenes with [measure]
        // energy_budget, so others' files are as before)
        const EnergyBudgetTotals b = budget->totals();
        out << "budget " << hex_long(b.energy_start) << " " << hex_long(b.w_walls) << " " << hex_long(b.w_fluid) << " "
            << hex_long(b.d_fluid) << " " << hex_long(b.d_impacts) << " " << hex_long(b.e_numerical) << " "
            << hex_long(b.e_boundary) << "\n";
    }
    out << "end\n";
    return out.str();
}

Checkpoint checkpoint_from_text(const std::string& text, const std::string& source) {
    if (text.rfind(kMagicPrefix, 0) != 0) throw SceneError(source + ": not a particlebox checkpoint");
    const std::string first_line = text.substr(0, text.find('\n'));
    if (first_line != kMagic)
        throw SceneError(source + ": '" + first_line + "' is a checkpoint of another version of particlebox (this one reads '" +
                         kMagic + "'); run the scene again from the start");
    Reader r(text.substr(text.find('\n') + 1), source);
    Checkpoint cp;
    r.line("time");
    cp.state.time = r.real();
    cp.state.steps = r.integer();
    cp.state.angle_time = r.real();
    if (!(cp.state.angle_time <= cp.state.time)) r.fail("has angles for a time after its own");
    r.line("counters");
    cp.counters.collisions = r.integer();
    cp.counters.wall_hits = r.integer();
    cp.counters.max_overlap = r.real();
    cp.counters.interval_max_overlap = r.real();
    cp.counters.fast_steps = r.integer();
    r.line("wall_work");
    const auto walls = r.integer();
    if (walls < 0 || walls > 1000000) r.fail("has a wall count out of range");
    for (std::int64_t k = 0; k < walls; ++k) cp.counters.wall_work.push_back(r.real());
    r.line("tracker");
    cp.progress.tracker.threshold = r.real();
    cp.progress.tracker.u_initial = r.real();
    cp.progress.tracker.t_prev = r.real();
    cp.progress.tracker.ubar_prev = r.real();
    const bool has_tau = r.integer() != 0;
    const double tau = r.real();
    if (has_tau) cp.progress.tracker.tau = tau;
    r.line("progress");
    cp.progress.next_output = r.real();
    cp.progress.last_output = r.real();
    cp.progress.stepping_seconds = r.real();
    cp.progress.initial_energy = r.real();
    cp.timeseries_bytes = r.integer();
    r.line("report_contacts");
    const auto contacts = r.integer();
    if (contacts < 0) r.fail("has a negative count");
    for (std::int64_t k = 0; k < contacts; ++k) cp.report_contacts.push_back(r.unsigned_integer());
    r.line("inlet_rng");
    const auto words = r.integer();
    if (words < 0) r.fail("has a negative count");
    for (std::int64_t k = 0; k < words; ++k) cp.inlet_rng.push_back(r.unsigned_integer());
    r.line("particles");
    const auto n = r.integer();
    if (n < 0) r.fail("has a negative count");
    State& s = cp.state;
    for (std::int64_t k = 0; k < n; ++k) {
        r.line("p");
        const auto id = static_cast<std::int32_t>(r.integer());
        const double x = r.real(), y = r.real(), vx = r.real(), vy = r.real(), angle = r.real(), omega = r.real();
        const double radius = r.real(), mass = r.real(), inertia = r.real();
        if (!(radius > 0.0 && mass > 0.0 && inertia > 0.0)) r.fail("has a particle without size or mass");
        s.add(Vec2(x, y), Vec2(vx, vy), radius, mass, inertia / (mass * radius * radius), angle, omega);
        s.inertia.back() = inertia;  // exactly as saved, not recomputed through kappa
        s.inv_inertia.back() = 1.0 / inertia;
        s.id.back() = id;
    }
    r.line("event_driven");
    if (r.integer() != 0) {
        EventDrivenState ed;
        r.line("ed_time");
        ed.now = r.real();
        r.line("ed_stats");
        EventDrivenStats& st = ed.stats;
        st.collisions = r.integer();
        st.wall_hits = r.integer();
        st.cell_crossings = r.integer();
        st.rests = r.integer();
        st.elastic_tc = r.integer();
        st.stale = r.integer();
        st.repredictions = r.integer();
        r.line("ed_particles");
        if (r.integer() != n) r.fail("has event-driven data for another number of particles");
        auto u32 = [&]() {
            const std::uint64_t v = r.unsigned_integer();
            if (v > 0xffffffffu) r.fail("has a counter out of range");
            return static_cast<std::uint32_t>(v);
        };
        auto i32 = [&]() {
            const std::int64_t v = r.integer();
            if (v < -1 || v > 0x7fffffff) r.fail("has an index out of range");
            return static_cast<std::int32_t>(v);
        };
        for (std::int64_t k = 0; k < n; ++k) {
            r.line("e");
            ed.t_local.push_back(r.real());
            const std::uint64_t rest = r.unsigned_integer();
            if (rest > 0xff) r.fail("has a rest mask out of range");
            ed.rest.push_back(static_cast<unsigned char>(rest));
            ed.last_collision.push_back(r.real());
            ed.count.push_back(u32());
            ed.seq.push_back(u32());
            ed.cell.push_back(i32());
            ed.next.push_back(i32());
            ed.prev.push_back(i32());
        }
        r.line("ed_cells");
        const auto cells = r.integer();
        if (cells < 1) r.fail("has no cells");
        for (std::int64_t k = 0; k < cells; ++k) ed.head.push_back(i32());
        r.line("ed_heap");
        const auto events = r.integer();
        if (events < 0) r.fail("has a negative count");
        for (std::int64_t k = 0; k < events; ++k) {
            r.line("q");
            EventDrivenEvent e{};
            e.t = r.real();
            e.i = i32();
            e.j = i32();
            e.seq = u32();
            e.cj = u32();
            const std::int64_t type = r.integer();
            if (type < EventDrivenEvent::Pair || type > EventDrivenEvent::Cross) r.fail("has an unknown event type");
            e.type = static_cast<EventDrivenEvent::Type>(type);
            ed.heap.push_back(e);
        }
        cp.event_driven = std::move(ed);
    }
    if (r.line_if("open")) {
        OpenBoundaryState o;
        const std::int64_t next_id = r.integer();
        o.discharged = r.integer();
        o.discharged_mass = r.real();
        o.inserted = r.integer();
        const bool has_first = r.integer() != 0;
        const double first = r.real();
        if (has_first) o.first_outflow = first;
        for (std::int32_t id : s.id)
            if (id >= next_id) r.fail("has a particle id at or beyond the next id");
        if (next_id > 0x7fffffff || o.discharged < 0 || o.inserted < 0) r.fail("has a count out of range");
        s.next_id = static_cast<std::int32_t>(next_id);
        r.line("open_made");
        const auto inlets = r.integer();
        if (inlets < 0) r.fail("has a negative count");
        for (std::int64_t k = 0; k < inlets; ++k) o.made.push_back(r.integer());
        r.line("open_queue");
        const auto queued = r.integer();
        if (queued < 0) r.fail("has a negative count");
        for (std::int64_t k = 0; k < queued; ++k) {
            r.line("oq");
            QueuedParticle q;
            q.id = static_cast<std::int32_t>(r.integer());
            q.inlet = static_cast<std::int32_t>(r.integer());
            q.radius = r.real();
            q.mass = r.real();
            q.inertia = r.real();
            o.queue.push_back(q);
        }
        cp.open_boundaries = std::move(o);
    } else {
        if (n == 0) r.fail("has no particles");
        // a closed box: no particle ever left, the next id follows the largest
        for (std::int32_t id : s.id) s.next_id = std::max(s.next_id, id + 1);
    }
    if (r.line_if("groups")) {
        if (r.integer() != static_cast<std::int64_t>(s.size())) r.fail("has groups for another number of particles");
        for (std::size_t i = 0; i < s.size(); ++i) s.group[i] = static_cast<std::int32_t>(r.integer());
        const auto queued = r.integer();
        const std::size_t in_queue = cp.open_boundaries ? cp.open_boundaries->queue.size() : 0;
        if (queued != static_cast<std::int64_t>(in_queue)) r.fail("has groups for another queue");
        for (std::size_t k = 0; k < in_queue; ++k) cp.open_boundaries->queue[k].group = static_cast<std::int32_t>(r.integer());
    }
    if (r.line_if("budget")) {
        EnergyBudgetTotals b;
        b.energy_start = r.long_real();
        b.w_walls = r.long_real();
        b.w_fluid = r.long_real();
        b.d_fluid = r.long_real();
        b.d_impacts = r.long_real();
        b.e_numerical = r.long_real();
        b.e_boundary = r.long_real();
        cp.energy_budget = b;
    }
    r.line("end");
    return cp;
}

void restore_checkpoint(Simulation& sim, Checkpoint cp) {
    const bool event_driven = sim.scene().integrator.method == Integrator::EventDriven;
    if (event_driven != cp.event_driven.has_value())
        throw SceneError(event_driven ? "checkpoint: the scene is event-driven, the checkpoint has no event-driven state"
                                      : "checkpoint: has an event-driven state, the scene is time-stepped");
    try {
        sim.restore(std::move(cp.state), cp.counters, std::move(cp.report_contacts), cp.event_driven,
                    std::move(cp.inlet_rng), cp.open_boundaries);
    } catch (const std::runtime_error& e) {
        throw SceneError(std::string("checkpoint: ") + e.what());
    }
    // restore() started the budget at the restored state; the saved sums
    // continue the one that ran (a scene without the budget ignores them)
    if (EnergyBudget* budget = sim.energy_budget(); budget && cp.energy_budget) budget->resume(*cp.energy_budget);
}

}  // namespace pb
