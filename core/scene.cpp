#include "scene.hpp"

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

template <>
const std::vector<EnumName<Boundary>>& enum_names<Boundary>() {
    static const std::vector<EnumName<Boundary>> t = {{"walls", Boundary::Walls},
                                                      {"periodic", Boundary::Periodic}};
    return t;
}
template <>
const std::vector<EnumName<WallModel>>& enum_names<WallModel>() {
    static const std::vector<EnumName<WallModel>> t = {{"crowe", WallModel::Crowe},
                                                       {"report", WallModel::Report}};
    return t;
}
template <>
const std::vector<EnumName<Shape>>& enum_names<Shape>() {
    static const std::vector<EnumName<Shape>> t = {{"sphere", Shape::Sphere}, {"disk", Shape::Disk}};
    return t;
}
template <>
const std::vector<EnumName<Layout>>& enum_names<Layout>() {
    static const std::vector<EnumName<Layout>> t = {{"grid", Layout::Grid}, {"random", Layout::Random}};
    return t;
}
template <>
const std::vector<EnumName<VelocityDistribution>>& enum_names<VelocityDistribution>() {
    static const std::vector<EnumName<VelocityDistribution>> t = {
        {"uniform", VelocityDistribution::Uniform}, {"maxwell", VelocityDistribution::Maxwell}};
    return t;
}
template <>
const std::vector<EnumName<CollisionModel>>& enum_names<CollisionModel>() {
    static const std::vector<EnumName<CollisionModel>> t = {
        {"crowe", CollisionModel::Crowe}, {"report-original", CollisionModel::ReportOriginal}};
    return t;
}
template <>
const std::vector<EnumName<DragModel>>& enum_names<DragModel>() {
    static const std::vector<EnumName<DragModel>> t = {{"off", DragModel::Off},
                                                       {"quadratic", DragModel::Quadratic},
                                                       {"schiller-naumann", DragModel::SchillerNaumann}};
    return t;
}
template <>
const std::vector<EnumName<LiftModel>>& enum_names<LiftModel>() {
    static const std::vector<EnumName<LiftModel>> t = {{"off", LiftModel::Off}, {"magnus", LiftModel::Magnus}};
    return t;
}
template <>
const std::vector<EnumName<Integrator>>& enum_names<Integrator>() {
    static const std::vector<EnumName<Integrator>> t = {{"euler", Integrator::Euler},
                                                        {"symplectic-euler", Integrator::SymplecticEuler},
                                                        {"velocity-verlet", Integrator::VelocityVerlet},
                                                        {"event-driven", Integrator::EventDriven}};
    return t;
}

}  // namespace pb
