#include "checkpoint.hpp"

#include "format.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace pb {

namespace {

constexpr const char* kMagic = "particlebox-checkpoint 1";

std::string hex(double v) { return hex_double(v); }

// Reads whitespace-separated fields line by line; any error names the line.
class Reader {
public:
    Reader(const std::string& text, const std::string& source) : in_(text), source_(source) {}

    void line(const char* expected_key) {
        std::string l;
        if (!std::getline(in_, l)) fail(std::string("ends early, before '") + expected_key + "'");
        ++line_no_;
        fields_.clear();
        fields_.str(l);
        fields_.clear();
        std::string key;
        fields_ >> key;
        if (key != expected_key) fail("expected '" + std::string(expected_key) + "', got '" + key + "'");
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
    std::istringstream in_;
    std::istringstream fields_;
    std::string source_;
    int line_no_ = 0;
};

}  // namespace

std::string checkpoint_to_text(const Simulation& sim, const RunProgress& progress, std::int64_t timeseries_bytes) {
    const State& s = sim.stored_state();
    const Counters& c = sim.counters();
    const auto& t = progress.tracker;
    std::ostringstream out;
    out << kMagic << "\n";
    out << "time " << hex(s.time) << " " << s.steps << " " << hex(sim.angle_time()) << "\n";
    out << "counters " << c.collisions << " " << c.wall_hits << " " << hex(c.max_overlap) << " "
        << hex(c.interval_max_overlap) << " " << c.fast_steps << "\n";
    out << "tracker " << hex(t.threshold) << " " << hex(t.u_initial) << " " << hex(t.t_prev) << " "
        << hex(t.ubar_prev) << " " << (t.tau ? 1 : 0) << " " << hex(t.tau.value_or(0.0)) << "\n";
    out << "progress " << hex(progress.next_output) << " " << hex(progress.last_output) << " "
        << hex(progress.stepping_seconds) << " " << hex(progress.initial_energy) << " " << timeseries_bytes << "\n";
    out << "report_contacts " << sim.report_contacts().size();
    for (auto key : sim.report_contacts()) out << " " << key;
    out << "\n";
    out << "particles " << s.size() << "\n";
    for (std::size_t i = 0; i < s.size(); ++i)
        out << "p " << s.id[i] << " " << hex(s.position[i].x()) << " " << hex(s.position[i].y()) << " "
            << hex(s.velocity[i].x()) << " " << hex(s.velocity[i].y()) << " " << hex(s.angle[i]) << " "
            << hex(s.omega[i]) << " " << hex(s.radius[i]) << " " << hex(s.mass[i]) << " " << hex(s.inertia[i])
            << "\n";
    out << "end\n";
    return out.str();
}

Checkpoint checkpoint_from_text(const std::string& text, const std::string& source) {
    if (text.rfind(kMagic, 0) != 0) throw SceneError(source + ": not a particlebox checkpoint");
    Reader r(text.substr(text.find('\n') + 1), source);
    Checkpoint cp;
    r.line("time");
    cp.state.time = r.real();
    cp.state.steps = r.integer();
    cp.angle_time = r.real();
    r.line("counters");
    cp.counters.collisions = r.integer();
    cp.counters.wall_hits = r.integer();
    cp.counters.max_overlap = r.real();
    cp.counters.interval_max_overlap = r.real();
    cp.counters.fast_steps = r.integer();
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
    for (std::int64_t k = 0; k < contacts; ++k) cp.report_contacts.push_back(r.unsigned_integer());
    r.line("particles");
    const auto n = r.integer();
    if (n < 1) r.fail("has no particles");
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
    r.line("end");
    return cp;
}

void restore_checkpoint(Simulation& sim, Checkpoint cp) {
    sim.restore(std::move(cp.state), cp.angle_time, cp.counters, std::move(cp.report_contacts));
}

}  // namespace pb
