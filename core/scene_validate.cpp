// Validation of a whole scene: each key's range, then the checks that involve
// several keys. Messages point at the --set or line most likely to blame.
#include "scene_file.hpp"

#include "format.hpp"
#include "scene_keys.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace scene_detail {

namespace {
constexpr double kPi = 3.14159265358979323846;
// Densest packing of equal disks in the plane (hexagonal): pi / (2 sqrt 3).
constexpr double kMaxAreaFraction = 0.9069;

// "0.8 m x 0.8 m", for messages.
std::string box_text(const BoxParams& box) {
    return format_rounded(box.width) + " m x " + format_rounded(box.height) + " m";
}

// Every key on its own: finite, in its range, a known name.
void check_each_key(const Scene& s, const Origins& o) {
    for (const auto& spec : key_table()) {
        const Value v = spec.get(s);
        const std::string where = o.at(spec.key);
        switch (spec.kind) {
            case Kind::Float: {
                const double x = std::get<double>(v);
                if (!std::isfinite(x))
                    fail(where, spec.key + " = " + show(v) + " is not a finite number: accepted " +
                                    spec.range.describe());
                if (!spec.range.contains(x))
                    fail(where, spec.key + " = " + show(v) + " is out of range: accepted " + spec.range.describe());
                break;
            }
            case Kind::Integer:
                if (!spec.range.contains(static_cast<double>(std::get<std::int64_t>(v))))
                    fail(where, spec.key + " = " + show(v) + " is out of range: accepted " + spec.range.describe());
                break;
            case Kind::Choice: {
                const auto names = spec.choices();
                if (std::find(names.begin(), names.end(), std::get<std::string>(v)) == names.end())
                    fail(where, spec.key + " = " + show(v) + " is not accepted: accepted " + join(names, " | "));
                break;
            }
            case Kind::Vector: {
                const Vec2& g = std::get<Vec2>(v);
                if (!std::isfinite(g.x()) || !std::isfinite(g.y()))
                    fail(where, spec.key + " = " + show(v) + " is not finite: accepted [x, y], finite");
                break;
            }
            case Kind::Boolean:
            case Kind::String: break;
        }
    }
}

// Generated particles: their size spread and that they fit in the box; and
// that the run ends.
void check_generated_particles(const Scene& s, const Origins& o) {
    const auto& box = s.box;
    const auto& pp = s.particles;
    const bool spread = pp.radius_min > 0.0 || pp.radius_max > 0.0;
    if (spread && !(pp.radius_min > 0.0 && pp.radius_max > 0.0)) {
        const std::string given = pp.radius_min > 0.0 ? "particles.radius_min" : "particles.radius_max";
        const std::string missing = pp.radius_min > 0.0 ? "particles.radius_max" : "particles.radius_min";
        fail(o.at_any({given.c_str()}),
             given + " is given without " + missing + ": accepted both > 0 (a uniform spread of radii) or neither");
    }
    // a run must end: at most 1e12 steps (a year of a fast machine)
    const double steps = s.run.t_max / s.integrator.dt;
    if (steps > 1e12)
        fail(o.at_any({"run.t_max", "integrator.dt"}),
             "run.t_max / integrator.dt = " + format_number(steps) + " steps: accepted at most 1e12");
    if (spread && pp.radius_min > pp.radius_max)
        fail(o.at_any({"particles.radius_min", "particles.radius_max"}),
             "particles.radius_min = " + format_number(pp.radius_min) + " is larger than particles.radius_max = " +
                 format_number(pp.radius_max) + ": accepted radius_min <= radius_max");
    if (!s.explicit_particles.empty()) return;
    const std::string rkey = spread ? "particles.radius_max" : "particles.radius";
    const double r = spread ? pp.radius_max : pp.radius;
    if (2.0 * r > box.width || 2.0 * r > box.height)
        fail(o.at_any({rkey.c_str(), "box.width", "box.height"}),
             rkey + " = " + format_number(r) + " does not fit in the box (" + box_text(box) +
                 "): accepted 2 r <= box.width and 2 r <= box.height");
    const double r_small = spread ? pp.radius_min : pp.radius;
    const double fraction = pp.count * kPi * r_small * r_small / (box.width * box.height);
    if (fraction > kMaxAreaFraction)
        fail(o.at_any({"particles.count", "particles.radius", "particles.radius_min", "box.width", "box.height"}),
             "particles.count = " + std::to_string(pp.count) + " particles of radius " + format_number(r_small) +
                 " m cannot fit in the box (" + box_text(box) + "): area fraction " + format_rounded(fraction) +
                 ", accepted at most " + format_number(kMaxAreaFraction) + " (densest packing)");
}

// Fluid forces need the fluid properties they use; event-driven stepping
// needs free flight (constant acceleration) between events.
void check_forces(const Scene& s, const Origins& o) {
    const auto& fl = s.fluid;
    if (fl.drag != DragModel::Off && !(fl.density > 0.0))
        fail(o.at_any({"fluid.drag", "fluid.density", "fluid.preset"}),
             std::string("fluid.drag = \"") + to_string(fl.drag) +
                 "\" needs a fluid, but fluid.density is 0: set fluid.preset or fluid.density "
                 "(or fluid.drag = \"off\")");
    if (fl.drag == DragModel::SchillerNaumann && !(fl.viscosity > 0.0))
        fail(o.at_any({"fluid.drag", "fluid.viscosity", "fluid.preset"}),
             "fluid.drag = \"schiller-naumann\" needs a viscosity, but fluid.viscosity is 0: "
             "set fluid.preset or fluid.viscosity (or use \"quadratic\")");
    if (fl.spin_drag && !(fl.viscosity > 0.0))
        fail(o.at_any({"fluid.spin_drag", "fluid.viscosity", "fluid.preset"}),
             "fluid.spin_drag = true needs a viscosity, but fluid.viscosity is 0: set "
             "fluid.preset or fluid.viscosity (or fluid.spin_drag = false)");

    if (s.integrator.method == Integrator::EventDriven) {
        std::vector<std::string> on;
        if (fl.drag != DragModel::Off) on.push_back("fluid.drag");
        if (fl.lift != LiftModel::Off) on.push_back("fluid.lift");
        if (fl.spin_drag) on.push_back("fluid.spin_drag");
        if (!on.empty()) {
            std::vector<std::string> others;
            for (const auto& e : enum_names<Integrator>())
                if (e.value != Integrator::EventDriven) others.emplace_back(e.name);
            fail(o.at_any({"integrator.method", "fluid.drag", "fluid.lift", "fluid.spin_drag"}),
                 "integrator.method = \"event-driven\" cannot model velocity-dependent forces (" + join(on, ", ") +
                     " on): accepted " + join(others, " | ") + ", or turn them off");
        }
    }
}

// Explicit particles: finite, positive sizes, inside the box, no overlaps.
void check_explicit_particles(const Scene& s, const Origins& o) {
    const auto& box = s.box;
    const auto& pp = s.particles;
    const auto& ps = s.explicit_particles;
    // a --set of the box is the likely culprit if an entry does not fit
    const bool box_overridden = !o.override_of("box.width").empty() || !o.override_of("box.height").empty() ||
                                !o.override_of("box.boundary").empty();
    auto entry_where = [&](std::size_t i) {
        if (box_overridden) return o.at_any({"box.width", "box.height", "box.boundary"});
        return i < o.particle_where.size() ? o.particle_where[i] : o.at("particle");
    };
    auto entry_name = [](std::size_t i) { return "[[particle]] #" + std::to_string(i + 1); };
    std::vector<double> radii(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const auto& p = ps[i];
        const std::string where = entry_where(i), entry = entry_name(i);
        for (const auto& pk : particle_keys()) {
            const double x = p.*(pk.field);
            if (!std::isfinite(x)) fail(where, entry + " " + pk.name + " = " + format_number(x) + " is not finite");
            // 0 means the default for radius, density and mass
            if (pk.range.lo == 0.0 && x < 0.0)
                fail(where, entry + " " + pk.name + " = " + format_number(x) + " is out of range: accepted " +
                                pk.range.describe());
        }
        if (p.density > 0.0 && p.mass > 0.0)
            fail(where, entry + " gives both density and mass: accepted one of them");
        const double r = p.radius > 0.0 ? p.radius : pp.radius;
        radii[i] = r;
        const std::string at = entry + " at (" + format_number(p.x) + ", " + format_number(p.y) + ") with radius " +
                               format_number(r);
        if (box.boundary == Boundary::Walls) {
            if (p.x < r || p.x > box.width - r || p.y < r || p.y > box.height - r)
                fail(where, at + " is not inside the box (" + box_text(box) +
                                "): accepted r <= x <= box.width - r and r <= y <= box.height - r");
        } else {
            if (p.x < 0.0 || p.x >= box.width || p.y < 0.0 || p.y >= box.height)
                fail(where, at + " is not inside the box (" + box_text(box) +
                                "): accepted 0 <= x < box.width and 0 <= y < box.height (periodic)");
            if (2.0 * r > box.width || 2.0 * r > box.height)
                fail(where, at + " does not fit in the box (" + box_text(box) +
                                "): accepted 2 r <= box.width and 2 r <= box.height");
        }
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
        for (std::size_t j = i + 1; j < ps.size(); ++j) {
            double dx = ps[j].x - ps[i].x, dy = ps[j].y - ps[i].y;
            if (box.boundary == Boundary::Periodic) {
                dx -= box.width * std::round(dx / box.width);
                dy -= box.height * std::round(dy / box.height);
            }
            const double distance = std::sqrt(dx * dx + dy * dy);
            const double contact = radii[i] + radii[j];
            if (distance < contact * (1.0 - 1e-12))
                fail(entry_where(j), entry_name(i) + " and " + entry_name(j) + " overlap: centres " +
                                         format_rounded(distance) + " m apart, less than the sum of their radii " +
                                         format_rounded(contact) + " m (accepted: no overlap)");
        }
    }
}

}  // namespace

void validate_with_origins(const Scene& s, const Origins& o) {
    check_each_key(s, o);
    check_generated_particles(s, o);
    check_forces(s, o);
    check_explicit_particles(s, o);
}

}  // namespace scene_detail

void validate_scene(const Scene& scene) {
    scene_detail::Origins origins;
    origins.source = scene.source;
    scene_detail::validate_with_origins(scene, origins);
}

}  // namespace pb
