#include "forces.hpp"

#include "det_math.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace pb {

namespace {
constexpr double kPi = 3.14159265358979323846;

// v(h) for dv/dt = a - beta v with a and beta held fixed: v decay + a step,
// exact, and v + a h when beta = 0. (1 - e^-z)/z is written with expm1 so
// small z loses nothing; e^-z and expm1(-z) share one argument reduction
// (det_math).
struct ExponentialStep {
    double decay, step;  // e^-z and h (1 - e^-z)/z, z = beta h
    Vec2 operator()(const Vec2& v, const Vec2& a) const { return v * decay + a * step; }
};
inline ExponentialStep exponential_step(double beta, double h) {
    const double z = beta * h;
    double decay, em1;
    dmath::exp_expm1(-z, decay, em1);
    const double phi1 = z > 0.0 ? -em1 / z : 1.0;
    return {decay, h * phi1};
}
inline Vec2 exponential_update(const Vec2& v, const Vec2& a, double beta, double h) {
    return exponential_step(beta, h)(v, a);
}

// The particles in blocks of 16, each stage(i, prepared) run over a block's
// particles before the next stage starts; the last stage applies the update.
// Each particle's update is a long chain of dependent steps (the flow, the
// drag law's pow, the exponential); the stages of a block's particles are
// independent of one another, so the processor overlaps them instead of
// waiting on one chain at a time. The operations per particle are the same
// as one at a time: the same bits.
// A stage may also take the block at once, stage(first, count, prepared),
// where its work is cheaper for several particles together.
constexpr std::size_t kBlock = 16;  // particles a block of in_blocks
template <class Prepared, class... Stages>
void in_blocks(std::size_t n, int threads, Stages&&... stages) {
    parallel_ranges(n, threads, [&](std::size_t begin, std::size_t end, int) {
        Prepared prepared[kBlock];
        for (std::size_t first = begin; first < end; first += kBlock) {
            const std::size_t count = std::min(kBlock, end - first);
            auto over_block = [&](auto& stage) {
                if constexpr (std::is_invocable_v<decltype(stage), std::size_t, std::size_t, Prepared*>)
                    stage(first, count, prepared);
                else
                    for (std::size_t k = 0; k < count; ++k) stage(first + k, prepared[k]);
            };
            (over_block(stages), ...);
        }
    });
}

}  // namespace

// the flow at the particle, the drag rate at its relative velocity and (a
// full kick) the exponential step over h
struct ForceModel::FlowKick {
    FlowSample flow;
    double beta;
    ExponentialStep step;
};

double schiller_naumann_phi(double reynolds) {
    return reynolds <= 1000.0 ? 1.0 + 0.15 * dmath::pow(reynolds, 0.687) : 0.44 * reynolds / 24.0;
}

void ForceModel::build(const Scene& scene, const State& s) {
    const auto& fl = scene.fluid;
    const std::size_t n = s.size();
    gravity_ = scene.forces.gravity;
    has_gravity_ = gravity_.squaredNorm() > 0.0;
    const bool fluid = fl.density > 0.0;
    drag_ = fluid ? fl.drag : DragModel::Off;
    has_drag_ = drag_ != DragModel::Off;
    has_lift_ = fluid && fl.lift == LiftModel::Magnus;
    has_spin_drag_ = fluid && fl.spin_drag && fl.viscosity > 0.0;
    lift_coefficient_max_ = fl.lift_coefficient_max;
    const bool buoyancy = fluid && fl.buoyancy;
    const bool added_mass = fluid && fl.added_mass;
    uniform_gravity_ = !buoyancy && !added_mass;
    has_flow_ = fluid && fl.flow != FlowKind::Still;
    flow_ = has_flow_ ? FlowField(scene) : FlowField();

    // per-particle gravity only where buoyancy or added mass make it differ
    const bool per_particle_gravity = has_gravity_ && !uniform_gravity_;
    gravity_accel_.assign(per_particle_gravity ? n : 0, Vec2::Zero());
    gravity_mass_.assign(per_particle_gravity ? n : 0, 0.0);
    quadratic_k_.assign(has_drag_ && drag_ == DragModel::Quadratic ? n : 0, 0.0);
    stokes_rate_.assign(has_drag_ && drag_ == DragModel::SchillerNaumann ? n : 0, 0.0);
    reynolds_per_speed_.assign(stokes_rate_.size(), 0.0);
    lift_k_.assign(has_lift_ ? n : 0, 0.0);
    diameter_.assign(has_lift_ ? n : 0, 0.0);
    spin_decay_rate_.assign(has_spin_drag_ ? n : 0, 0.0);
    spin_decay_.clear();  // rates may have changed: the factors are computed again
    // the pressure gradient (buoyancy's partner) and the added mass carry the fluid's acceleration
    const double fluid_accel_factor = (buoyancy ? 1.0 : 0.0) + (added_mass ? fl.added_mass_coefficient : 0.0);
    fluid_accel_k_.assign(has_flow_ && fluid_accel_factor > 0.0 ? n : 0, 0.0);

    for (std::size_t i = 0; i < n; ++i) {
        const double r = s.radius[i], d = 2.0 * r, m = s.mass[i];
        const double V = scene.volume(r), A = kPi * r * r;
        const double displaced = fluid ? fl.density * V : 0.0;  // kg of fluid displaced
        const double m_eff = m + (added_mass ? fl.added_mass_coefficient * displaced : 0.0);
        if (per_particle_gravity) {
            gravity_mass_[i] = m - (buoyancy ? displaced : 0.0);
            gravity_accel_[i] = gravity_ * (gravity_mass_[i] / m_eff);
        }
        if (!quadratic_k_.empty()) quadratic_k_[i] = fl.density * fl.drag_coefficient * A / (2.0 * m_eff);
        if (!stokes_rate_.empty()) {
            stokes_rate_[i] = 3.0 * kPi * fl.viscosity * d / m_eff;
            reynolds_per_speed_[i] = fl.density * d / fl.viscosity;
        }
        if (has_lift_) {
            lift_k_[i] = fl.density * A / (2.0 * m_eff);
            diameter_[i] = d;
        }
        if (has_spin_drag_) spin_decay_rate_[i] = 8.0 * kPi * fl.viscosity * r * r * r * s.inv_inertia[i];
        if (!fluid_accel_k_.empty()) fluid_accel_k_[i] = fluid_accel_factor * displaced / m_eff;
    }
}

double ForceModel::drag_rate(std::size_t i, const Vec2& v) const {
    switch (drag_) {
        case DragModel::Quadratic: return quadratic_k_[i] * v.norm();
        case DragModel::SchillerNaumann:
            return stokes_rate_[i] * schiller_naumann_phi(reynolds_per_speed_[i] * v.norm());
        case DragModel::Off: break;
    }
    return 0.0;
}

Vec2 ForceModel::lift_acceleration(std::size_t i, double spin, const Vec2& v) const {
    // F_L = 1/2 rho_f A min(d|w|, C_L,max |v|) sign(w) (z x v): Rubinow-Keller
    // pi r^3 rho_f w (z x v) while the spin ratio d|w|/|v| is below C_L,max.
    const double lift = std::min(diameter_[i] * std::abs(spin), lift_coefficient_max_ * v.norm());
    const double sign = spin > 0.0 ? 1.0 : (spin < 0.0 ? -1.0 : 0.0);
    return (lift_k_[i] * lift * sign) * Vec2(-v.y(), v.x());
}

Vec2 ForceModel::other_acceleration(const State& s, std::size_t i, const Vec2& v) const {
    Vec2 a = gravity_accel_.empty() ? gravity_ : gravity_accel_[i];
    if (has_lift_) a += lift_acceleration(i, s.omega[i], v);
    return a;
}

__attribute__((always_inline)) inline void ForceModel::kick_one_in_flow(State& s, std::size_t i, const FlowKick& in,
                                                                       double h, bool midpoint) const {
    // physics.md 12: the same update on the velocity relative to the fluid,
    // w = v - u(x, t), with u held over the kick (exact for Stokes drag in a
    // flow steady at the particle's position); in.beta is the drag rate at w
    const FlowSample& f = in.flow;
    const double spin = s.omega[i] - 0.5 * f.vorticity;
    Vec2 base = gravity_accel_.empty() ? gravity_ : gravity_accel_[i];
    if (!fluid_accel_k_.empty()) base += fluid_accel_k_[i] * f.material_acceleration;
    const Vec2 w = s.velocity[i] - f.u;
    Vec2 a = has_lift_ ? base + lift_acceleration(i, spin, w) : base;
    if (midpoint && (has_drag_ || has_lift_)) {
        const Vec2 w_mid = exponential_update(w, a, in.beta, 0.5 * h);
        if (has_lift_) a = base + lift_acceleration(i, spin, w_mid);
        const double beta = has_drag_ ? drag_rate(i, w_mid) : 0.0;
        s.velocity[i] = f.u + exponential_update(w, a, beta, h);
    } else {
        s.velocity[i] = f.u + in.step(w, a);
    }
    // spin drag in the same pass, over the kick's duration, towards half the
    // vorticity here (one flow evaluation per particle and kick; velocity
    // Verlet's two half kicks make it a symmetric splitting)
    if (has_spin_drag_) {
        const double spin_fluid = 0.5 * f.vorticity;
        s.omega[i] = spin_fluid + (s.omega[i] - spin_fluid) * spin_decay_[i];
    }
}

void ForceModel::kick_in_flow(State& s, double h, bool midpoint, double t) const {
    if (has_spin_drag_) prepare_spin_decay(h);
    const bool full_step = !(midpoint && (has_drag_ || has_lift_));
    in_blocks<FlowKick>(
        s.size(), threads_,
        [&](std::size_t first, std::size_t count, FlowKick* block) {
            FlowSample flow[kBlock];
            flow_.sample(&s.position[first], count, t, flow);
            for (std::size_t k = 0; k < count; ++k) block[k].flow = flow[k];
        },
        [&](std::size_t i, FlowKick& in) {
            in.beta = has_drag_ ? drag_rate(i, s.velocity[i] - in.flow.u) : 0.0;
        },
        [&](std::size_t, FlowKick& in) {
            if (full_step) in.step = exponential_step(in.beta, h);
        },
        [&](std::size_t i, const FlowKick& in) { kick_one_in_flow(s, i, in, h, midpoint); });
}

__attribute__((always_inline)) inline void ForceModel::kick_one(State& s, std::size_t i, double beta, double h,
                                                               bool midpoint) const {
    // beta: the drag rate at the particle's velocity (kick_with_drag computes it)
    const Vec2 v = s.velocity[i];
    Vec2 a = other_acceleration(s, i, v);
    if (midpoint) {
        const Vec2 v_mid = exponential_update(v, a, beta, 0.5 * h);
        a = other_acceleration(s, i, v_mid);
        beta = has_drag_ ? drag_rate(i, v_mid) : 0.0;
    }
    s.velocity[i] = exponential_update(v, a, beta, h);
}

void ForceModel::kick_with_drag(State& s, double h, bool midpoint) const {
    in_blocks<double>(
        s.size(), threads_, [&](std::size_t i, double& beta) { beta = has_drag_ ? drag_rate(i, s.velocity[i]) : 0.0; },
        [&](std::size_t i, double beta) { kick_one(s, i, beta, h, midpoint); });
}

void ForceModel::kick(State& s, double h, double t) const {
    const std::size_t n = s.size();
    if (has_flow_) return kick_in_flow(s, h, false, t);
    if (!has_drag_ && !has_lift_) {
        if (!has_gravity_) return;
        if (uniform_gravity_) {
            const Vec2 dv = gravity_ * h;
            parallel_for(n, threads_, [&](std::size_t i) { s.velocity[i] += dv; });
        } else {
            parallel_for(n, threads_, [&](std::size_t i) { s.velocity[i] += gravity_accel_[i] * h; });
        }
        return;
    }
    kick_with_drag(s, h, false);
}

void ForceModel::kick_midpoint(State& s, double h, double t) const {
    if (has_flow_) return kick_in_flow(s, h, true, t);
    // constant accelerations: the midpoint rule is the plain kick
    if (!has_drag_ && !has_lift_) return kick(s, h, t);
    kick_with_drag(s, h, true);
}

void ForceModel::spin_decay(State& s, double h) const {
    // in a flowing fluid the kicks relax the spin (kick_one_in_flow)
    if (!has_spin_drag_ || has_flow_) return;
    prepare_spin_decay(h);
    parallel_for(s.size(), threads_, [&](std::size_t i) { s.omega[i] *= spin_decay_[i]; });
}

void ForceModel::prepare_spin_decay(double h) const {
    // e^(-rate h) over a kick of h, computed again only when h changes (a run
    // kicks with the same one or two h at every step)
    if (spin_decay_.size() == spin_decay_rate_.size() && spin_decay_h_ == h) return;
    spin_decay_.resize(spin_decay_rate_.size());
    for (std::size_t i = 0; i < spin_decay_.size(); ++i) spin_decay_[i] = dmath::exp(-spin_decay_rate_[i] * h);
    spin_decay_h_ = h;
}

std::size_t ForceModel::memory_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(gravity_accel_) + bytes(gravity_mass_) + bytes(quadratic_k_) + bytes(stokes_rate_) +
           bytes(reynolds_per_speed_) + bytes(lift_k_) + bytes(diameter_) + bytes(spin_decay_rate_) + bytes(spin_decay_) +
           bytes(fluid_accel_k_);
}

double ForceModel::potential_energy(const State& s) const {
    if (!has_gravity_) return 0.0;
    double pe = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
        pe -= (gravity_mass_.empty() ? s.mass[i] : gravity_mass_[i]) * gravity_.dot(s.position[i]);
    return pe;
}

}  // namespace pb
