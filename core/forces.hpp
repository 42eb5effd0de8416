// The smooth forces of physics.md 5: gravity, buoyancy, added mass, drag
// (quadratic or Schiller-Naumann), Magnus lift and spin drag. In a still fluid
// the relative velocity is the particle velocity; in a flowing one
// (physics.md 12) every fluid force takes the velocity relative to the local
// fluid, the spin relative to half its vorticity, and buoyancy and added mass
// bring in the fluid's acceleration Du/Dt (Maxey-Riley without the Basset and
// Faxen terms). The still fluid keeps its own code path. Drag is integrated
// with an exponential update, exact for linear drag (physics.md 7.1): stable
// and free of sign flips at any dt.
#pragma once

#include "flow_field.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <vector>

namespace pb {

// Per-particle constants of the force model, derived once from the scene and
// the radii and masses; rebuilt when either changes.
class ForceModel {
public:
    void build(const Scene& scene, const State& state);
    void set_threads(int threads) { threads_ = threads; }

    bool any_translational() const { return has_gravity_ || has_drag_ || has_lift_ || has_flow_; }
    bool has_flow() const { return has_flow_; }
    const FlowField& flow() const { return flow_; }
    bool has_gravity() const { return has_gravity_; }
    bool has_drag() const { return has_drag_; }
    bool has_lift() const { return has_lift_; }
    bool has_spin_drag() const { return has_spin_drag_; }
    bool changes_spin() const { return has_spin_drag_; }
    // Gravity, and the mass it pulls on particle i (m, less the displaced fluid's with buoyancy), as
    // in potential_energy (for the energy budget).
    const Vec2& gravity() const { return gravity_; }
    double gravity_mass(const State& s, std::size_t i) const {
        return gravity_mass_.empty() ? s.mass[i] : gravity_mass_[i];
    }

    // Velocity update over h with the drag rate frozen at the start (first order).
    // A flowing fluid is taken at the positions and the time t (default: s.time)
    // and held over the kick.
    void kick(State& s, double h) const { kick(s, h, s.time); }
    void kick(State& s, double h, double t) const;
    // Velocity update over h with the drag rate and lift taken at the midpoint
    // of the kick (second order, for velocity Verlet).
    void kick_midpoint(State& s, double h) const { kick_midpoint(s, h, s.time); }
    void kick_midpoint(State& s, double h, double t) const;
    // Spin drag over h: exact exponential decay of omega (Stokes torque). In a
    // flowing fluid the kicks do it instead, towards half the local vorticity
    // (one flow evaluation per particle and kick), and this does nothing.
    void spin_decay(State& s, double h) const;

    // Acceleration from forces other than drag, and the drag rate beta
    // (F_D = -m_eff beta v), for particle i at velocity v: exposed for tests.
    Vec2 other_acceleration(const State& s, std::size_t i, const Vec2& v) const;
    double drag_rate(std::size_t i, const Vec2& v) const;

    std::size_t memory_bytes() const;

    // Potential energy of gravity (with buoyancy), J, zero at y = 0 for g along -y.
    double potential_energy(const State& s) const;

private:
    // the kicks with drag or lift (still fluid), and one particle's given its drag rate beta at v
    void kick_with_drag(State& s, double h, bool midpoint) const;
    void kick_one(State& s, std::size_t i, double beta, double h, bool midpoint) const;
    void kick_in_flow(State& s, double h, bool midpoint, double t) const;
    // What a flowing kick prepares for a particle, a block of them at a time
    // (forces.cpp)
    struct FlowKick;
    void kick_one_in_flow(State& s, std::size_t i, const FlowKick& in, double h, bool midpoint) const;
    // Magnus lift acceleration for spin (relative to the fluid) and relative velocity w.
    Vec2 lift_acceleration(std::size_t i, double spin, const Vec2& w) const;

    int threads_ = 1;
    bool has_gravity_ = false, has_drag_ = false, has_lift_ = false, has_spin_drag_ = false;
    bool uniform_gravity_ = true;  // every particle feels exactly g (no buoyancy, no added mass)
    DragModel drag_ = DragModel::Off;
    Vec2 gravity_ = Vec2::Zero();
    double lift_coefficient_max_ = 0.4;
    bool has_flow_ = false;
    FlowField flow_;

    std::vector<Vec2> gravity_accel_;     // (N x 2) m/s^2: (m - rho_f V) g / m_eff
    std::vector<double> gravity_mass_;    // (N) kg: m - rho_f V (buoyancy), for the potential energy
    std::vector<double> quadratic_k_;     // (N) 1/m: beta = k |v|, k = rho_f C_D A / (2 m_eff)
    std::vector<double> stokes_rate_;     // (N) 1/s: 3 pi mu d / m_eff
    std::vector<double> reynolds_per_speed_;  // (N) s/m: rho_f d / mu
    std::vector<double> lift_k_;          // (N): rho_f A / (2 m_eff), with d for the spin ratio
    std::vector<double> diameter_;        // (N) m
    std::vector<double> spin_decay_rate_; // (N) 1/s: 8 pi mu r^3 / I
    // (N) e^(-spin_decay_rate h) for the kick of h last asked for (prepare_spin_decay)
    void prepare_spin_decay(double h) const;
    mutable std::vector<double> spin_decay_;
    mutable double spin_decay_h_ = 0.0;
    std::vector<double> fluid_accel_k_;   // (N): (1 [buoyancy] + C_A [added mass]) rho_f V / m_eff, flows only
};

// Schiller-Naumann correction phi(Re) = C_D Re / 24 (physics.md 5.1).
double schiller_naumann_phi(double reynolds);

}  // namespace pb
