// The key table and what every scene-file module shares: text helpers,
// ranges, where values came from. See scene_keys.hpp.
#include "scene_keys.hpp"

#include "format.hpp"

#include <algorithm>
#include <climits>
#include <deque>
#include <cmath>

namespace pb::scene_detail {

namespace {


}  // namespace

std::string join(const std::vector<std::string>& items, const char* sep) {
    std::string out;
    for (const auto& item : items) {
        if (!out.empty()) out += sep;
        out += item;
    }
    return out;
}

std::string leaf_of(const std::string& key) {
    const auto dot = key.rfind('.');
    return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string section_of(const std::string& key) {
    const auto dot = key.rfind('.');
    return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

// The candidate nearest to `name`, if it is near enough to be a typo. A
// candidate whose last component equals name's counts as near (a key written
// in the wrong table).
std::string nearest(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_distance = std::numeric_limits<std::size_t>::max();
    for (const auto& c : candidates) {
        std::size_t d = edit_distance(name, c);
        if (leaf_of(c) == leaf_of(name)) d = std::min<std::size_t>(d, 1);
        if (d < best_distance) {
            best_distance = d;
            best = c;
        }
    }
    const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
    return best_distance <= limit ? best : std::string();
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
    throw SceneError(where.empty() ? what : where + ": " + what);
}

std::string show(const Value& v) {
    struct {
        std::string operator()(double x) const { return format_number(x); }
        std::string operator()(std::int64_t x) const { return std::to_string(x); }
        std::string operator()(bool x) const { return x ? "true" : "false"; }
        std::string operator()(const std::string& x) const { return quoted_string(x); }
        std::string operator()(const Vec2& x) const {
            return "[" + format_number(x.x()) + ", " + format_number(x.y()) + "]";
        }
        std::string operator()(const std::vector<Vec2>& points) const {
            std::vector<std::string> items;
            for (const auto& p : points) items.push_back((*this)(p));
            return "[" + join(items, ", ") + "]";
        }
        std::string operator()(const Names& names) const {
            std::vector<std::string> items;
            for (const auto& n : names) items.push_back(quoted_string(n));
            return "[" + join(items, ", ") + "]";
        }
        std::string operator()(const Region4& numbers) const {
            std::vector<std::string> items;
            for (const double x : numbers) items.push_back(format_number(x));
            return "[" + join(items, ", ") + "]";
        }
    } visitor;
    return std::visit(visitor, v);
}

bool Range::contains(double x) const {
    if (std::isnan(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
}

std::string Range::describe() const {
    const std::string s = symbol;
    // an integer's type limit is not worth printing
    const bool has_lo = lo > -kInf, has_hi = hi < static_cast<double>(INT_MAX);
    if (has_lo && has_hi)
        return format_number(lo) + (lo_open ? " < " : " <= ") + s + (hi_open ? " < " : " <= ") +
               format_number(hi);
    if (has_lo) return s + (lo_open ? " > " : " >= ") + format_number(lo);
    if (has_hi) return s + (hi_open ? " < " : " <= ") + format_number(hi);
    return "any finite number";
}

namespace {

Range at_least(const char* symbol, double lo) { return {symbol, lo, kInf, false, false}; }
Range above(const char* symbol, double lo) { return {symbol, lo, kInf, true, false}; }
Range between(const char* symbol, double lo, double hi, bool hi_open = false) {
    return {symbol, lo, hi, false, hi_open};
}
Range any(const char* symbol) { return {symbol, -kInf, kInf, false, false}; }

// The names of an enum's or the presets' table.
template <class Table>
std::vector<std::string> names_of(const Table& table) {
    std::vector<std::string> names;
    for (const auto& entry : table) names.emplace_back(entry.name);
    return names;
}

// A key whose value is stored as it is read: a float, boolean, string or vector.
template <class T, class Ref>
KeySpec stored_key(const std::string& key, Kind kind, Ref ref, const char* unit, Range range, const char* meaning) {
    KeySpec k{key, kind, unit, meaning, range, {}, {}, {}};
    k.get = [ref](const Scene& s) { return Value(ref(s)); };
    k.set = [ref](Scene& s, const Value& v) {
        ref(s) = std::get<T>(v);
        return true;
    };
    return k;
}

template <class Ref>
KeySpec real_key(const std::string& key, Ref ref, const char* unit, Range range, const char* meaning) {
    return stored_key<double>(key, Kind::Float, ref, unit, range, meaning);
}
template <class Ref>
KeySpec bool_key(const char* key, Ref ref, const char* meaning) {
    return stored_key<bool>(key, Kind::Boolean, ref, "", Range{}, meaning);
}
template <class Ref>
KeySpec string_key(const char* key, Ref ref, const char* meaning) {
    return stored_key<std::string>(key, Kind::String, ref, "", Range{}, meaning);
}
template <class Ref>
KeySpec vector_key(const char* key, Ref ref, const char* unit, const char* meaning) {
    return stored_key<Vec2>(key, Kind::Vector, ref, unit, Range{}, meaning);
}

template <class T, class Ref>
KeySpec integer_key(const char* key, Ref ref, Range range, const char* meaning) {
    KeySpec k{key, Kind::Integer, "", meaning, range, {}, {}, {}};
    k.get = [ref](const Scene& s) { return Value(static_cast<std::int64_t>(ref(s))); };
    k.set = [ref](Scene& s, const Value& v) {
        const std::int64_t x = std::get<std::int64_t>(v);
        if (x < static_cast<std::int64_t>(std::numeric_limits<T>::min())) return false;
        if (static_cast<std::uint64_t>(x) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
            return false;
        ref(s) = static_cast<T>(x);
        return true;
    };
    return k;
}

template <class E, class Ref>
KeySpec enum_key(const std::string& key, Ref ref, const char* meaning) {
    KeySpec k{key, Kind::Choice, "", meaning, {}, {}, {}, {}};
    k.choices = [] { return names_of(enum_names<E>()); };
    k.get = [ref](const Scene& s) { return Value(std::string(to_string(ref(s)))); };
    k.set = [ref](Scene& s, const Value& v) {
        const auto e = enum_from_string<E>(std::get<std::string>(v));
        if (!e) return false;
        ref(s) = *e;
        return true;
    };
    return k;
}

// A key whose value may be left unset (std::optional): it reads as the
// fallback (another key's value), and is written resolved.
template <class Ref, class Fallback>
KeySpec optional_key(const std::string& key, Ref ref, Fallback fallback, const char* unit, Range range,
                     const char* default_text, const char* meaning) {
    KeySpec k{key, Kind::Float, unit, meaning, range, {}, {}, {}, default_text};
    k.get = [ref, fallback](const Scene& s) { return Value(ref(s).value_or(fallback(s))); };
    k.set = [ref](Scene& s, const Value& v) {
        ref(s) = std::get<double>(v);
        return true;
    };
    return k;
}

// The keys of one side of the box, [box.left] ... [box.ceiling].
std::vector<KeySpec> side_keys(int index) {
    const std::string prefix = std::string("box.") + BoxParams::side_name(index) + ".";
    auto side = [index](auto& scene) -> auto& { return scene.box.side(index); };
    std::vector<KeySpec> keys;
    KeySpec kind = enum_key<SideKind>(prefix + "kind", [side](auto& s) -> auto& { return side(s).kind; },
                                      "wall: particles bounce off it; open: a particle whose centre crosses it "
                                      "leaves (counted); periodic: it leaves and comes back through the opposite "
                                      "side (which must be periodic too)");
    kind.default_text = "from box.boundary";
    keys.push_back(kind);
    keys.push_back(optional_key(prefix + "restitution", [side](auto& s) -> auto& { return side(s).restitution; },
                                [](const Scene& s) { return s.collision.wall_restitution; }, "",
                                between("e_w", 0, 1), "collision.wall_restitution",
                                "coefficient of restitution of this side"));
    keys.push_back(optional_key(prefix + "friction", [side](auto& s) -> auto& { return side(s).friction; },
                                [](const Scene& s) { return s.collision.wall_friction; }, "", at_least("f_w", 0),
                                "collision.wall_friction", "coefficient of friction of this side"));
    keys.push_back(real_key(prefix + "surface_speed", [side](auto& s) -> auto& { return side(s).surface_speed; },
                            "m/s", any("surface_speed"),
                            "tangential speed of the surface along the side's t0 (physics.md 3.1): a belt, a "
                            "shear plate; the side stays in place"));
    keys.push_back(real_key(prefix + "amplitude", [side](auto& s) -> auto& { return side(s).amplitude; }, "m",
                            at_least("amplitude", 0),
                            "sinusoidal motion along the side's normal, displacement into the box amplitude "
                            "sin(2 pi frequency t): a vibrated floor"));
    keys.push_back(real_key(prefix + "frequency", [side](auto& s) -> auto& { return side(s).frequency; }, "Hz",
                            at_least("frequency", 0), "frequency of that motion"));
    return keys;
}

// A reference to a Scene member, usable on const and non-const scenes.
#define PB_MEMBER(member) [](auto& scene) -> auto& { return scene.member; }

KeySpec preset_key() {
    KeySpec k = stored_key<std::string>("fluid.preset", Kind::Choice, PB_MEMBER(fluid.preset), "", Range{},
                                        "a fluid of physics.md 6.1 (about 20 C): sets fluid.density and "
                                        "fluid.viscosity unless they are given explicitly (an explicit value "
                                        "wins); none = vacuum");
    k.choices = [] { return names_of(fluid_presets()); };
    // stored only when it names a preset
    k.set = [store = k.set](Scene& s, const Value& v) {
        return find_fluid_preset(std::get<std::string>(v)).has_value() && store(s, v);
    };
    return k;
}

// What Ubar divides by: a name, or a speed (a Choice key with a range
// accepts a number in it as well).
KeySpec ubar_reference_key() {
    using Reference = RunParams::UbarReference;
    KeySpec k{"run.ubar_reference", Kind::Choice, "m/s",
              "what Ubar = U_avg/U_ref divides by: initial: U(0); peak: the largest U_avg so far (a scene that starts "
              "at rest and falls, e.g. a pile: Ubar = 1 at the peak, tau after it); a number: that speed (m/s). "
              "summary.json says which (ubar_reference) and its value (u_reference)",
              above("U_ref", 0), {}, {}, {}};
    k.choices = [] { return std::vector<std::string>{"initial", "peak"}; };
    k.get = [](const Scene& s) {
        switch (s.run.ubar_reference) {
            case Reference::Peak: return Value(std::string("peak"));
            case Reference::Value: return Value(s.run.ubar_reference_speed);
            case Reference::Initial: break;
        }
        return Value(std::string("initial"));
    };
    k.set = [](Scene& s, const Value& v) {
        if (const double* speed = std::get_if<double>(&v)) {
            s.run.ubar_reference = Reference::Value;
            s.run.ubar_reference_speed = *speed;
            return true;
        }
        const std::string& name = std::get<std::string>(v);
        if (name != "initial" && name != "peak") return false;
        s.run.ubar_reference = name == "peak" ? Reference::Peak : Reference::Initial;
        s.run.ubar_reference_speed = 0.0;
        return true;
    };
    return k;
}

// The flowing fluid's keys (physics.md 12), a block of [fluid] after its
// force keys.
std::vector<KeySpec> flow_keys() {
    return {
        enum_key<FlowKind>("fluid.flow", PB_MEMBER(fluid.flow),
                           "the fluid's prescribed motion (physics.md 12, one-way coupling): still: at rest; "
                           "uniform: flow_velocity; shear: (flow_shear_rate (y - height/2), 0); taylor-green: "
                           "steady cells U0 (sin kx x cos ky y, -(kx/ky) cos kx x sin ky y); poiseuille: "
                           "flow_speed (1 - (2y/height - 1)^2) along x; file: flow_file. Every fluid force "
                           "acts on the velocity relative to the fluid. Needs a fluid density"),
        vector_key("fluid.flow_velocity", PB_MEMBER(fluid.flow_velocity), "m/s",
                   "uniform: the fluid velocity [ux, uy]"),
        real_key("fluid.flow_shear_rate", PB_MEMBER(fluid.flow_shear_rate), "1/s", any("flow_shear_rate"),
                 "shear: du_x/dy (the fluid is at rest at mid-height)"),
        real_key("fluid.flow_speed", PB_MEMBER(fluid.flow_speed), "m/s", any("flow_speed"),
                 "taylor-green: U0; poiseuille: the centre-line speed"),
        vector_key("fluid.flow_cells", PB_MEMBER(fluid.flow_cells), "",
                   "taylor-green: vortex pairs across the box [nx, ny], whole numbers >= 1 (kx = 2 pi nx / "
                   "width, ky = 2 pi ny / height: the sides are streamlines)"),
        string_key("fluid.flow_file", PB_MEMBER(fluid.flow_file),
                   "file: CSV rows x,y,ux,uy (m, m/s) on an evenly spaced grid covering the box, bilinear; an "
                   "optional t column (s) gives frames, linear in time and held outside them; a header row "
                   "naming the columns is optional; relative to the scene file's folder"),
    };
}

// ---- mixtures (physics.md 11.1): the size distribution of [particles] ----

// particles.size_distribution: unset, it reads as the rule before the key
// (uniform when radius_min and radius_max are both given, else single).
KeySpec size_distribution_key() {
    KeySpec k{"particles.size_distribution", Kind::Choice, "",
              "single: every radius particles.radius; uniform: radii uniform in [radius_min, radius_max]; "
              "discrete: the radii with their fractions (counts honoured exactly, physics.md 11.1); lognormal: "
              "ln r normal (radius_median, radius_sigma) truncated to [radius_min, radius_max]",
              Range{}, {}, {}, {}, "uniform if radius_min and radius_max are given, else single"};
    k.choices = [] { return names_of(enum_names<SizeDistribution>()); };
    k.get = [](const Scene& s) { return Value(std::string(to_string(s.particles.distribution()))); };
    k.set = [](Scene& s, const Value& v) {
        const auto e = enum_from_string<SizeDistribution>(std::get<std::string>(v));
        if (e) s.particles.size_distribution = *e;
        return e.has_value();
    };
    return k;
}

template <class Ref>
KeySpec numbers_key(const char* key, Ref ref, const char* unit, const char* meaning) {
    return stored_key<Region4>(key, Kind::Numbers, ref, unit, Range{}, meaning);
}

// The block of the key table these keys take, after particles.seed.
std::vector<KeySpec> size_distribution_keys() {
    return {
        size_distribution_key(),
        numbers_key("particles.radii", [](auto& s) -> auto& { return s.particles.radii; }, "m",
                    "discrete: the radii (each > 0)"),
        numbers_key("particles.fractions", [](auto& s) -> auto& { return s.particles.fractions; }, "",
                    "discrete: the fraction of each radius, one per radius, each >= 0, summing to 1; the counts "
                    "are count x fraction rounded so that they sum to count (largest remainders)"),
        enum_key<FractionBy>("particles.fraction_by", [](auto& s) -> auto& { return s.particles.fraction_by; },
                             "number: fractions of the count; mass: fractions of the mass (n_k proportional to "
                             "w_k / r_k^3)"),
        real_key("particles.radius_median", [](auto& s) -> auto& { return s.particles.radius_median; }, "m",
                 above("radius_median", 0), "lognormal: the median radius"),
        real_key("particles.radius_sigma", [](auto& s) -> auto& { return s.particles.radius_sigma; }, "",
                 at_least("radius_sigma", 0),
                 "lognormal: standard deviation of ln r; truncated to [radius_min, radius_max] (each 0 = median "
                 "exp(-/+ 3 sigma))"),
    };
}

}  // namespace

const std::vector<KeySpec>& key_table() {
    static const std::vector<KeySpec> table = {
        string_key("name", PB_MEMBER(name),
                   "scene name; run writes to out/<name> by default (a file without it is named after the file)"),
        string_key("description", PB_MEMBER(description), "what the scene shows or reproduces"),

        real_key("box.width", PB_MEMBER(box.width), "m", above("width", 0), "box width (x from 0 to width)"),
        real_key("box.height", PB_MEMBER(box.height), "m", above("height", 0), "box height (y from 0 to height, y up)"),
        enum_key<Boundary>("box.boundary", PB_MEMBER(box.boundary),
                           "the default kind of every side: walls: particles bounce off the four walls; "
                           "periodic: they leave on one side and come back on the other; lees-edwards: "
                           "periodic, and the image above is displaced along x by shear_rate height t "
                           "(simple shear; the floor and ceiling are the sheared images)"),
        enum_key<WallModel>("box.wall_model", PB_MEMBER(box.wall_model),
                            "crowe: the wall is a particle of infinite mass (physics.md 3.1); report: the "
                            "report's rule (physics.md 3.3)"),
        real_key("box.shear_rate", PB_MEMBER(box.shear_rate), "1/s", any("shear_rate"),
                 "lees-edwards only: the image above moves at +shear_rate height along x (0 otherwise)"),

        integer_key<int>("particles.count", PB_MEMBER(particles.count), between("count", 0, INT_MAX),
                         "number of generated particles (ignored when [[particle]] entries are given; 0 only "
                         "with an [[inlet]]: the box fills from it)"),
        real_key("particles.radius", PB_MEMBER(particles.radius), "m", above("r", 0),
                 "particle radius (size_distribution single)"),
        real_key("particles.radius_min", PB_MEMBER(particles.radius_min), "m", at_least("radius_min", 0),
                 "uniform: the smallest radius (with radius_max and no size_distribution: uniform); lognormal: "
                 "the truncation below; 0 = not used (uniform: give both or neither)"),
        real_key("particles.radius_max", PB_MEMBER(particles.radius_max), "m", at_least("radius_max", 0),
                 "uniform: the largest radius; lognormal: the truncation above; radius_min <= radius_max"),
        real_key("particles.density", PB_MEMBER(particles.density), "kg/m^3", above("density", 0),
                 "particle material density; mass = density x volume (glass 2500, steel 7800, polystyrene 1050)"),
        enum_key<Shape>("particles.shape", PB_MEMBER(particles.shape),
                        "sphere: volume 4/3 pi r^3, I = 2/5 m r^2; disk: a cylinder of length 2r seen end-on, "
                        "volume 2 pi r^3, I = 1/2 m r^2"),
        enum_key<Layout>("particles.layout", PB_MEMBER(particles.layout),
                         "grid: the report's grid, at least one diameter from the walls; random: uniform "
                         "positions without overlaps (both clear of [[wall]] obstacles)"),
        enum_key<VelocityDistribution>("particles.velocity_distribution",
                                       PB_MEMBER(particles.velocity_distribution),
                                       "uniform: speed uniform in [0, max_speed] at a uniform random angle "
                                       "(the report's); maxwell: 2D Maxwellian with mean speed max_speed"),
        real_key("particles.max_speed", PB_MEMBER(particles.max_speed), "m/s", at_least("max_speed", 0),
                 "uniform: largest initial speed; maxwell: initial mean speed (0: start at rest, Ubar undefined)"),
        real_key("particles.max_omega", PB_MEMBER(particles.max_omega), "rad/s", at_least("max_omega", 0),
                 "initial spins uniform in [-max_omega, max_omega]"),
        integer_key<std::uint64_t>("particles.seed", PB_MEMBER(particles.seed), at_least("seed", 0),
                                   "random seed of the layout and velocities (same scene and seed: same run)"),

        real_key("collision.restitution", PB_MEMBER(collision.restitution), "", between("e", 0, 1),
                 "particle-particle coefficient of restitution e"),
        real_key("collision.friction", PB_MEMBER(collision.friction), "", at_least("f", 0),
                 "particle-particle coefficient of (Coulomb) friction f"),
        real_key("collision.wall_restitution", PB_MEMBER(collision.wall_restitution), "", between("e_w", 0, 1),
                 "particle-wall coefficient of restitution"),
        real_key("collision.wall_friction", PB_MEMBER(collision.wall_friction), "", at_least("f_w", 0),
                 "particle-wall coefficient of friction"),
        enum_key<CollisionModel>("collision.model", PB_MEMBER(collision.model),
                                 "crowe: Crowe et al. hard-sphere impulses (physics.md 2); report-original: the "
                                 "report's frictionless eq. 2 exchange (physics.md 2.7)"),
        real_key("collision.rest_velocity", PB_MEMBER(collision.rest_velocity), "m/s", any("rest_velocity"),
                 "normal impacts slower than this are perfectly inelastic, so resting contacts do not "
                 "jitter (physics.md 7.3); negative = automatic, 4 |g| dt/substeps"),
        integer_key<int>("collision.iterations", PB_MEMBER(collision.iterations), between("iterations", 1, INT_MAX),
                         "velocity passes over the contacts per step (sequential impulses, Gauss-Seidel)"),
        integer_key<int>("collision.position_iterations", PB_MEMBER(collision.position_iterations),
                         between("position_iterations", 0, INT_MAX),
                         "overlap-removal passes per step (positions only, no energy added)"),
        real_key("collision.allowed_overlap", PB_MEMBER(collision.allowed_overlap), "",
                 between("allowed_overlap", 0, 1, true),
                 "overlap left unremoved, as a fraction of the smaller radius (keeps resting contacts detected)"),
        real_key("collision.tc_time", PB_MEMBER(collision.tc_time), "s", at_least("tc_time", 0),
                 "event-driven only, the TC model against inelastic collapse (physics.md 7.4): a pair "
                 "collision of a particle that collided less than this ago is elastic (e = 1, f = 0); 0 = off"),

        preset_key(),
        real_key("fluid.density", PB_MEMBER(fluid.density), "kg/m^3", at_least("density", 0),
                 "fluid density; 0 = no fluid (set by fluid.preset unless given)"),
        real_key("fluid.viscosity", PB_MEMBER(fluid.viscosity), "Pa s", at_least("viscosity", 0),
                 "dynamic viscosity (set by fluid.preset unless given)"),
        enum_key<DragModel>("fluid.drag", PB_MEMBER(fluid.drag),
                            "off; quadratic: -1/2 rho_f C_D A |v| v with constant C_D; schiller-naumann: C_D(Re) "
                            "(physics.md 5.1, needs a viscosity). Needs a fluid density"),
        real_key("fluid.drag_coefficient", PB_MEMBER(fluid.drag_coefficient), "", at_least("C_D", 0),
                 "C_D of quadratic drag (the report's 0.5)"),
        bool_key("fluid.buoyancy", PB_MEMBER(fluid.buoyancy), "buoyancy -rho_f V g (physics.md 5.2)"),
        bool_key("fluid.added_mass", PB_MEMBER(fluid.added_mass),
                 "added mass: translational inertia m + C_A rho_f V (physics.md 5.3)"),
        real_key("fluid.added_mass_coefficient", PB_MEMBER(fluid.added_mass_coefficient), "", at_least("C_A", 0),
                 "C_A (1/2 for a sphere)"),
        enum_key<LiftModel>("fluid.lift", PB_MEMBER(fluid.lift),
                            "off; magnus: spin lift 1/2 rho_f C_L A |v| v-perp with C_L = min(spin ratio, "
                            "lift_coefficient_max) (physics.md 5.4; a model choice)"),
        real_key("fluid.lift_coefficient_max", PB_MEMBER(fluid.lift_coefficient_max), "", at_least("C_L_max", 0),
                 "saturation of the lift coefficient (measured: a few tenths)"),
        bool_key("fluid.spin_drag", PB_MEMBER(fluid.spin_drag),
                 "spin drag torque -8 pi mu r^3 omega (physics.md 5.5, needs a viscosity)"),

        vector_key("forces.gravity", PB_MEMBER(forces.gravity), "m/s^2",
                   "gravity vector [gx, gy] (y up; Earth: [0, -9.81]; the report's literal value in SI: "
                   "[0, -0.00981], physics.md 6.2)"),

        enum_key<Integrator>("integrator.method", PB_MEMBER(integrator.method),
                             "time stepping (physics.md 7); event-driven needs free flight between events: no "
                             "drag, lift or spin drag"),
        real_key("integrator.dt", PB_MEMBER(integrator.dt), "s", at_least("dt", 1e-12), "time step"),
        integer_key<int>("integrator.substeps", PB_MEMBER(integrator.substeps), between("substeps", 1, INT_MAX),
                         "steps of dt/substeps per step"),

        // ---- [measure] (physics.md 11.2) ----
        bool_key("measure.pressure", PB_MEMBER(measure.pressure),
                 "timeseries: pressure (N/m, the kinetic term plus the virial of the pair impulses over each output "
                 "interval, physics.md 11.2) and p_left, p_right, p_floor, p_ceiling, p_wall1, ... (the normal "
                 "impulse on each box side and [[wall]] over its length and the interval); summary.json "
                 "pressure_mean over the second half"),
        bool_key("measure.temperature", PB_MEMBER(measure.temperature),
                 "timeseries: kT (J), the kinetic energy of the velocity fluctuations per particle, (1/N) sum 1/2 "
                 "m |v - u|^2 with u the centre-of-mass velocity; summary.json kT_mean over the second half"),
        bool_key("measure.groups", PB_MEMBER(measure.groups),
                 "groups.csv at every timeseries row: t, group, count, mean height (m), mean speed (m/s) and kT (J, "
                 "about the group's own mean velocity) of each population ([particles] and each [[group]]): the "
                 "segregation of a mixture over time"),
        numbers_key("measure.trajectories", PB_MEMBER(measure.trajectories), "",
                    "particle ids (whole numbers >= 0) whose t, id, x, y, vx, vy, omega go to trajectories.csv at t = "
                    "0, every measure.trajectory_interval and at the end, while they are in the box (a particle that "
                    "leaves stops appearing); [] = none"),
        real_key("measure.trajectory_interval", PB_MEMBER(measure.trajectory_interval), "s",
                 at_least("trajectory_interval", 0),
                 "simulated time between trajectories.csv rows, rounded up to a whole number of steps (0 = "
                 "run.output_interval)"),
        bool_key("measure.energy_budget", PB_MEMBER(measure.energy_budget),
                 "timeseries: the energy budget since the start (J, physics.md 11.3): w_walls (moving walls, belts, "
                 "Lees-Edwards images), w_fluid (the flow's work), d_fluid (loss to the fluid), d_impacts (lost in "
                 "impacts), e_numerical (added by the time stepping), e_boundary (carried through open sides and "
                 "periodic wraps) and budget_residual = dKE + dPE - w_walls - w_fluid + d_impacts + d_fluid - "
                 "e_numerical - e_boundary (zero to rounding)"),
        vector_key("measure.fields", PB_MEMBER(measure.fields), "",
                   "coarse-grained fields on [nx, ny] cells, whole numbers >= 1 ([0, 0] = off), averaged over each "
                   "field_interval: number density, area fraction, mean velocity, kT and the virial stress per cell, "
                   "in fields/fields_NNNNN.vti (ParaView, with fields/fields.pvd) and fields/fields.csv"),
        real_key("measure.field_interval", PB_MEMBER(measure.field_interval), "s", above("field_interval", 0),
                 "simulated time over which each frame of the fields is averaged (sampled every output interval)"),
        bool_key("measure.speed_histogram", PB_MEMBER(measure.speed_histogram),
                 "speed_histogram.csv: the speeds of the second half of the run (sampled every output interval) in "
                 "bins, with the 2D Maxwell-Boltzmann density (m v/kT) exp(-m v^2/(2 kT)) at the measured kT; "
                 "speed.png with --plot"),

        real_key("run.t_max", PB_MEMBER(run.t_max), "s", above("t_max", 0), "simulated time at which a run stops"),
        real_key("run.stop_at_ubar", PB_MEMBER(run.stop_at_ubar), "", between("stop_at_ubar", 0, 1, true),
                 "stop once Ubar = U_avg/U_initial reaches this (0 = never stop early)"),
        real_key("run.output_interval", PB_MEMBER(run.output_interval), "s", above("output_interval", 0),
                 "simulated time between timeseries rows"),
        real_key("run.tau_threshold", PB_MEMBER(run.tau_threshold), "", {"tau_threshold", 0, 1, true, true},
                 "the Ubar level that defines the decay time tau"),
        ubar_reference_key(),
    };
    // the sides go right after [box]'s own keys, the size distribution after [particles]'
    static const std::vector<KeySpec> with_sides = [] {
        std::vector<KeySpec> out;
        for (const auto& k : table) {
            out.push_back(k);
            if (k.key == "box.shear_rate")
                for (int i = 0; i < BoxParams::kSides; ++i)
                    for (auto& side : side_keys(i)) out.push_back(side);
            if (k.key == "fluid.spin_drag")
                for (auto& flow : flow_keys()) out.push_back(flow);
            if (k.key == "particles.seed")
                for (auto& size : size_distribution_keys()) out.push_back(size);
        }
        return out;
    }();
    return with_sides;
}

#undef PB_MEMBER

const KeySpec* find_key(const std::string& key) {
    for (const auto& k : key_table())
        if (k.key == key) return &k;
    return nullptr;
}

// The tables, in order ("" for the top level).
const std::vector<std::string>& sections() {
    static const std::vector<std::string> out = [] {
        std::vector<std::string> s;
        for (const auto& k : key_table()) {
            const std::string sec = section_of(k.key);
            if (std::find(s.begin(), s.end(), sec) == s.end()) s.push_back(sec);
        }
        return s;
    }();
    return out;
}

bool is_section(const std::string& name) {
    return !name.empty() && std::find(sections().begin(), sections().end(), name) != sections().end();
}

const std::vector<ParticleKey>& particle_keys() {
    static const std::vector<ParticleKey> keys = {
        {"x", &ExplicitParticle::x, "m", any("x"), "0.0", "centre x (walls: r <= x <= width - r; periodic: 0 <= x < width)"},
        {"y", &ExplicitParticle::y, "m", any("y"), "0.0", "centre y (likewise)"},
        {"vx", &ExplicitParticle::vx, "m/s", any("vx"), "0.0", "velocity x"},
        {"vy", &ExplicitParticle::vy, "m/s", any("vy"), "0.0", "velocity y"},
        {"omega", &ExplicitParticle::omega, "rad/s", any("omega"), "0.0", "spin, + counter-clockwise"},
        {"angle", &ExplicitParticle::angle, "rad", any("angle"), "0.0", "orientation, counter-clockwise"},
        {"radius", &ExplicitParticle::radius, "m", above("r", 0), "particles.radius", "radius"},
        {"density", &ExplicitParticle::density, "kg/m^3", above("density", 0), "particles.density",
         "material density (give density or mass, not both)"},
        {"mass", &ExplicitParticle::mass, "kg", above("mass", 0), "from density and shape",
         "mass (instead of density)"},
    };
    return keys;
}

const ParticleKey* find_particle_key(const std::string& name) {
    for (const auto& k : particle_keys())
        if (name == k.name) return &k;
    return nullptr;
}

namespace {

// Entry keys: a field stored as it is read, an optional one read as its
// fallback, an integer, a name of an enum.
template <class T, class V, class Ref>
EntryKey<T> entry_key(const char* name, Kind kind, Ref ref, const char* unit, Range range, const char* default_text,
                      const char* meaning) {
    EntryKey<T> k{name, kind, unit, range, default_text, meaning, {}, {}, {}, {}};
    k.get = [ref](const Scene&, const T& e) { return Value(ref(e)); };
    k.set = [ref](T& e, const Value& v) {
        ref(e) = std::get<V>(v);
        return true;
    };
    return k;
}
template <class T, class Ref>
EntryKey<T> entry_real(const char* name, Ref ref, const char* unit, Range range, const char* default_text,
                       const char* meaning) {
    return entry_key<T, double>(name, Kind::Float, ref, unit, range, default_text, meaning);
}
template <class T, class Ref>
EntryKey<T> entry_vector(const char* name, Ref ref, const char* unit, const char* default_text, const char* meaning) {
    return entry_key<T, Vec2>(name, Kind::Vector, ref, unit, Range{}, default_text, meaning);
}
template <class T, class Ref>
EntryKey<T> entry_string(const char* name, Ref ref, const char* default_text, const char* meaning) {
    return entry_key<T, std::string>(name, Kind::String, ref, "", Range{}, default_text, meaning);
}
template <class T, class Ref, class Fallback>
EntryKey<T> entry_optional(const char* name, Ref ref, Fallback fallback, Range range, const char* default_text,
                           const char* meaning) {
    EntryKey<T> k{name, Kind::Float, "", range, default_text, meaning, {}, {}, {}, {}};
    k.get = [ref, fallback](const Scene& s, const T& e) { return Value(ref(e).value_or(fallback(s))); };
    k.set = [ref](T& e, const Value& v) {
        ref(e) = std::get<double>(v);
        return true;
    };
    return k;
}

#define PB_FIELD(member) [](auto& entry) -> auto& { return entry.member; }

// A segment's end point i (0: a, 1: b), stored as points[i].
EntryKey<WallParams> wall_end(const char* name, std::size_t i, const char* meaning) {
    EntryKey<WallParams> k{name, Kind::Vector, "m", Range{}, "[0.0, 0.0]", meaning, {}, {}, {}, {}};
    k.get = [i](const Scene&, const WallParams& w) { return Value(i < w.points.size() ? w.points[i] : Vec2(0, 0)); };
    k.set = [i](WallParams& w, const Value& v) {
        if (w.points.size() < 2) w.points.resize(2, Vec2::Zero());
        w.points[i] = std::get<Vec2>(v);
        return true;
    };
    k.applies = [](const WallParams& w) { return w.kind == WallShape::Segment; };
    return k;
}

}  // namespace

const std::vector<EntryKey<WallParams>>& wall_keys() {
    using W = WallParams;
    static const std::vector<EntryKey<W>> keys = [] {
        EntryKey<W> kind{"kind", Kind::Choice, "", Range{}, "\"segment\"",
                         "segment: from a to b; polyline: an open chain through points; polygon: closed through "
                         "points (last to first), particles stay outside",
                         [] { return names_of(enum_names<WallShape>()); }, {}, {}, {}};
        kind.get = [](const Scene&, const W& w) { return Value(std::string(to_string(w.kind))); };
        kind.set = [](W& w, const Value& v) {
            const auto e = enum_from_string<WallShape>(std::get<std::string>(v));
            if (e) w.kind = *e;
            return e.has_value();
        };
        EntryKey<W> points = entry_key<W, std::vector<Vec2>>(
            "points", Kind::Points, PB_FIELD(points), "m", Range{}, "none",
            "polyline and polygon: the vertices [[x, y], ...] (polyline at least 2, polygon at least 3, not "
            "crossing itself)");
        points.applies = [](const W& w) { return w.kind != WallShape::Segment; };
        return std::vector<EntryKey<W>>{
            kind,
            wall_end("a", 0, "segment: first end point (give a and b; polylines and polygons take points)"),
            wall_end("b", 1, "segment: second end point"),
            points,
            entry_real<W>("thickness", PB_FIELD(thickness), "m", at_least("thickness", 0), "0.0",
                          "a capsule of this radius around the line (every point, thickness included, inside "
                          "the box)"),
            entry_optional<W>("restitution", PB_FIELD(restitution),
                              [](const Scene& s) { return s.collision.wall_restitution; }, between("e_w", 0, 1),
                              "collision.wall_restitution", "coefficient of restitution of this wall"),
            entry_optional<W>("friction", PB_FIELD(friction), [](const Scene& s) { return s.collision.wall_friction; },
                              at_least("f_w", 0), "collision.wall_friction", "coefficient of friction of this wall"),
            entry_vector<W>("velocity", PB_FIELD(velocity), "m/s", "[0.0, 0.0]",
                            "constant translation of the whole wall (a piston, a plough)"),
            entry_real<W>("surface_speed", PB_FIELD(surface_speed), "m/s", any("surface_speed"), "0.0",
                          "tangential speed of the surface along each segment, from its first point to its "
                          "second (a conveyor); the wall stays in place"),
            entry_vector<W>("amplitude", PB_FIELD(amplitude), "m", "[0.0, 0.0]",
                            "sinusoidal displacement amplitude sin(2 pi frequency t) (its sign sets the direction)"),
            entry_real<W>("frequency", PB_FIELD(frequency), "Hz", at_least("frequency", 0), "0.0",
                          "frequency of that motion"),
        };
    }();
    return keys;
}

const std::vector<EntryKey<OutletParams>>& outlet_keys() {
    using O = OutletParams;
    static const std::vector<EntryKey<O>> keys = {
        entry_vector<O>("a", PB_FIELD(a), "m", "[0.0, 0.0]",
                        "first end of the outlet segment (inside the box, e.g. on a side)"),
        entry_vector<O>("b", PB_FIELD(b), "m", "[0.0, 0.0]",
                        "second end; a particle whose centre crosses a -> b leaves (counted, its id not reused)"),
        entry_string<O>("reinsert", PB_FIELD(reinsert), "\"\"",
                        "name of an [[inlet]] where the particle re-enters (recirculation, constant N); \"\" = "
                        "it leaves for good"),
    };
    return keys;
}

const std::vector<EntryKey<InletParams>>& inlet_keys() {
    using I = InletParams;
    EntryKey<I> region{"region", Kind::Region, "m", Range{}, "[0.0, 0.0, 0.0, 0.0]",
                       "[x0, y0, x1, y1]: new particles appear in this rectangle (inside the box, x0 < x1, y0 < "
                       "y1, room for one particle), never overlapping",
                       {}, {}, {}, {}};
    region.get = [](const Scene&, const I& in) {
        return Value(Region4{in.region_lo.x(), in.region_lo.y(), in.region_hi.x(), in.region_hi.y()});
    };
    region.set = [](I& in, const Value& v) {
        const auto& r = std::get<Region4>(v);
        in.region_lo = Vec2(r[0], r[1]);
        in.region_hi = Vec2(r[2], r[3]);
        return true;
    };
    EntryKey<I> count{"count", Kind::Integer, "", at_least("count", 0), "0",
                      "total number to insert (0 = no limit)", {}, {}, {}, {}};
    count.get = [](const Scene&, const I& in) { return Value(static_cast<std::int64_t>(in.count)); };
    count.set = [](I& in, const Value& v) {
        const std::int64_t x = std::get<std::int64_t>(v);
        if (x < std::numeric_limits<long>::min() || x > std::numeric_limits<long>::max()) return false;
        in.count = static_cast<long>(x);
        return true;
    };
    static const std::vector<EntryKey<I>> keys = {
        entry_string<I>("name", PB_FIELD(name), "\"\"",
                        "name an [[outlet]]'s reinsert refers to (names are unique)"),
        region,
        entry_real<I>("rate", PB_FIELD(rate), "1/s", at_least("rate", 0), "0.0",
                      "particles inserted per second (0 = only re-inserted ones)"),
        count,
        entry_real<I>("t_start", PB_FIELD(t_start), "s", at_least("t_start", 0), "0.0", "insertion starts"),
        entry_real<I>("t_stop", PB_FIELD(t_stop), "s", any("t_stop"), "1e300", "insertion stops (t_stop >= t_start)"),
        entry_vector<I>("velocity", PB_FIELD(velocity), "m/s", "[0.0, 0.0]", "velocity of an inserted particle"),
        entry_string<I>("group", PB_FIELD(group), "\"\"",
                        "whose sizes and material: \"\" = [particles] (named groups come with a later issue)"),
    };
    return keys;
}

// ---- mixtures: [[group]] and [[contact]] (physics.md 11.1) ----

bool is_size_key(const std::string& name) {
    static const char* const names[] = {"size_distribution", "radius",    "radius_min",    "radius_max",
                                        "radii",             "fractions", "fraction_by",   "radius_median",
                                        "radius_sigma"};
    for (const char* n : names)
        if (name == n) return true;
    return false;
}

namespace {

// A [particles] key as a key of a [[group]] entry: read and written through a
// scene whose [particles] is the group's.
EntryKey<GroupParams> group_population_key(const KeySpec& spec) {
    using G = GroupParams;
    static std::deque<std::string> names;  // the entry keys' names live as long as the table (a deque keeps them in place)
    names.push_back(leaf_of(spec.key));
    const char* name = names.back().c_str();
    EntryKey<G> k{name, spec.kind, spec.unit, spec.range, spec.default_text ? spec.default_text : "[particles]'s",
                  spec.meaning, spec.choices, {}, {}, {}};
    k.get = [get = spec.get](const Scene& s, const G& g) {
        Scene scratch;
        scratch.particles = g.particles;
        (void)s;
        return get(scratch);
    };
    k.set = [set = spec.set](G& g, const Value& v) {
        Scene scratch;
        scratch.particles = g.particles;
        if (!set(scratch, v)) return false;
        g.particles = scratch.particles;
        return true;
    };
    return k;
}

}  // namespace

const std::vector<EntryKey<GroupParams>>& group_keys() {
    using G = GroupParams;
    static const std::vector<EntryKey<G>> keys = [] {
        EntryKey<G> region{"region", Kind::Region, "m", Range{}, "the box",
                           "[x0, y0, x1, y1]: the group is placed in this rectangle (inside the box, x0 < x1, y0 < "
                           "y1), after [particles] and the groups before it, never overlapping them nor a [[wall]] "
                           "obstacle",
                           {}, {}, {}, {}};
        region.get = [](const Scene& s, const G& g) {
            const Vec2 lo = g.has_region() ? g.region_lo : Vec2(0.0, 0.0);
            const Vec2 hi = g.has_region() ? g.region_hi : Vec2(s.box.width, s.box.height);
            return Value(Region4{lo.x(), lo.y(), hi.x(), hi.y()});
        };
        region.set = [](G& g, const Value& v) {
            const auto& r = std::get<Region4>(v);
            g.region_lo = Vec2(r[0], r[1]);
            g.region_hi = Vec2(r[2], r[3]);
            return true;
        };
        std::vector<EntryKey<G>> out = {
            entry_string<G>("name", PB_FIELD(name), "\"\"",
                            "the group's name ([[contact]] groups, an [[inlet]]'s group, the legend); unique, not "
                            "\"particles\" (the [particles] population's)"),
            region,
            entry_optional<G>("restitution", PB_FIELD(restitution),
                              [](const Scene& s) { return s.collision.restitution; }, between("e", 0, 1),
                              "collision.restitution",
                              "e of this material with its own kind and with the walls (a wall's own value wins)"),
            entry_optional<G>("friction", PB_FIELD(friction), [](const Scene& s) { return s.collision.friction; },
                              at_least("f", 0), "collision.friction",
                              "f of this material with its own kind and with the walls (a wall's own value wins)"),
        };
        for (const auto& spec : key_table())
            if (section_of(spec.key) == "particles" && spec.key != "particles.shape")
                out.push_back(group_population_key(spec));
        return out;
    }();
    return keys;
}

const std::vector<EntryKey<ContactParams>>& contact_keys() {
    using C = ContactParams;
    static const std::vector<EntryKey<C>> keys = [] {
        EntryKey<C> groups{"groups", Kind::Names, "", Range{}, "none",
                           "the two groups of the pair (names of [[group]] entries, or \"particles\" for the "
                           "[particles] population)",
                           {}, {}, {}, {}};
        groups.get = [](const Scene&, const C& c) { return Value(c.groups); };
        groups.set = [](C& c, const Value& v) {
            c.groups = std::get<Names>(v);
            return true;
        };
        EntryKey<C> e = entry_optional<C>("restitution", PB_FIELD(restitution), [](const Scene&) { return 0.0; },
                                          between("e", 0, 1), "the rule for unlisted pairs",
                                          "e between the two groups");
        e.get = [](const Scene& s, const C& c) {
            const int a = c.groups.size() == 2 ? s.find_population(c.groups[0]) : -1;
            const int b = c.groups.size() == 2 ? s.find_population(c.groups[1]) : -1;
            return Value(c.restitution ? *c.restitution
                                       : (a >= 0 && b >= 0 ? s.pair_material(a, b).restitution : 0.0));
        };
        EntryKey<C> f = entry_optional<C>("friction", PB_FIELD(friction), [](const Scene&) { return 0.0; },
                                          at_least("f", 0), "the rule for unlisted pairs", "f between the two groups");
        f.get = [](const Scene& s, const C& c) {
            const int a = c.groups.size() == 2 ? s.find_population(c.groups[0]) : -1;
            const int b = c.groups.size() == 2 ? s.find_population(c.groups[1]) : -1;
            return Value(c.friction ? *c.friction : (a >= 0 && b >= 0 ? s.pair_material(a, b).friction : 0.0));
        };
        return std::vector<EntryKey<C>>{groups, e, f};
    }();
    return keys;
}

#undef PB_FIELD

std::string entry_name(const char* array, std::size_t i) {
    return std::string("[[") + array + "]] #" + std::to_string(i + 1);
}

std::string accepted_text(Kind kind, const Range& range, const std::vector<std::string>& choices) {
    switch (kind) {
        case Kind::Float:
        case Kind::Integer: return range.describe();
        case Kind::Boolean: return "true | false";
        case Kind::String: return "any string";
        case Kind::Choice: return join(choices, " | ") + (range.symbol ? " | a number, " + range.describe() : "");
        case Kind::Vector: return "[x, y], finite";
        case Kind::Points: return "[[x, y], ...], finite";
        case Kind::Region: return "[x0, y0, x1, y1], finite";
        case Kind::Numbers: return "[a, b, ...], finite";
        case Kind::Names: return "[\"a\", \"b\"]";
    }
    return "";
}

std::string accepted_text(const KeySpec& spec) {
    return accepted_text(spec.kind, spec.range, spec.kind == Kind::Choice ? spec.choices() : std::vector<std::string>{});
}


// ---- where values came from ----

std::string Origins::override_of(const std::string& key) const {
    std::string k = key;
    while (true) {
        const auto it = overridden.find(k);
        if (it != overridden.end()) return it->second;
        const auto dot = k.rfind('.');
        if (dot == std::string::npos) return "";
        k.erase(dot);
    }
}

std::string Origins::at(const std::string& key) const {
    const auto it = where.find(key);
    if (it != where.end()) return it->second;
    const std::string o = override_of(key);
    return o.empty() ? source : o;
}

std::string Origins::at_any(std::initializer_list<const char*> keys) const {
    for (const char* k : keys)
        if (const std::string o = override_of(k); !o.empty()) return o;
    for (const char* k : keys)
        if (const auto it = where.find(k); it != where.end()) return it->second;
    return source;
}

std::string Origins::entry_at(const std::string& array, std::size_t i, const std::string& key,
                              bool box_first) const {
    if (box_first)
        for (const char* k : {"box.width", "box.height"})
            if (const std::string o = override_of(k); !o.empty()) return o;
    if (!key.empty())
        if (const auto it = where.find(entry_key(array, i, key)); it != where.end()) return it->second;
    const auto it = entry_where.find(array);
    if (it != entry_where.end() && i < it->second.size()) return it->second[i];
    return at(array);
}

int Origins::level_of(const std::string& key) const {
    const auto it = level.find(key);
    return it == level.end() ? 0 : it->second;
}

}  // namespace pb::scene_detail
