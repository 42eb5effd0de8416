// The fluid's prescribed velocity field u(x, t) (physics.md 12, one-way
// coupling: the particles do not change it): uniform, linear shear, steady
// Taylor-Green cells, a Poiseuille channel, or a regular grid read from a CSV
// file (bilinear in space, linear in time). One evaluation gives everything
// the forces need at a point: u, its gradient, its rate at fixed position,
// and from these the vorticity and the acceleration along the fluid path
// Du/Dt = du/dt + (u . grad) u.
//
// Also the derived numbers a run reports: the particle response time, the
// flow's time scale, the Stokes number and the still-fluid terminal speed.
#pragma once

#include "scene.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pb {

// fluid.flow_file's contents: velocities on the nodes of an evenly spaced
// grid, at one or more times.
struct FlowGrid {
    std::string path;
    std::vector<double> x, y;  // node coordinates, ascending, evenly spaced, at least 2 each
    std::vector<double> t;     // frame times, ascending (one entry 0 without a t column)
    std::vector<Vec2> u;       // m/s, u[(k * ny + j) * nx + i] at (x[i], y[j], t[k])
    std::size_t nx() const { return x.size(); }
    std::size_t ny() const { return y.size(); }
};

// Reads a flow file: CSV rows x,y,ux,uy or x,y,ux,uy,t (a header row naming
// the columns, in any order, is optional; blank lines and lines starting with
// '#' are skipped). Every (x, y) of the grid exactly once per time, no NaN.
// Errors: SceneError "where: fluid.flow_file = "path": what; accepted ...".
std::shared_ptr<const FlowGrid> read_flow_grid(const std::string& path, const std::string& where);

// The fluid at one point and time.
struct FlowPoint {
    Vec2 u = Vec2::Zero();      // m/s
    Vec2 du_dx = Vec2::Zero();  // 1/s, d(ux, uy)/dx
    Vec2 du_dy = Vec2::Zero();  // 1/s, d(ux, uy)/dy
    Vec2 du_dt = Vec2::Zero();  // m/s^2 at fixed position (unsteady file flows)

    // omega_f = d uy/dx - d ux/dy (rad/s, counter-clockwise positive)
    double vorticity() const { return du_dx.y() - du_dy.x(); }
    // Du/Dt = du/dt + (u . grad) u, m/s^2
    Vec2 material_acceleration() const { return du_dt + du_dx * u.x() + du_dy * u.y(); }
    // Okubo-Weiss parameter s_n^2 + s_s^2 - omega_f^2 (1/s^2): > 0 where strain
    // dominates rotation (the clustering index counts particles there).
    double okubo_weiss() const {
        const double normal = du_dx.x() - du_dy.y(), shear = du_dx.y() + du_dy.x(), w = vorticity();
        return normal * normal + shear * shear - w * w;
    }
};

// What the fluid's forces need at a particle (physics.md 12): the velocity,
// the vorticity omega_f and the acceleration along the fluid path Du/Dt.
struct FlowSample {
    Vec2 u = Vec2::Zero();                      // m/s
    double vorticity = 0.0;                     // rad/s
    Vec2 material_acceleration = Vec2::Zero();  // m/s^2
};

class FlowField {
public:
    FlowField() = default;  // the still fluid
    // The scene's flow; a "file" flow needs fluid.flow_grid (read with the scene).
    explicit FlowField(const Scene& scene);

    FlowKind kind() const { return kind_; }
    bool still() const { return kind_ == FlowKind::Still; }
    FlowPoint at(const Vec2& x, double t) const;
    // u, omega_f and Du/Dt at the points x[0..count) at time t: at()'s values
    // to rounding. Taylor-Green's from the closed forms of its vorticity and
    // Du/Dt (fewer operations than through the gradient), its phases for all
    // the points through one call into det_math; the other flows through at().
    void sample(const Vec2* x, std::size_t count, double t, FlowSample* out) const;
    Vec2 velocity(const Vec2& x, double t) const { return at(x, t).u; }

private:
    FlowPoint grid_at(const Vec2& x, double t) const;

    FlowKind kind_ = FlowKind::Still;
    Vec2 uniform_ = Vec2::Zero();
    double shear_rate_ = 0.0, mid_height_ = 0.0;
    double speed_ = 0.0, kx_ = 0.0, ky_ = 0.0, height_ = 1.0;
    double turns_x_ = 0.0, turns_y_ = 0.0;  // Taylor-Green: cells per metre, k / (2 pi)
    std::array<double, 6> taylor_green_{};   // Taylor-Green: the six terms' constant factors (at)
    // Taylor-Green's omega_f = w sx sy and Du/Dt = (ax sx cx, ay sy cy) (sample)
    double tg_vorticity_ = 0.0, tg_accel_x_ = 0.0, tg_accel_y_ = 0.0;
    std::shared_ptr<const FlowGrid> grid_;
};

// Measurements in a flow (physics.md 12). The clustering index: the fraction
// of particles where the fluid's strain dominates its rotation (Okubo-Weiss
// parameter > 0); uniformly spread particles give the area fraction of those
// regions (1/2 in square Taylor-Green cells), heavy particles thrown out of
// the vortices more. Empty without particles.
std::optional<double> strain_fraction(const State& s, const FlowField& flow);
// The mean velocity along gravity's direction, m/s (positive: falling); empty
// without gravity or particles.
std::optional<double> mean_settling_speed(const State& s, const Vec2& gravity);

// Derived numbers (physics.md 12). Each is empty where it is not defined.
// tau_p = (rho_p + C_A rho_f) d^2 / (18 mu) of the scene's particles
// (particles.radius and particles.density; C_A only with added mass), s.
std::optional<double> particle_response_time(const Scene& scene);
// tau_f: shear 1/rate; taylor-green 1/(U0 k), k = sqrt(kx ky) (L = 1/k);
// poiseuille H/(4 Uc), the wall shear rate's inverse; none for still,
// uniform and file flows, s.
std::optional<double> flow_time_scale(const Scene& scene);
// St = tau_p / tau_f.
std::optional<double> stokes_number(const Scene& scene);
// Terminal settling speed of the scene's particles in the still fluid with
// the scene's drag (and buoyancy), m/s; empty without gravity, drag, or with
// a particle that does not sink.
std::optional<double> terminal_speed(const Scene& scene);

}  // namespace pb
