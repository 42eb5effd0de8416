// The parameters of a simulation: what a scene file says, with every default.
// Nothing here changes during a step. SI units throughout. The TOML keys are
// the field names (see assets/scenes/README.md for the full list).
#pragma once

#include "det_math.hpp"
#include "state.hpp"

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pb {

// Bad input: one line that names the file, the key or line, what was wrong and
// what is accepted. The command line turns it into exit code 2.
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

enum class Boundary { Walls, Periodic, LeesEdwards };  // the default kind of every side
enum class WallModel { Crowe, Report };        // Report: the seed's rule (physics.md 3.3)
enum class Shape { Sphere, Disk };             // I = 2/5 m r^2 | 1/2 m r^2
enum class Layout { Grid, Random };
enum class VelocityDistribution { Uniform, Maxwell };
enum class CollisionModel { Crowe, ReportOriginal };  // ReportOriginal: the seed's eq. 2
enum class DragModel { Off, Quadratic, SchillerNaumann };
enum class LiftModel { Off, Magnus };
enum class Integrator { Euler, SymplecticEuler, VelocityVerlet, EventDriven };
// The fluid's prescribed motion (physics.md 12); still: the fluid at rest (physics.md 5).
enum class FlowKind { Still, Uniform, Shear, TaylorGreen, Poiseuille, File };
struct FlowGrid;  // a flow read from fluid.flow_file (flow_field.hpp)
// Radii of a population (physics.md 11.1): one radius, uniform in
// [radius_min, radius_max], a discrete mixture, or a truncated lognormal.
enum class SizeDistribution { Single, Uniform, Discrete, Lognormal };
enum class FractionBy { Number, Mass };  // what a discrete mixture's fractions count

// One [[particle]] entry of a scene file.
struct ExplicitParticle {
    double x = 0.0, y = 0.0;        // m
    double vx = 0.0, vy = 0.0;      // m/s
    double omega = 0.0;             // rad/s
    double angle = 0.0;             // rad
    double radius = 0.0;            // m (0: particles.radius)
    double density = 0.0;           // kg/m^3 (0: particles.density)
    double mass = 0.0;              // kg (0: from density and shape)
};

// One side of the box ([box.floor], [box.ceiling], [box.left], [box.right]):
// what a particle meets there (physics.md 10.2, 10.4).
enum class SideKind { Wall, Open, Periodic };  // open: a centre that crosses it leaves (counted)
struct SideParams {
    SideKind kind = SideKind::Wall;          // box.boundary sets the default of every side
    std::optional<double> restitution;       // e_w; empty: collision.wall_restitution
    std::optional<double> friction;          // f_w; empty: collision.wall_friction
    double surface_speed = 0.0;              // m/s along the side's t0 (physics.md 3.1 table): belt, shear plate
    double amplitude = 0.0;                  // m, sinusoidal motion along the side's normal
    double frequency = 0.0;                  // Hz
};

// The kind every side takes from box.boundary unless its own kind is given:
// walls -> wall; periodic -> periodic; lees-edwards -> periodic on all four
// sides, left/right plain and floor/ceiling the sheared images (the image
// above is displaced by shear_rate * height * t along x).
inline SideKind default_side_kind(Boundary boundary) {
    return boundary == Boundary::Walls ? SideKind::Wall : SideKind::Periodic;
}

struct BoxParams {
    double width = 0.8;   // m
    double height = 0.8;  // m
    Boundary boundary = Boundary::Walls;
    WallModel wall_model = WallModel::Crowe;
    double shear_rate = 0.0;  // 1/s, lees-edwards: the image above moves at +shear_rate * height
    // The four sides, in BoxSide order (left, right, floor, ceiling).
    SideParams left, right, floor, ceiling;

    static constexpr int kSides = 4;
    // Side by BoxSide index (0 left, 1 right, 2 floor, 3 ceiling), its key name
    // ("left", ...) and the index of the side across the box.
    SideParams& side(int index) { return this->*side_members()[index]; }
    const SideParams& side(int index) const { return this->*side_members()[index]; }
    static const char* side_name(int index) {
        static const char* const names[kSides] = {"left", "right", "floor", "ceiling"};
        return names[index];
    }
    static int opposite_side(int index) { return index ^ 1; }
    // Sets the boundary and, as a scene file does, every side's kind from it
    // (code that builds a Scene should use this rather than boundary alone).
    void set_boundary(Boundary b) {
        boundary = b;
        for (int i = 0; i < kSides; ++i) side(i).kind = default_side_kind(b);
    }
    // An axis (0 x, 1 y) whose two sides are periodic.
    bool periodic_axis(int axis) const { return axis == 0 ? periodic_x() : periodic_y(); }
    // The same by name, cheap enough for inner loops (validation makes the
    // two sides of an axis agree).
    bool periodic_x() const { return left.kind == SideKind::Periodic && right.kind == SideKind::Periodic; }
    bool periodic_y() const { return floor.kind == SideKind::Periodic && ceiling.kind == SideKind::Periodic; }
    bool fully_periodic() const { return periodic_x() && periodic_y(); }

private:
    static SideParams BoxParams::* const* side_members() {
        static SideParams BoxParams::* const members[kSides] = {&BoxParams::left, &BoxParams::right,
                                                                &BoxParams::floor, &BoxParams::ceiling};
        return members;
    }
};

// One [[wall]] obstacle (physics.md 10.1, 10.2): a segment, an open chain or a
// closed polygon of segments, optionally thick (a capsule of radius thickness).
enum class WallShape { Segment, Polyline, Polygon };
struct WallParams {
    WallShape kind = WallShape::Segment;
    std::vector<Vec2> points;                // m: segment a, b; polyline / polygon vertices
    double thickness = 0.0;                  // m
    std::optional<double> restitution;       // empty: collision.wall_restitution
    std::optional<double> friction;          // empty: collision.wall_friction
    Vec2 velocity = Vec2::Zero();            // m/s, translation
    double surface_speed = 0.0;              // m/s along each segment, from its first point to its second
    Vec2 amplitude = Vec2::Zero();           // m, sinusoidal displacement amplitude * sin(2 pi f t)
    double frequency = 0.0;                  // Hz
};

// The prescribed motion of a wall (physics.md 10.2), the one definition the
// steppers, the energy budget and the drawing share: a translation at
// constant velocity plus a sinusoidal oscillation p(t) = A sin(2 pi f t).
// Displacement from the wall's scene position at time t (m), and its velocity (m/s).
inline Vec2 wall_displacement(const WallParams& w, double t) {
    const double phase = 2.0 * 3.14159265358979323846 * w.frequency * t;
    return w.velocity * t + w.amplitude * dmath::sin(phase);
}
inline Vec2 wall_velocity(const WallParams& w, double t) {
    const double omega = 2.0 * 3.14159265358979323846 * w.frequency;
    return w.velocity + w.amplitude * (omega * dmath::cos(omega * t));
}
// A box side oscillates along its own normal: the displacement of the side
// towards the inside of the box is amplitude * sin(2 pi f t) (m), and its rate (m/s).
inline double side_displacement(const SideParams& s, double t) {
    return s.amplitude * dmath::sin(2.0 * 3.14159265358979323846 * s.frequency * t);
}
inline double side_velocity(const SideParams& s, double t) {
    const double omega = 2.0 * 3.14159265358979323846 * s.frequency;
    return s.amplitude * omega * dmath::cos(omega * t);
}
// Peak acceleration of an oscillation in units of g: Gamma = A (2 pi f)^2 / g.
inline double vibration_gamma(double amplitude, double frequency, double g) {
    const double omega = 2.0 * 3.14159265358979323846 * frequency;
    return g > 0.0 ? amplitude * omega * omega / g : 0.0;
}

// One [[outlet]]: particles whose centre crosses the segment a -> b leave.
struct OutletParams {
    Vec2 a = Vec2::Zero(), b = Vec2::Zero();  // m
    std::string reinsert;                     // name of an inlet the particle re-enters at ("": none)
};

// One [[inlet]]: new particles appear in a region, never overlapping.
struct InletParams {
    std::string name;
    Vec2 region_lo = Vec2::Zero(), region_hi = Vec2::Zero();  // m: region = [x0, y0, x1, y1]
    double rate = 0.0;                        // particles per second (0: only re-inserted ones)
    long count = 0;                           // total to insert (0: no limit)
    double t_start = 0.0;                     // s
    double t_stop = 1e300;                    // s
    Vec2 velocity = Vec2::Zero();             // m/s
    std::string group;                        // whose sizes and material ("": [particles])
};

struct ParticleParams {
    int count = 35;
    double radius = 0.02;      // m
    double radius_min = 0.0;   // m; radius_min and radius_max both > 0: uniform spread
    double radius_max = 0.0;   // m
    double density = 2500.0;   // kg/m^3
    Shape shape = Shape::Sphere;
    Layout layout = Layout::Grid;
    VelocityDistribution velocity_distribution = VelocityDistribution::Uniform;
    double max_speed = 0.1;    // m/s (uniform: speeds in [0, max]; maxwell: mean speed)
    double max_omega = 0.5;    // rad/s, spins uniform in [-max, max]
    std::uint64_t seed = 1;

    // ---- the size distribution (physics.md 11.1) ----
    // Empty: uniform when radius_min and radius_max are both > 0, else single
    // (the rule scene files had before the key existed).
    std::optional<SizeDistribution> size_distribution;
    std::vector<double> radii;      // m, discrete: the radii
    std::vector<double> fractions;  // discrete: the fraction of each radius (sum 1)
    FractionBy fraction_by = FractionBy::Number;
    double radius_median = 0.02;    // m, lognormal: median radius
    double radius_sigma = 0.2;      // lognormal: standard deviation of ln r

    SizeDistribution distribution() const {
        if (size_distribution) return *size_distribution;
        return radius_min > 0.0 && radius_max > 0.0 ? SizeDistribution::Uniform : SizeDistribution::Single;
    }
    // The interval a lognormal is truncated to: radius_min / radius_max where
    // given (> 0), else median exp(-/+ 3 sigma).
    double lognormal_min() const { return radius_min > 0.0 ? radius_min : radius_median * dmath::exp(-3.0 * radius_sigma); }
    double lognormal_max() const { return radius_max > 0.0 ? radius_max : radius_median * dmath::exp(3.0 * radius_sigma); }
    // Number fractions of a discrete mixture (physics.md 11.1): the fractions
    // as given, or from mass fractions w_k as n_k proportional to w_k / r_k^3
    // (one density, and a sphere's and a disk's volume both go as r^3);
    // normalised to sum 1.
    std::vector<double> number_fractions() const;
    // The smallest and largest radius the distribution can give, m.
    double smallest_radius() const;
    double largest_radius() const;
};

// One [[group]]: a named population with its own sizes, density, speeds and
// layout, placed in a region, and its own material (physics.md 11.1).
struct GroupParams {
    std::string name;
    // every [particles] key: a copy of [particles] with the keys the group
    // gives (its size keys as a block: a group that gives any of them takes
    // the defaults for the others, not [particles]')
    ParticleParams particles;
    Vec2 region_lo = Vec2::Zero(), region_hi = Vec2::Zero();  // m; all zero: the whole box
    std::optional<double> restitution;  // e with its own kind and the walls; empty: collision.restitution
    std::optional<double> friction;     // f likewise; empty: collision.friction
    bool has_region() const { return region_hi != Vec2::Zero() || region_lo != Vec2::Zero(); }
};

// One [[contact]]: the pair values between two groups.
struct ContactParams {
    std::vector<std::string> groups;    // two names ("particles" is the [particles] population)
    std::optional<double> restitution;  // empty: the rule for unlisted pairs
    std::optional<double> friction;
};

// e and f of one contact.
struct Material {
    double restitution = 0.8;
    double friction = 0.5;
};

struct CollisionParams {
    double restitution = 0.8;       // e, particle-particle
    double friction = 0.5;          // f, particle-particle
    double wall_restitution = 0.8;  // e_w
    double wall_friction = 0.5;     // f_w
    CollisionModel model = CollisionModel::Crowe;
    // Normal impacts slower than this are perfectly inelastic, so resting
    // contacts under gravity do not jitter (physics.md 7.3). Negative: automatic,
    // 4 |g| dt (0 without gravity).
    double rest_velocity = -1.0;    // m/s
    int iterations = 10;            // velocity passes over the contacts per step (Gauss-Seidel)
    int position_iterations = 4;    // overlap-removal passes per step
    double allowed_overlap = 1e-4;  // fraction of the smaller radius left unremoved (keeps resting contacts detected)
    // Event-driven stepping only, the TC model against inelastic collapse
    // (Luding & McNamara 1998, physics.md 7.4): a pair collision of a particle
    // that collided (with a particle or a wall) less than this ago is elastic
    // (e = 1, f = 0). 0: off.
    double tc_time = 1e-5;          // s
};

struct FluidParams {
    std::string preset = "none";    // none | air | water | glycerol | corn-syrup | molasses
    double density = 0.0;           // kg/m^3
    double viscosity = 0.0;         // Pa s
    DragModel drag = DragModel::Off;
    double drag_coefficient = 0.5;  // C_D for "quadratic"
    bool buoyancy = false;
    bool added_mass = false;
    double added_mass_coefficient = 0.5;  // C_A, 1/2 for a sphere
    LiftModel lift = LiftModel::Off;
    double lift_coefficient_max = 0.4;    // C_L = min(spin ratio, this) (physics.md 5.4)
    bool spin_drag = false;

    // The flowing fluid (physics.md 12, one-way coupling): see flow_field.hpp.
    FlowKind flow = FlowKind::Still;
    Vec2 flow_velocity = Vec2(0.1, 0.0);  // m/s, uniform
    double flow_shear_rate = 1.0;         // 1/s, shear: u = (rate (y - height/2), 0)
    double flow_speed = 0.1;              // m/s, taylor-green U0, poiseuille centre-line speed
    Vec2 flow_cells = Vec2(1.0, 1.0);     // taylor-green: vortex pairs across the box (whole numbers)
    std::string flow_file;                // file: CSV x,y,ux,uy[,t] (resolved against the scene file)
    std::shared_ptr<const FlowGrid> flow_grid;  // file: its contents, read when the scene is read
};

struct ForceParams {
    Vec2 gravity = Vec2(0.0, 0.0);  // m/s^2
};

struct IntegratorParams {
    Integrator method = Integrator::SymplecticEuler;
    double dt = 1e-4;     // s
    int substeps = 1;     // steps of dt/substeps per step
};

// [measure] (physics.md 11.2): what a run measures beyond the defaults. Off,
// nothing is accumulated and no column is written.
struct MeasureParams {
    bool pressure = false;     // pressure (virial, N/m) and the pressure on each box side and obstacle
    bool temperature = false;  // kT (J): the fluctuation kinetic energy per particle
    bool groups = false;       // groups.csv: per population count, mean height, mean speed, kT
    // trajectories.csv: t,id,x,y,vx,vy,omega of these particle ids every
    // trajectory_interval (s; 0: every run.output_interval), while they are in the box
    std::vector<double> trajectories;
    double trajectory_interval = 0.0;
    bool energy_budget = false;  // timeseries: the energy budget's terms (physics.md 11.3)
    Vec2 fields = Vec2::Zero();  // coarse-grained fields on [nx, ny] cells ([0, 0]: off), physics.md 11.2
    double field_interval = 0.1; // s: the fields are averaged over each interval
    bool speed_histogram = false;  // speed_histogram.csv against the 2D Maxwell-Boltzmann curve
    bool any() const { return pressure || temperature; }
    bool has_fields() const { return fields.x() > 0.0 || fields.y() > 0.0; }
};

struct RunParams {
    double t_max = 300.0;          // s of simulated time
    double stop_at_ubar = 0.2;     // stop once Ubar reaches this (0: never stop early)
    double output_interval = 0.01; // s between timeseries rows
    double tau_threshold = 0.2;    // Ubar level that defines tau
    // What Ubar = U/U_ref divides by: U(0) (initial), the largest U so far
    // (peak: for a scene that starts at rest and falls), or a given speed.
    enum class UbarReference { Initial, Peak, Value };
    UbarReference ubar_reference = UbarReference::Initial;
    double ubar_reference_speed = 0.0;  // m/s, for Value
};

struct Scene {
    std::string name = "untitled";
    std::string description;
    std::string source;  // file the scene came from (for messages); empty if built in code

    BoxParams box;
    ParticleParams particles;
    std::vector<ExplicitParticle> explicit_particles;  // [[particle]]: replaces generated ones
    std::vector<WallParams> walls;      // [[wall]] obstacles
    std::vector<OutletParams> outlets;  // [[outlet]]
    std::vector<InletParams> inlets;    // [[inlet]]
    std::vector<GroupParams> groups;    // [[group]]: populations 1, 2, ... ([particles] is 0)
    std::vector<ContactParams> contacts;  // [[contact]]
    CollisionParams collision;
    FluidParams fluid;
    ForceParams forces;
    IntegratorParams integrator;
    RunParams run;
    MeasureParams measure;

    // Moment of inertia factor kappa in I = kappa m r^2.
    double inertia_factor() const { return particles.shape == Shape::Disk ? 0.5 : 0.4; }
    // Volume of a particle of radius r: sphere 4/3 pi r^3; a disk is a cylinder
    // of length 2r seen end-on (2 pi r^3).
    double volume(double r) const;
    // The step the integrator takes: dt / substeps.
    double step_dt() const { return integrator.dt / integrator.substeps; }
    // The threshold below which normal impacts are perfectly inelastic.
    double resolved_rest_velocity() const;
    bool has_fluid() const { return fluid.density > 0.0; }
    // ---- groups and materials (physics.md 11.1) ----
    bool has_groups() const { return !groups.empty(); }
    // Populations: 0 is [particles], 1 + k the group k.
    int population_count() const { return 1 + static_cast<int>(groups.size()); }
    const ParticleParams& population(int g) const { return g == 0 ? particles : groups[g - 1].particles; }
    std::string population_name(int g) const { return g == 0 ? std::string(kParticlesGroup) : groups[g - 1].name; }
    // The population of a name ("particles" or "": [particles]); -1: none.
    int find_population(const std::string& name) const;
    // A population's own material, with its kind.
    Material material_of(int g) const;
    // The pair (a, b): a [[contact]] naming both, else the mean of the two
    // materials' e and f (the same as each when a == b).
    Material pair_material(int a, int b) const;
    static constexpr const char* kParticlesGroup = "particles";

    // e_w and f_w of a side or an obstacle: its own, else collision.wall_*.
    double restitution_of(const SideParams& side) const { return side.restitution.value_or(collision.wall_restitution); }
    double friction_of(const SideParams& side) const { return side.friction.value_or(collision.wall_friction); }
    double restitution_of(const WallParams& wall) const { return wall.restitution.value_or(collision.wall_restitution); }
    double friction_of(const WallParams& wall) const { return wall.friction.value_or(collision.wall_friction); }
};

// A fluid of physics.md 6.1 (about 20 C, 1 atm).
struct FluidPreset {
    const char* name;
    double density;    // kg/m^3
    double viscosity;  // Pa s
};
const std::vector<FluidPreset>& fluid_presets();
std::optional<FluidPreset> find_fluid_preset(const std::string& name);

// Enum <-> the strings scene files use: one table per enum, in scene.cpp.
template <class E>
struct EnumName {
    const char* name;
    E value;
};
template <class E>
const std::vector<EnumName<E>>& enum_names();

template <class E>
const char* to_string(E value) {
    for (const auto& entry : enum_names<E>())
        if (entry.value == value) return entry.name;
    return "?";
}

template <class E>
std::optional<E> enum_from_string(const std::string& name) {
    for (const auto& entry : enum_names<E>())
        if (name == entry.name) return entry.value;
    return std::nullopt;
}

// "a | b | c": the accepted names, for error messages.
template <class E>
std::string enum_choices() {
    std::string out;
    for (const auto& entry : enum_names<E>()) {
        if (!out.empty()) out += " | ";
        out += entry.name;
    }
    return out;
}

}  // namespace pb
