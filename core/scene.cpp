#include "scene.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double Scene::volume(double r) const {
    return particles.shape == Shape::Disk ? 2.0 * kPi * r * r * r
                                          : (4.0 / 3.0) * kPi * r * r * r;
}

double Scene::resolved_rest_velocity() const {
    if (collision.rest_velocity >= 0.0) return collision.rest_velocity;
    // A resting contact gains |g| dt of approach speed per step; a few times
    // that separates "resting" from "impact" (physics.md 7.3).
    return 4.0 * forces.gravity.norm() * step_dt();
}

double ParticleParams::smallest_radius() const {
    switch (distribution()) {
        case SizeDistribution::Uniform: return radius_min;
        case SizeDistribution::Discrete: {
            double r = radii.empty() ? radius : radii.front();
            for (std::size_t k = 0; k < radii.size(); ++k)
                if (k < fractions.size() && fractions[k] > 0.0) r = std::min(r, radii[k]);
            return r;
        }
        case SizeDistribution::Lognormal: return lognormal_min();
        case SizeDistribution::Single: break;
    }
    return radius;
}

double ParticleParams::largest_radius() const {
    switch (distribution()) {
        case SizeDistribution::Uniform: return radius_max;
        case SizeDistribution::Discrete: {
            double r = radii.empty() ? radius : 0.0;
            for (std::size_t k = 0; k < radii.size(); ++k)
                if (k < fractions.size() && fractions[k] > 0.0) r = std::max(r, radii[k]);
            return r;
        }
        case SizeDistribution::Lognormal: return lognormal_max();
        case SizeDistribution::Single: break;
    }
    return radius;
}

std::vector<double> ParticleParams::number_fractions() const {
    std::vector<double> n(radii.size(), 0.0);
    double total = 0.0;
    for (std::size_t k = 0; k < n.size() && k < fractions.size(); ++k) {
        const double r = radii[k];
        n[k] = fraction_by == FractionBy::Mass ? fractions[k] / (r * r * r) : fractions[k];
        total += n[k];
    }
    if (total > 0.0)
        for (double& x : n) x /= total;
    return n;
}

int Scene::find_population(const std::string& name) const {
    if (name.empty() || name == kParticlesGroup) return 0;
    for (std::size_t k = 0; k < groups.size(); ++k)
        if (groups[k].name == name) return static_cast<int>(k) + 1;
    return -1;
}

Material Scene::material_of(int g) const {
    if (g == 0) return {collision.restitution, collision.friction};
    const GroupParams& group = groups[g - 1];
    return {group.restitution.value_or(collision.restitution), group.friction.value_or(collision.friction)};
}

Material Scene::pair_material(int a, int b) const {
    const Material ma = material_of(a), mb = material_of(b);
    // unlisted pairs: the mean of the two materials (physics.md 11.1)
    Material m{0.5 * (ma.restitution + mb.restitution), 0.5 * (ma.friction + mb.friction)};
    if (a == b) m = ma;
    for (const ContactParams& c : contacts) {
        if (c.groups.size() != 2) continue;
        const int x = find_population(c.groups[0]), y = find_population(c.groups[1]);
        if ((x == a && y == b) || (x == b && y == a)) {
            if (c.restitution) m.restitution = *c.restitution;
            if (c.friction) m.friction = *c.friction;
        }
    }
    return m;
}

const std::vector<FluidPreset>& fluid_presets() {
    // physics.md 6.1; "none" is vacuum (no fluid forces at all).
    static const std::vector<FluidPreset> presets = {
        {"none", 0.0, 0.0},
        {"air", 1.204, 1.81e-5},
        {"water", 998.2, 1.002e-3},
        {"glycerol", 1261.0, 1.41},
        {"corn-syrup", 1380.0, 2.5},
        {"molasses", 1450.0, 7.0},
    };
    return presets;
}

std::optional<FluidPreset> find_fluid_preset(const std::string& name) {
    for (const auto& p : fluid_presets())
        if (name == p.name) return p;
    return std::nullopt;
}

namespace {

// The names of each enum as scene files write them, in the key reference's order.
using std::vector;
vector<EnumName<Boundary>> names_of(Boundary) {
    return {{"walls", Boundary::Walls}, {"periodic", Boundary::Periodic}, {"lees-edwards", Boundary::LeesEdwards}};
}
vector<EnumName<SideKind>> names_of(SideKind) {
    return {{"wall", SideKind::Wall}, {"open", SideKind::Open}, {"periodic", SideKind::Periodic}};
}
vector<EnumName<WallShape>> names_of(WallShape) {
    return {{"segment", WallShape::Segment}, {"polyline", WallShape::Polyline}, {"polygon", WallShape::Polygon}};
}
vector<EnumName<WallModel>> names_of(WallModel) { return {{"crowe", WallModel::Crowe}, {"report", WallModel::Report}}; }
vector<EnumName<Shape>> names_of(Shape) { return {{"sphere", Shape::Sphere}, {"disk", Shape::Disk}}; }
vector<EnumName<Layout>> names_of(Layout) { return {{"grid", Layout::Grid}, {"random", Layout::Random}}; }
vector<EnumName<VelocityDistribution>> names_of(VelocityDistribution) {
    return {{"uniform", VelocityDistribution::Uniform}, {"maxwell", VelocityDistribution::Maxwell}};
}
vector<EnumName<CollisionModel>> names_of(CollisionModel) {
    return {{"crowe", CollisionModel::Crowe}, {"report-original", CollisionModel::ReportOriginal}};
}
vector<EnumName<DragModel>> names_of(DragModel) {
    return {{"off", DragModel::Off}, {"quadratic", DragModel::Quadratic},
            {"schiller-naumann", DragModel::SchillerNaumann}};
}
vector<EnumName<LiftModel>> names_of(LiftModel) { return {{"off", LiftModel::Off}, {"magnus", LiftModel::Magnus}}; }
vector<EnumName<SizeDistribution>> names_of(SizeDistribution) {
    return {{"single", SizeDistribution::Single}, {"uniform", SizeDistribution::Uniform},
            {"discrete", SizeDistribution::Discrete}, {"lognormal", SizeDistribution::Lognormal}};
}
vector<EnumName<FractionBy>> names_of(FractionBy) { return {{"number", FractionBy::Number}, {"mass", FractionBy::Mass}}; }
vector<EnumName<Integrator>> names_of(Integrator) {
    return {{"euler", Integrator::Euler}, {"symplectic-euler", Integrator::SymplecticEuler},
            {"velocity-verlet", Integrator::VelocityVerlet}, {"event-driven", Integrator::EventDriven}};
}
vector<EnumName<FlowKind>> names_of(FlowKind) {
    return {{"still", FlowKind::Still},           {"uniform", FlowKind::Uniform},
            {"shear", FlowKind::Shear},           {"taylor-green", FlowKind::TaylorGreen},
            {"poiseuille", FlowKind::Poiseuille}, {"file", FlowKind::File}};
}

}  // namespace

template <class E>
const std::vector<EnumName<E>>& enum_names() {
    static const std::vector<EnumName<E>> table = names_of(E{});
    return table;
}

// the scene's enums: the only ones enum_names knows
template const std::vector<EnumName<Boundary>>& enum_names<Boundary>();
template const std::vector<EnumName<SideKind>>& enum_names<SideKind>();
template const std::vector<EnumName<WallShape>>& enum_names<WallShape>();
template const std::vector<EnumName<WallModel>>& enum_names<WallModel>();
template const std::vector<EnumName<Shape>>& enum_names<Shape>();
template const std::vector<EnumName<Layout>>& enum_names<Layout>();
template const std::vector<EnumName<VelocityDistribution>>& enum_names<VelocityDistribution>();
template const std::vector<EnumName<CollisionModel>>& enum_names<CollisionModel>();
template const std::vector<EnumName<DragModel>>& enum_names<DragModel>();
template const std::vector<EnumName<LiftModel>>& enum_names<LiftModel>();
template const std::vector<EnumName<Integrator>>& enum_names<Integrator>();
template const std::vector<EnumName<FlowKind>>& enum_names<FlowKind>();
template const std::vector<EnumName<SizeDistribution>>& enum_names<SizeDistribution>();
template const std::vector<EnumName<FractionBy>>& enum_names<FractionBy>();

}  // namespace pb
