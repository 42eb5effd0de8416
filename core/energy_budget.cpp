#include "energy_budget.hpp"

#include "boundary.hpp"
#include "forces.hpp"

namespace pb {

namespace {
using Real = long double;

Real kinetic(const State& s, std::size_t i) {
    return 0.5L * s.mass[i] * Real(s.velocity[i].squaredNorm()) + 0.5L * s.inertia[i] * Real(s.omega[i]) * s.omega[i];
}
// 1/2 m (|b|^2 - |a|^2) as 1/2 m (b - a) . (b + a): no cancellation of two large squares
Real kinetic_change(double m, const Vec2& a, const Vec2& b) {
    return 0.5L * m * (Real(b.x() - a.x()) * (Real(b.x()) + a.x()) + Real(b.y() - a.y()) * (Real(b.y()) + a.y()));
}
Real spin_change(double inertia, double a, double b) { return 0.5L * inertia * Real(b - a) * (Real(b) + a); }
}  // namespace

long double EnergyBudget::mechanical_energy(const State& s, const ForceModel& forces) {
    Real e = 0.0L;
    const Vec2& g = forces.gravity();
    for (std::size_t i = 0; i < s.size(); ++i)
        e += kinetic(s, i) - Real(forces.gravity_mass(s, i)) * (Real(g.x()) * s.position[i].x() + Real(g.y()) * s.position[i].y());
    return e;
}

void EnergyBudget::start(const State& s, const ForceModel& forces) {
    *this = EnergyBudget();
    energy_start_ = mechanical_energy(s, forces);
}

void EnergyBudget::before_kick(const State& s) {
    velocity_ = s.velocity;
    omega_ = s.omega;
}

void EnergyBudget::after_kick(const State& s, const ForceModel& forces, double t, double h, bool fluid) {
    // Per particle: the momentum change m Δv is gravity's impulse F_g h
    // (F_g = m_g g) plus the fluid's, I_f. With v̄ = (v + v')/2, ΔKE = m v̄ · Δv
    // exactly; gravity's share is F_g · v̄ h (exact for a constant force), and
    // the fluid's, v̄ · I_f, splits into the work of the flow u · I_f and the
    // loss (v̄ - u) · I_f against the relative motion (physics.md 11.3).
    const Vec2& g = forces.gravity();
    const bool flow = forces.has_flow();
    Real gravity_work = 0.0L, flow_work = 0.0L, fluid_change = 0.0L;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Real change = kinetic_change(s.mass[i], velocity_[i], s.velocity[i]);
        const Real spin = spin_change(s.inertia[i], omega_[i], s.omega[i]);
        if (!fluid) {  // the kick is gravity alone (and spins do not change)
            gravity_work += change + spin;
            continue;
        }
        const Vec2 force_g = g * forces.gravity_mass(s, i);
        const Vec2 mean_v = 0.5 * (velocity_[i] + s.velocity[i]);
        const Real w_g = Real(h) * (Real(force_g.x()) * mean_v.x() + Real(force_g.y()) * mean_v.y());
        gravity_work += w_g;
        fluid_change += change - w_g + spin;
        if (flow) {
            FlowSample f;  // the fluid as the kick saw it
            forces.flow().sample(&s.position[i], 1, t, &f);
            const Vec2 impulse = s.mass[i] * (s.velocity[i] - velocity_[i]) - force_g * h;
            flow_work += Real(f.u.x()) * impulse.x() + Real(f.u.y()) * impulse.y() +
                         0.5L * f.vorticity * s.inertia[i] * Real(s.omega[i] - omega_[i]);
        }
    }
    e_numerical_ += gravity_work;
    w_fluid_ += flow_work;
    d_fluid_ += flow_work - fluid_change;
}

void EnergyBudget::add_velocity_change(const State& s, long double& to) const {
    for (std::size_t i = 0; i < s.size(); ++i)
        to += kinetic_change(s.mass[i], velocity_[i], s.velocity[i]) + spin_change(s.inertia[i], omega_[i], s.omega[i]);
}

void EnergyBudget::before_contacts(const State& s, double wall_work) {
    before_kick(s);
    wall_work_before_ = wall_work;
    shear_work_ = 0.0;
}

void EnergyBudget::after_contacts(const State& s, double wall_work) {
    Real change = 0.0L;
    add_velocity_change(s, change);
    const Real work = Real(wall_work - wall_work_before_) + shear_work_;
    w_walls_ += work;
    d_impacts_ += work - change;
    shear_work_ = 0.0;
}

void EnergyBudget::before_wrap(const State& s) { before_kick(s); }

void EnergyBudget::after_wrap(const State& s) { add_velocity_change(s, w_walls_); }

void EnergyBudget::begin_motion(const State& s) { position_ = s.position; }

void EnergyBudget::end_motion(const State& s, const ForceModel& forces, const BoundaryModel& boundary) {
    if (!forces.has_gravity()) return;
    const Vec2& g = forces.gravity();
    Real continuous = 0.0L, jumps = 0.0L;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2 moved = s.position[i] - position_[i];
        const Vec2 path = boundary.min_image(moved);
        const Real m_g = forces.gravity_mass(s, i);
        continuous -= m_g * (Real(g.x()) * path.x() + Real(g.y()) * path.y());
        jumps -= m_g * (Real(g.x()) * (Real(moved.x()) - path.x()) + Real(g.y()) * (Real(moved.y()) - path.y()));
    }
    e_numerical_ += continuous;
    e_boundary_ += jumps;
}

void EnergyBudget::before_exchange(const State& s, const ForceModel& forces) {
    exchange_before_ = mechanical_energy(s, forces);
}

void EnergyBudget::after_exchange(const State& s, const ForceModel& forces, bool is_impact) {
    const Real change = mechanical_energy(s, forces) - exchange_before_;
    if (is_impact) d_impacts_ -= change;
    else e_boundary_ += change;
}

EnergyBudgetTotals EnergyBudget::totals() const {
    return {energy_start_, w_walls_, w_fluid_, d_fluid_, d_impacts_, e_numerical_, e_boundary_};
}

void EnergyBudget::resume(const EnergyBudgetTotals& t) {
    *this = EnergyBudget();
    energy_start_ = t.energy_start;
    w_walls_ = t.w_walls;
    w_fluid_ = t.w_fluid;
    d_fluid_ = t.d_fluid;
    d_impacts_ = t.d_impacts;
    e_numerical_ = t.e_numerical;
    e_boundary_ = t.e_boundary;
}

EnergyBudgetTerms EnergyBudget::terms(const State& s, const ForceModel& forces) const {
    EnergyBudgetTerms t;
    t.w_walls = double(w_walls_);
    t.w_fluid = double(w_fluid_);
    t.d_fluid = double(d_fluid_);
    t.d_impacts = double(d_impacts_);
    t.e_numerical = double(e_numerical_);
    t.e_boundary = double(e_boundary_);
    t.residual = double(mechanical_energy(s, forces) - energy_start_ - w_walls_ - w_fluid_ + d_impacts_ + d_fluid_ -
                        e_numerical_ - e_boundary_);
    return t;
}

}  // namespace pb
