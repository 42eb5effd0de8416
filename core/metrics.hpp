// What a run measures (physics.md 1): the mean speed U = (1/N) sum |v_i|, the
// ratio Ubar = U / U(0), kinetic energies, and tau, the first time Ubar <= 0.2,
// interpolated linearly between the two steps that bracket it. With open
// boundaries N is the number present at each time: U(t) and U(0) may average
// over different particles, and U = 0 in an empty box.
#pragma once

#include "scene.hpp"
#include "energy_budget.hpp"
#include "state.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace pb {

struct Energies {
    double translational = 0.0;  // J, sum 1/2 m |v|^2
    double rotational = 0.0;     // J, sum 1/2 I omega^2
    double total() const { return translational + rotational; }
};

double mean_speed(const State& s, int threads = 1);  // m/s, the same for any thread count
Energies kinetic_energy(const State& s);
Vec2 total_momentum(const State& s);  // kg m/s
// Total angular momentum about the origin, sum I w + m (x cross v), kg m^2/s.
double angular_momentum(const State& s);

// One row of timeseries.csv.
struct Sample {
    double t = 0.0;             // s
    std::optional<double> ubar; // empty when U(0) = 0 (Ubar undefined)
    double u_avg = 0.0;         // m/s
    Energies kinetic;
    double potential = 0.0;     // J, gravity (with buoyancy)
    std::int64_t collisions = 0;  // pair impacts so far
    std::int64_t wall_hits = 0;   // wall impacts so far
    double max_overlap = 0.0;   // largest overlap in the interval, relative to the smaller radius
    double wall_work = 0.0;     // J, work the moving walls did so far (physics.md 10.2; 0 without)
    // open boundaries (physics.md 10.4): U and Ubar above are over the particles present
    std::int64_t n = 0;         // particles in the box now
    std::int64_t outflow = 0;   // particles discharged so far (recirculated ones included)
    std::int64_t inflow = 0;    // particles inserted so far (re-inserted ones included)
    // a flowing fluid (physics.md 12): the clustering index and the settling
    std::optional<double> strain_fraction;  // fraction of particles where strain dominates (Okubo-Weiss > 0)
    std::optional<double> settling_speed;   // m/s, mean velocity along g
    // [measure] (physics.md 11.2), over the output interval that ends here
    double pressure = 0.0;             // N/m: kinetic term plus the pair virial
    std::vector<double> wall_pressure; // N/m: left, right, floor, ceiling, then each [[wall]]
    double kT = 0.0;                   // J, fluctuation kinetic energy per particle
    std::optional<EnergyBudgetTerms> energy_budget;  // [measure] energy_budget (physics.md 11.3)
};

// Granular temperature (physics.md 11.2): kT = (1/N) sum 1/2 m |v - u|^2,
// u the centre-of-mass velocity; 0 for an empty state.
// The centre-of-mass velocity sum m v / sum m (zero without mass).
Vec2 centre_of_mass_velocity(const State& s);
double granular_temperature(const State& s);

// One population's statistics (physics.md 11.2): its count, mean height
// (mean y, m), mean speed (m/s) and kT about its own centre-of-mass velocity.
struct GroupStatistics {
    std::int64_t count = 0;
    double mean_height = 0.0, mean_speed = 0.0, kT = 0.0;
};
// For populations 0 .. populations - 1 (State::group; all 0 when it is empty).
std::vector<GroupStatistics> group_statistics(const State& s, int populations);

// Watches Ubar step by step and records the first crossing of the threshold.
class TauTracker {
public:
    explicit TauTracker(double threshold = 0.2) : threshold_(threshold) {}
    // The scene's threshold and reference (run.ubar_reference).
    explicit TauTracker(const RunParams& run);
    // U(0) (or the fixed reference speed); Ubar is undefined (and tau never
    // reached) while the reference is zero.
    void start(double t0, double u_initial);
    // Ubar at the end of a step; returns true on the step that crosses.
    bool update(double t, double u_avg);
    bool defined() const { return u_initial_ > 0.0; }
    bool reached() const { return tau_.has_value(); }
    std::optional<double> tau() const { return tau_; }
    double u_initial() const { return u_initial_; }  // the reference speed U_ref (so far, for peak)
    // peak: U_ref follows the largest U, so U is needed at every step
    bool follows_peak() const { return reference_ == RunParams::UbarReference::Peak; }
    std::optional<double> ubar(double u_avg) const {
        if (!defined()) return std::nullopt;
        return u_avg / u_initial_;
    }
    double threshold() const { return threshold_; }

    // Everything the tracker carries from step to step (for checkpoints).
    struct Saved {
        double threshold, u_initial, t_prev, ubar_prev;
        std::optional<double> tau;
    };
    Saved save() const { return {threshold_, u_initial_, t_prev_, ubar_prev_, tau_}; }
    void restore(const Saved& s) {
        threshold_ = s.threshold;
        u_initial_ = s.u_initial;
        t_prev_ = s.t_prev;
        ubar_prev_ = s.ubar_prev;
        tau_ = s.tau;
    }

private:
    double threshold_;
    RunParams::UbarReference reference_ = RunParams::UbarReference::Initial;
    double fixed_speed_ = 0.0;
    double u_initial_ = 0.0;
    double t_prev_ = 0.0, ubar_prev_ = 1.0;
    std::optional<double> tau_;
};

}  // namespace pb
