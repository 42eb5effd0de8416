// Validation of a whole scene: each key's range, then the checks that involve
// several keys. Messages point at the --set or line most likely to blame.
#include "scene_file.hpp"

#include "flow_field.hpp"
#include "format.hpp"
#include "generator.hpp"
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
    // keys that default to another key's value (box.floor.restitution) come
    // second, so an out-of-range collision.wall_restitution is named as itself
    std::vector<const KeySpec*> order;
    for (const auto& spec : key_table())
        if (!spec.default_text) order.push_back(&spec);
    for (const auto& spec : key_table())
        if (spec.default_text) order.push_back(&spec);
    for (const KeySpec* spec_of : order) {
        const KeySpec& spec = *spec_of;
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
                if (const double* x = std::get_if<double>(&v)) {  // a Choice key with a range
                    if (!std::isfinite(*x) || !spec.range.contains(*x))
                        fail(where, spec.key + " = " + show(v) + " is out of range: accepted " + accepted_text(spec));
                    break;
                }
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
            case Kind::Numbers:
                for (const double x : std::get<Region4>(v))
                    if (!std::isfinite(x)) fail(where, spec.key + " = " + show(v) + " is not finite: accepted finite numbers");
                break;
            case Kind::Boolean:
            case Kind::String:
            case Kind::Points:
            case Kind::Names:
            case Kind::Region: break;
        }
    }
}

// Every key of every [[wall]], [[outlet]], [[inlet]] entry on its own.
template <class T>
void check_entry_keys(const Scene& s, const Origins& o, const char* array, const std::vector<T>& entries,
                      const std::vector<EntryKey<T>>& keys) {
    auto finite = [](const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); };
    for (std::size_t i = 0; i < entries.size(); ++i) {
        for (const auto& spec : keys) {
            if (spec.applies && !spec.applies(entries[i])) continue;
            const Value v = spec.get(s, entries[i]);
            const std::string where = o.entry_at(array, i, spec.name);
            const std::string what = entry_name(array, i) + " " + spec.name + " = " + show(v);
            const std::vector<std::string> choices = spec.choices ? spec.choices() : std::vector<std::string>{};
            const std::string accepted = accepted_text(spec.kind, spec.range, choices);
            bool ok = true;
            switch (spec.kind) {
                case Kind::Float: {
                    const double x = std::get<double>(v);
                    if (!std::isfinite(x)) fail(where, what + " is not a finite number: accepted " + accepted);
                    ok = spec.range.contains(x);
                    break;
                }
                case Kind::Integer: ok = spec.range.contains(static_cast<double>(std::get<std::int64_t>(v))); break;
                case Kind::Choice:
                    ok = std::find(choices.begin(), choices.end(), std::get<std::string>(v)) != choices.end();
                    break;
                case Kind::Vector: ok = finite(std::get<Vec2>(v)); break;
                case Kind::Points:
                    for (const auto& p : std::get<std::vector<Vec2>>(v)) ok = ok && finite(p);
                    break;
                case Kind::Region:
                case Kind::Numbers:
                    for (const double x : std::get<Region4>(v)) ok = ok && std::isfinite(x);
                    break;
                case Kind::Boolean:
                case Kind::Names:
                case Kind::String: break;
            }
            if (!ok) fail(where, what + (spec.kind == Kind::Float || spec.kind == Kind::Integer ? " is out of range"
                                                                                                : " is not accepted") +
                                     ": accepted " + accepted);
        }
    }
}

// ---- boundaries (physics.md 10) ----

const char* const kStaticOnly =
    "the event-driven stepper predicts only static walls exactly; use a time-stepped integrator";

bool side_moves(const SideParams& side) { return side.surface_speed != 0.0 || side.amplitude != 0.0; }
bool wall_moves(const WallParams& w) {
    return w.velocity != Vec2::Zero() || w.surface_speed != 0.0 || w.amplitude != Vec2::Zero();
}

std::string side_key(int i, const char* leaf) { return std::string("box.") + BoxParams::side_name(i) + "." + leaf; }

// The sides: periodic in pairs, Lees-Edwards consistent, static under event-driven stepping.
void check_sides(const Scene& s, const Origins& o) {
    const auto& box = s.box;
    const bool event_driven = s.integrator.method == Integrator::EventDriven;
    const bool lees_edwards = box.boundary == Boundary::LeesEdwards;
    if (box.shear_rate != 0.0 && !lees_edwards)
        fail(o.at_any({"box.shear_rate", "box.boundary"}),
             "box.shear_rate = " + format_number(box.shear_rate) + " needs box.boundary = \"lees-edwards\" (it is \"" +
                 to_string(box.boundary) + "\"): accepted shear_rate = 0, or boundary = \"lees-edwards\"");
    if (lees_edwards && event_driven)
        fail(o.at_any({"box.boundary", "integrator.method"}),
             "box.boundary = \"lees-edwards\" cannot be stepped event-driven (the sheared images move): accepted "
             "integrator.method = euler | symplectic-euler | velocity-verlet");
    for (int i = 0; i < BoxParams::kSides; ++i) {
        const SideParams& side = box.side(i);
        const std::string kind = side_key(i, "kind");
        if (lees_edwards && side.kind != SideKind::Periodic)
            fail(o.at_any({kind.c_str(), "box.boundary"}),
                 kind + " = \"" + to_string(side.kind) + "\" with box.boundary = \"lees-edwards\": the four sides "
                 "are periodic (the floor and ceiling are the sheared images): accepted periodic, or boundary = "
                 "\"walls\" with a moving side (surface_speed) for a wall-driven shear");
        const int other = BoxParams::opposite_side(i);
        if (side.kind == SideKind::Periodic && box.side(other).kind != SideKind::Periodic) {
            const std::string other_kind = side_key(other, "kind");
            fail(o.at_any({kind.c_str(), other_kind.c_str(), "box.boundary"}),
                 kind + " = \"periodic\" but " + other_kind + " = \"" + to_string(box.side(other).kind) +
                     "\": accepted periodic on both " + BoxParams::side_name(i) + " and " +
                     BoxParams::side_name(other) + ", or on neither");
        }
        if (event_driven && side_moves(side)) {
            const std::string key = side_key(i, side.surface_speed != 0.0 ? "surface_speed" : "amplitude");
            fail(o.at_any({key.c_str(), "integrator.method"}),
                 key + " = " + format_number(side.surface_speed != 0.0 ? side.surface_speed : side.amplitude) +
                     " moves the " + BoxParams::side_name(i) + " but integrator.method = \"event-driven\": " +
                     kStaticOnly);
        }
    }
    if (!lees_edwards) return;
    // the images must not jump over a particle in one step
    double r_min = s.particles.smallest_radius();
    for (const GroupParams& g : s.groups) r_min = std::min(r_min, g.particles.smallest_radius());
    const double image_step = std::abs(box.shear_rate) * box.height * s.step_dt();
    if (!(image_step <= r_min))
        fail(o.at_any({"box.shear_rate", "integrator.dt"}),
             "box.shear_rate = " + format_number(box.shear_rate) + " moves the sheared images " +
                 format_number(image_step) + " m per step, more than the smallest radius (" + format_number(r_min) +
                 " m): accepted |shear_rate| height dt <= radius (a smaller rate or dt)");
    // A sheared periodic box has no floor to fall on, no place for new
    // particles that the images would not overlap, and the seed's contact
    // memory knows no moving images.
    if (s.forces.gravity != Vec2::Zero())
        fail(o.at_any({"forces.gravity", "box.boundary"}),
             "forces.gravity = [" + format_number(s.forces.gravity.x()) + ", " + format_number(s.forces.gravity.y()) +
                 "] with box.boundary = \"lees-edwards\": a sheared periodic box has no floor: accepted gravity = "
                 "[0, 0], or walls with a moving floor and ceiling (the couette scene)");
    if (!s.inlets.empty())
        fail(o.entry_at("inlet", 0, "region"), "[[inlet]] with box.boundary = \"lees-edwards\": new particles "
                                               "cannot be placed clear of the moving images: accepted no [[inlet]]");
    if (s.collision.model == CollisionModel::ReportOriginal)
        fail(o.at_any({"collision.model", "box.boundary"}),
             "collision.model = \"report-original\" with box.boundary = \"lees-edwards\": accepted model = "
             "\"crowe\"");
}

std::string point_text(const Vec2& p) { return "[" + format_number(p.x()) + ", " + format_number(p.y()) + "]"; }

// Orientation of c against the line a -> b: > 0 left, < 0 right, 0 on it.
double orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
// Segments p-q and r-t cross at a point inside both (not at an end, not collinear).
bool cross_properly(const Vec2& p, const Vec2& q, const Vec2& r, const Vec2& t) {
    const double o1 = orientation(p, q, r), o2 = orientation(p, q, t);
    const double o3 = orientation(r, t, p), o4 = orientation(r, t, q);
    return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

// Obstacles: enough points, no zero lengths, simple polygons, inside the box
// with their thickness, static under event-driven stepping.
void check_walls(const Scene& s, const Origins& o) {
    const auto& box = s.box;
    for (std::size_t i = 0; i < s.walls.size(); ++i) {
        const WallParams& w = s.walls[i];
        const std::string entry = entry_name("wall", i);
        const auto& p = w.points;
        const std::size_t n = p.size();
        // how a point is named: a / b of a segment, points[k] otherwise
        auto point_key = [&](std::size_t k) {
            return w.kind == WallShape::Segment ? std::string(k == 0 ? "a" : "b")
                                                : "points[" + std::to_string(k + 1) + "]";
        };
        auto at = [&](const char* key) { return o.entry_at("wall", i, key); };
        switch (w.kind) {
            case WallShape::Segment:
                if (n != 2)
                    fail(at("a"), entry + " is a segment and needs a and b: got " + std::to_string(n) + " points");
                if (p[0] == p[1])
                    fail(at("b"), entry + " a = b = " + point_text(p[0]) +
                                      ": a segment of zero length; accepted a != b");
                break;
            case WallShape::Polyline:
                if (n < 2)
                    fail(at("points"), entry + " points: a polyline needs at least 2 points, got " + std::to_string(n));
                break;
            case WallShape::Polygon:
                if (n < 3)
                    fail(at("points"), entry + " points: a polygon needs at least 3 points, got " + std::to_string(n));
                break;
        }
        if (w.kind != WallShape::Segment) {
            const std::size_t edges = w.kind == WallShape::Polygon ? n : n - 1;
            for (std::size_t k = 0; k < edges; ++k)
                if (p[k] == p[(k + 1) % n])
                    fail(at("points"), entry + " " + point_key(k) + " and " + point_key((k + 1) % n) + " are both " +
                                           point_text(p[k]) + ": an edge of zero length; accepted distinct "
                                           "consecutive points");
            if (w.kind == WallShape::Polygon)
                for (std::size_t a = 0; a < n; ++a)
                    for (std::size_t b = a + 2; b < n; ++b) {
                        if (a == 0 && b == n - 1) continue;  // adjacent through the closing edge
                        if (cross_properly(p[a], p[a + 1], p[b], p[(b + 1) % n]))
                            fail(at("points"), entry + " points: the polygon crosses itself (edge " +
                                                   point_text(p[a]) + "-" + point_text(p[a + 1]) + " crosses edge " +
                                                   point_text(p[b]) + "-" + point_text(p[(b + 1) % n]) +
                                                   "): accepted a simple polygon");
                    }
        }
        const double t = w.thickness;
        for (std::size_t k = 0; k < n; ++k) {
            const Vec2& q = p[k];
            if (q.x() - t < 0.0 || q.x() + t > box.width || q.y() - t < 0.0 || q.y() + t > box.height)
                fail(o.entry_at("wall", i, w.kind == WallShape::Segment ? point_key(k) : "points", true),
                     entry + " " + point_key(k) + " = " + point_text(q) +
                         (t > 0.0 ? " with thickness " + format_number(t) : std::string()) +
                         " is outside the box (" + box_text(box) +
                         "): accepted thickness <= x <= box.width - thickness and likewise y");
        }
        if (s.integrator.method == Integrator::EventDriven && wall_moves(w)) {
            const char* key = w.velocity != Vec2::Zero() ? "velocity" : w.surface_speed != 0.0 ? "surface_speed"
                                                                                                : "amplitude";
            const std::string where = o.override_of("integrator.method").empty() ? at(key) : o.at("integrator.method");
            fail(where, entry + " " + key + " moves the wall but integrator.method = \"event-driven\": " + kStaticOnly);
        }
    }
}

bool inside_box(const BoxParams& box, const Vec2& p) {
    return p.x() >= 0.0 && p.x() <= box.width && p.y() >= 0.0 && p.y() <= box.height;
}

// Outlets: a segment in the box; a reinsert names an inlet.
void check_outlets(const Scene& s, const Origins& o) {
    for (std::size_t i = 0; i < s.outlets.size(); ++i) {
        const OutletParams& out = s.outlets[i];
        const std::string entry = entry_name("outlet", i);
        if (out.a == out.b)
            fail(o.entry_at("outlet", i, "b"),
                 entry + " a = b = " + point_text(out.a) + ": an outlet of zero length; accepted a != b");
        for (const char* key : {"a", "b"}) {
            const Vec2& p = key[0] == 'a' ? out.a : out.b;
            if (!inside_box(s.box, p))
                fail(o.entry_at("outlet", i, key, true),
                     entry + " " + key + " = " + point_text(p) + " is outside the box (" + box_text(s.box) +
                         "): accepted 0 <= x <= box.width and 0 <= y <= box.height");
        }
        if (!out.reinsert.empty() &&
            std::none_of(s.inlets.begin(), s.inlets.end(), [&](const InletParams& in) { return in.name == out.reinsert; })) {
            std::vector<std::string> names;
            for (const auto& in : s.inlets)
                if (!in.name.empty()) names.push_back(quoted_string(in.name));
            fail(o.entry_at("outlet", i, "reinsert"),
                 entry + " reinsert = " + quoted_string(out.reinsert) + " names no [[inlet]]: accepted " +
                     (names.empty() ? std::string("\"\" (there are no named inlets)")
                                    : "\"\" or " + join(names, " | ")));
        }
    }
}

// The key that sets a population's largest radius, for messages.
std::string largest_radius_key(const ParticleParams& pp) {
    switch (pp.distribution()) {
        case SizeDistribution::Single: return "particles.radius";
        case SizeDistribution::Discrete: return "particles.radii";
        default: return "particles.radius_max";
    }
}

// Inlets: a region in the box with room for a particle; times in order;
// unique names; no groups yet.
void check_inlets(const Scene& s, const Origins& o) {
    const auto& pp = s.particles;
    for (std::size_t i = 0; i < s.inlets.size(); ++i) {
        const InletParams& in = s.inlets[i];
        // the largest radius this inlet draws: its group's (an unknown group is check_groups')
        const int population = std::max(0, s.find_population(in.group));
        const double r = s.population(population).largest_radius();
        const std::string entry = entry_name("inlet", i);
        const std::string region = entry + " region = [" + format_number(in.region_lo.x()) + ", " +
                                   format_number(in.region_lo.y()) + ", " + format_number(in.region_hi.x()) + ", " +
                                   format_number(in.region_hi.y()) + "]";
        if (!(in.region_hi.x() > in.region_lo.x()) || !(in.region_hi.y() > in.region_lo.y()))
            fail(o.entry_at("inlet", i, "region"),
                 region + " has " + (in.region_hi.x() > in.region_lo.x() ? "y1 <= y0" : "x1 <= x0") +
                     ": accepted x0 < x1 and y0 < y1");
        if (!inside_box(s.box, in.region_lo) || !inside_box(s.box, in.region_hi))
            fail(o.entry_at("inlet", i, "region", true),
                 region + " is not inside the box (" + box_text(s.box) +
                     "): accepted 0 <= x0 < x1 <= box.width and 0 <= y0 < y1 <= box.height");
        const Vec2 size = in.region_hi - in.region_lo;
        if (size.x() < 2.0 * r || size.y() < 2.0 * r) {
            const std::string rkey = population == 0 ? largest_radius_key(pp)
                                                     : entry_name("group", std::size_t(population - 1)) + " sizes";
            const std::string where = o.override_of(rkey).empty() ? o.entry_at("inlet", i, "region") : o.at(rkey);
            fail(where, region + " is too small for one particle of radius " + format_number(r) + " m (" + rkey +
                            "): accepted x1 - x0 >= 2 r and y1 - y0 >= 2 r");
        }
        if (in.t_stop < in.t_start)
            fail(o.entry_at("inlet", i, "t_stop"),
                 entry + " t_stop = " + format_number(in.t_stop) + " is before t_start = " + format_number(in.t_start) +
                     ": accepted t_stop >= t_start");
        for (std::size_t j = 0; j < i; ++j)
            if (!in.name.empty() && s.inlets[j].name == in.name)
                fail(o.entry_at("inlet", i, "name"), entry + " name = " + quoted_string(in.name) + " is also " +
                                                         entry_name("inlet", j) + "'s: accepted unique names");
    }
}

// Generated particles: their size spread and that they fit in the box; and
// that the run ends.
void check_generated_particles(const Scene& s, const Origins& o) {
    const auto& box = s.box;
    const auto& pp = s.particles;
    const bool legacy_spread = !pp.size_distribution && (pp.radius_min > 0.0 || pp.radius_max > 0.0);
    if (legacy_spread && !(pp.radius_min > 0.0 && pp.radius_max > 0.0)) {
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
    if (pp.distribution() == SizeDistribution::Uniform && pp.radius_min > pp.radius_max)
        fail(o.at_any({"particles.radius_min", "particles.radius_max"}),
             "particles.radius_min = " + format_number(pp.radius_min) + " is larger than particles.radius_max = " +
                 format_number(pp.radius_max) + ": accepted radius_min <= radius_max");
    check_size_distribution(s, pp, {[](const std::string& k) { return "particles." + k; },
                                    [&o](const std::string& k) { return o.at("particles." + k); }});
    if (!s.explicit_particles.empty()) return;
    if (pp.count == 0 && s.inlets.empty() && s.groups.empty())
        fail(o.at_any({"particles.count"}),
             "particles.count = 0 and no [[inlet]] or [[group]]: a scene needs particles: accepted count >= 1, "
             "[[particle]] entries, or an [[inlet]] that fills the box, or [[group]] entries");
    const std::string rkey = largest_radius_key(pp);
    const double r = pp.largest_radius();
    if (2.0 * r > box.width || 2.0 * r > box.height)
        fail(o.at_any({rkey.c_str(), "box.width", "box.height"}),
             rkey + " = " + format_number(r) + " does not fit in the box (" + box_text(box) +
                 "): accepted 2 r <= box.width and 2 r <= box.height");
    const double r_small = pp.smallest_radius();
    const double fraction = pp.count * kPi * r_small * r_small / (box.width * box.height);
    if (fraction > kMaxAreaFraction)
        fail(o.at_any({"particles.count", "particles.radius", "particles.radius_min", "box.width", "box.height"}),
             "particles.count = " + std::to_string(pp.count) + " particles of radius " + format_number(r_small) +
                 " m cannot fit in the box (" + box_text(box) + "): area fraction " + format_rounded(fraction) +
                 ", accepted at most " + format_number(kMaxAreaFraction) + " (densest packing)");
    // the grid layout's sites (core/init.cpp places them; one radius: known before any draw)
    if (pp.layout == Layout::Grid && pp.distribution() == SizeDistribution::Single) {
        const long capacity = grid_capacity(box, pp.radius);
        if (pp.count > capacity)
            fail(o.at_any({"particles.count", "particles.radius", "box.width", "box.height", "particles.layout"}),
                 "particles.count = " + std::to_string(pp.count) + " does not fit the grid layout: at most " +
                     std::to_string(capacity) + " particles of radius " + format_number(pp.radius) + " m fit a " +
                     box_text(box) + " box (centres one diameter from the walls): accepted count <= " +
                     std::to_string(capacity) + ", or a smaller particles.radius or a larger box.width and box.height" +
                     // random placement jams near an area fraction of 0.5: offered only below it
                     (fraction < 0.45 ? std::string(", or particles.layout = \"random\"") : std::string()));
    }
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

// The flowing fluid (physics.md 12): it moves a fluid, Taylor-Green cells fit
// the box whole, a file's grid covers the box, and the event-driven stepper
// (free flight between events) cannot follow it.
// [measure] fields: whole numbers of cells on both axes, or [0, 0] for none.
void check_measure(const Scene& s, const Origins& o) {
    const Vec2& c = s.measure.fields;
    if (!s.measure.has_fields()) return;
    auto whole = [](double x) { return x >= 1.0 && x <= 4096.0 && x == std::floor(x); };
    if (!whole(c.x()) || !whole(c.y()))
        fail(o.at("measure.fields"), "measure.fields = [" + format_number(c.x()) + ", " + format_number(c.y()) +
                                         "] is not accepted: accepted [nx, ny] whole numbers of cells from 1 to "
                                         "4096 on both axes, or [0, 0] for no fields");
}

void check_flow(const Scene& s, const Origins& o) {
    const auto& fl = s.fluid;
    if (fl.flow == FlowKind::Still) return;
    const std::string flow = std::string("fluid.flow = \"") + to_string(fl.flow) + "\"";
    if (!(fl.density > 0.0))
        fail(o.at_any({"fluid.flow", "fluid.density", "fluid.preset"}),
             flow + " needs a fluid, but fluid.density is 0: set fluid.preset or fluid.density (or fluid.flow = "
                    "\"still\")");
    if (fl.flow == FlowKind::TaylorGreen) {
        const Vec2& c = fl.flow_cells;
        auto whole = [](double x) { return x >= 1.0 && x <= 1e6 && x == std::floor(x); };
        if (!whole(c.x()) || !whole(c.y()))
            fail(o.at("fluid.flow_cells"), "fluid.flow_cells = [" + format_number(c.x()) + ", " + format_number(c.y()) +
                                               "] is not accepted: accepted whole numbers >= 1 (vortex pairs across "
                                               "the box)");
    }
    if (fl.flow == FlowKind::File) {
        const std::string where = o.at_any({"fluid.flow_file", "fluid.flow"});
        if (!fl.flow_grid)
            fail(where, flow + " needs fluid.flow_file, read with the scene: accepted the path of a CSV file "
                               "x,y,ux,uy[,t]");
        const FlowGrid& g = *fl.flow_grid;
        const double slack_x = 1e-9 * s.box.width, slack_y = 1e-9 * s.box.height;
        if (g.x.front() > slack_x || g.x.back() < s.box.width - slack_x || g.y.front() > slack_y ||
            g.y.back() < s.box.height - slack_y)
            fail(o.at_any({"box.width", "box.height", "fluid.flow_file"}),
                 "fluid.flow_file = " + quoted_string(fl.flow_file) + ": the grid covers x in [" +
                     format_number(g.x.front()) + ", " + format_number(g.x.back()) + "], y in [" +
                     format_number(g.y.front()) + ", " + format_number(g.y.back()) + "], not the box (" +
                     box_text(s.box) + "): accepted a grid covering 0 <= x <= box.width, 0 <= y <= box.height");
    }
    if (s.integrator.method == Integrator::EventDriven) {
        std::vector<std::string> others;
        for (const auto& e : enum_names<Integrator>())
            if (e.value != Integrator::EventDriven) others.emplace_back(e.name);
        fail(o.at_any({"integrator.method", "fluid.flow"}),
             "integrator.method = \"event-driven\" cannot follow a flowing fluid (" + flow + "): accepted " +
                 join(others, " | ") + ", or fluid.flow = \"still\"");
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
        const bool periodic_x = box.periodic_axis(0), periodic_y = box.periodic_axis(1);
        if (!periodic_x && !periodic_y) {
            if (p.x < r || p.x > box.width - r || p.y < r || p.y > box.height - r)
                fail(where, at + " is not inside the box (" + box_text(box) +
                                "): accepted r <= x <= box.width - r and r <= y <= box.height - r");
        } else if (periodic_x && periodic_y) {
            if (p.x < 0.0 || p.x >= box.width || p.y < 0.0 || p.y >= box.height)
                fail(where, at + " is not inside the box (" + box_text(box) +
                                "): accepted 0 <= x < box.width and 0 <= y < box.height (periodic)");
        } else {
            // one periodic axis: [0, L) along it, one radius from the sides across it
            const double x_lo = periodic_x ? 0.0 : r, x_hi = periodic_x ? box.width : box.width - r;
            const double y_lo = periodic_y ? 0.0 : r, y_hi = periodic_y ? box.height : box.height - r;
            if (p.x < x_lo || (periodic_x ? p.x >= x_hi : p.x > x_hi) || p.y < y_lo ||
                (periodic_y ? p.y >= y_hi : p.y > y_hi))
                fail(where, at + " is not inside the box (" + box_text(box) + "): accepted " +
                                (periodic_x ? "0 <= x < box.width (periodic) and r <= y <= box.height - r"
                                            : "r <= x <= box.width - r and 0 <= y < box.height (periodic)"));
        }
        if ((periodic_x || periodic_y) && (2.0 * r > box.width || 2.0 * r > box.height))
            fail(where, at + " does not fit in the box (" + box_text(box) +
                            "): accepted 2 r <= box.width and 2 r <= box.height");
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
        for (std::size_t j = i + 1; j < ps.size(); ++j) {
            double dx = ps[j].x - ps[i].x, dy = ps[j].y - ps[i].y;
            // the nearest image along a periodic axis (at t = 0 the sheared images are not yet displaced)
            if (box.periodic_axis(0)) dx -= box.width * std::round(dx / box.width);
            if (box.periodic_axis(1)) dy -= box.height * std::round(dy / box.height);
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

// [measure] trajectories: particle ids
void check_trajectories(const Scene& s, const Origins& o) {
    for (const double id : s.measure.trajectories)
        if (!(id >= 0.0 && id == std::floor(id) && id < 2147483647.0))
            fail(o.at("measure.trajectories"), "measure.trajectories = " + show(Value(s.measure.trajectories)) +
                                                   ": " + format_number(id) +
                                                   " is not a particle id: accepted whole numbers >= 0, e.g. [0, 5, 17]");
}

void validate_with_origins(const Scene& s, const Origins& o) {
    check_each_key(s, o);
    check_trajectories(s, o);
    check_generated_particles(s, o);
    check_forces(s, o);
    check_flow(s, o);
    check_measure(s, o);
    check_entry_keys(s, o, "wall", s.walls, wall_keys());
    check_entry_keys(s, o, "outlet", s.outlets, outlet_keys());
    check_entry_keys(s, o, "inlet", s.inlets, inlet_keys());
    check_entry_keys(s, o, "group", s.groups, group_keys());
    check_entry_keys(s, o, "contact", s.contacts, contact_keys());
    check_groups(s, o);
    check_sides(s, o);
    check_walls(s, o);
    check_inlets(s, o);
    check_outlets(s, o);
    check_explicit_particles(s, o);
}

}  // namespace scene_detail

void validate_scene(const Scene& scene) {
    scene_detail::Origins origins;
    origins.source = scene.source;
    scene_detail::validate_with_origins(scene, origins);
}

}  // namespace pb
