// [measure] energy_budget (physics.md 11.3): where the mechanical energy
// E = KE + PE of the particles goes, term by term. Each term is the energy
// change across the stage of a step that causes it, taken particle by
// particle from the velocities (and positions) saved before the stage, and
// summed in long double, so that the terms add up to E(t) - E(0) to rounding:
//
//   ΔKE + ΔPE = w_walls + w_fluid - d_impacts - d_fluid + e_numerical + e_boundary
//
// The Simulation calls the hooks around its stages only when the budget is
// on (a null pointer otherwise): a run without it runs the very same code.
#pragma once

#include "state.hpp"

#include <vector>

namespace pb {

class BoundaryModel;
class ForceModel;

// The terms, J, summed since the budget started (the start of the run, or a
// resume, or the last edit of the state).
struct EnergyBudgetTerms {
    double w_walls = 0.0;      // work of moving walls, belts and the Lees-Edwards images
    double w_fluid = 0.0;      // work of the fluid's motion on the particles, ∫ F_f · u dt (+ torque · ω_f/2)
    double d_fluid = 0.0;      // loss to the fluid, -∫ F_f · (v - u) dt (+ torque on the relative spin)
    double d_impacts = 0.0;    // kinetic energy lost in impacts with particles and walls (in the wall's frame)
    double e_numerical = 0.0;  // what the time discretisation adds: gravity's kick work + ΔPE of drift and position fixes
    double e_boundary = 0.0;   // carried in by inlets and out through outlets, and PE jumps of periodic wraps
    double residual = 0.0;     // ΔKE + ΔPE minus the sum of the terms: zero to rounding
};

// What the budget carries from step to step, exactly (long double): the
// energy it started from and the six running terms. A checkpoint saves them,
// so that a resumed run goes on with the same sums (the residual follows).
struct EnergyBudgetTotals {
    long double energy_start = 0.0L;
    long double w_walls = 0.0L, w_fluid = 0.0L, d_fluid = 0.0L, d_impacts = 0.0L, e_numerical = 0.0L,
                e_boundary = 0.0L;
};

class EnergyBudget {
public:
    // Starts the budget at the state's energy, all terms zero.
    void start(const State& s, const ForceModel& forces);

    // Around each velocity update by the smooth forces (a kick of duration h
    // at time t with the flow taken at the current positions; the spin decay
    // is a kick with h = 0): gravity's part goes to e_numerical, the fluid's
    // to w_fluid and d_fluid.
    void before_kick(const State& s);
    void after_kick(const State& s, const ForceModel& forces, double t, double h, bool fluid);
    // Around the contact passes; wall_work is Counters::total_wall_work()
    // (the impulses times the wall's surface velocity). d_impacts is the wall
    // work minus the change in kinetic energy.
    void before_contacts(const State& s, double wall_work);
    void after_contacts(const State& s, double wall_work);
    // The Lees-Edwards images' work in the contacts across the sheared edge,
    // added by the contact pass (where the image velocity is known).
    double* shear_work() { return &shear_work_; }
    // Around a periodic wrap with Lees-Edwards images: the velocity jump of a
    // particle that wraps is the images' work.
    void before_wrap(const State& s);
    void after_wrap(const State& s);
    // Around the motion of a sub-step (from its start to after the overlap
    // removal): the potential energy the positions gained, its periodic jumps
    // (the displacement against that through the nearest image) apart.
    void begin_motion(const State& s);
    void end_motion(const State& s, const ForceModel& forces, const BoundaryModel& boundary);
    // Around a stage that adds or removes particles, or changes E in a way
    // that is not a force (the event-driven step's impacts: is_impact).
    void before_exchange(const State& s, const ForceModel& forces);
    void after_exchange(const State& s, const ForceModel& forces, bool is_impact = false);

    // The running sums, between steps (checkpoints are taken there: the
    // per-stage copies of velocities and positions are not part of them).
    EnergyBudgetTotals totals() const;
    // Goes on from saved sums (a resume), as if the run had never stopped.
    void resume(const EnergyBudgetTotals& totals);

    // The terms now, with the residual against the state's energy.
    EnergyBudgetTerms terms(const State& s, const ForceModel& forces) const;
    // E = KE (translation and rotation) + PE, summed in long double.
    static long double mechanical_energy(const State& s, const ForceModel& forces);

private:
    void add_velocity_change(const State& s, long double& to) const;  // ΔKE since the saved velocities

    long double energy_start_ = 0.0L;
    long double w_walls_ = 0.0L, w_fluid_ = 0.0L, d_fluid_ = 0.0L, d_impacts_ = 0.0L, e_numerical_ = 0.0L,
                e_boundary_ = 0.0L;
    double wall_work_before_ = 0.0;
    double shear_work_ = 0.0;
    long double exchange_before_ = 0.0L;
    std::vector<Vec2> velocity_, position_;
    std::vector<double> omega_;
};

}  // namespace pb
