// [measure] fields and speed_histogram (physics.md 11.2): coarse-grained
// fields on a grid of cells, averaged over a window of samples, and the
// histogram of speeds against the 2D Maxwell-Boltzmann density. Core computes;
// studies/ writes the files.
#pragma once

#include "collision.hpp"
#include "state.hpp"

#include <vector>

namespace pb {

// One frame of fields on nx x ny cells (row-major, x fastest, cell (0, 0) at
// the box's lower left), averaged over the samples of a window.
struct FieldFrame {
    int nx = 0, ny = 0;
    double cell_width = 0.0, cell_height = 0.0;  // m
    double t_start = 0.0, t_end = 0.0;           // s: the samples' window
    int samples = 0;
    // per cell: number density (1/m^2), area fraction, mass-weighted mean
    // velocity (m/s), kT (J) about that velocity, and the pressure tensor
    // (N/m, positive in compression; kinetic plus collisional virial,
    // symmetrised): P_xx, P_xy, P_yy
    std::vector<double> number_density, area_fraction, vx, vy, kT, p_xx, p_xy, p_yy;
    std::size_t cells() const { return std::size_t(nx) * std::size_t(ny); }
};

// Sums samples into cells by the centre of each particle, and the pair
// impulses' virial (tallied by the contact passes into ImpulseTally::cells,
// ImpulseTally::configure_cells) over the time they were tallied.
class FieldAccumulator {
public:
    FieldAccumulator(int nx, int ny, double width, double height);
    // One sample: the state now, and the cell virial of the interval of
    // span seconds that ends now.
    void add(const State& s, const ImpulseTally& impulses, double span);
    bool empty() const { return samples_ == 0; }
    // The averages since the last frame (or the start), then starts again.
    FieldFrame take_frame(double t_end);

private:
    int nx_, ny_;
    double width_, height_;
    int samples_ = 0;
    double t_start_ = 0.0, t_last_ = 0.0, virial_span_ = 0.0;
    bool started_ = false;
    // per cell: count, area, mass, momentum, m v v (xx, xy, yy), virial (xx, xy, yy)
    std::vector<double> count_, area_, mass_, px_, py_, mvv_xx_, mvv_xy_, mvv_yy_, vir_xx_, vir_xy_, vir_yy_;
};

// Speeds in bins of equal width from 0 to the largest, with the 2D
// Maxwell-Boltzmann density p(v) = (m v/kT) exp(-m v^2/(2 kT)) at the bin
// centres for the given kT and mass.
struct SpeedHistogram {
    std::vector<double> lower, upper, centre;  // m/s
    std::vector<long long> count;
    std::vector<double> density;           // s/m: count / (total * width)
    std::vector<double> maxwell_boltzmann; // s/m
    double kT = 0.0, mass = 0.0;
};
SpeedHistogram speed_histogram(const std::vector<double>& speeds, double kT, double mass, int bins = 40);
// The speeds about the centre-of-mass velocity, |v_i - u| (the velocities
// kT is measured from).
void append_peculiar_speeds(const State& s, std::vector<double>& speeds);

}  // namespace pb
