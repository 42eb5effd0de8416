#include "measure_fields.hpp"

#include "metrics.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace {
constexpr double kPi = 3.14159265358979323846;

long cell_of(double q, double size, int n) {
    const long c = static_cast<long>(std::floor(q / size));
    return std::clamp(c, 0L, long(n) - 1);
}
}  // namespace

FieldAccumulator::FieldAccumulator(int nx, int ny, double width, double height)
    : nx_(nx), ny_(ny), width_(width), height_(height) {
    const std::size_t n = std::size_t(nx) * std::size_t(ny);
    for (auto* v : {&count_, &area_, &mass_, &px_, &py_, &mvv_xx_, &mvv_xy_, &mvv_yy_, &vir_xx_, &vir_xy_, &vir_yy_})
        v->assign(n, 0.0);
}

void FieldAccumulator::add(const State& s, const ImpulseTally& impulses, double span) {
    if (!started_) {
        t_start_ = s.time;
        started_ = true;
    }
    t_last_ = s.time;
    ++samples_;
    const double cw = width_ / nx_, ch = height_ / ny_;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& x = s.position[i];
        const std::size_t c = std::size_t(cell_of(x.y(), ch, ny_) * nx_ + cell_of(x.x(), cw, nx_));
        const double m = s.mass[i];
        const Vec2& v = s.velocity[i];
        count_[c] += 1.0;
        area_[c] += kPi * s.radius[i] * s.radius[i];
        mass_[c] += m;
        px_[c] += m * v.x();
        py_[c] += m * v.y();
        mvv_xx_[c] += m * v.x() * v.x();
        mvv_xy_[c] += m * v.x() * v.y();
        mvv_yy_[c] += m * v.y() * v.y();
    }
    if (span > 0.0 && impulses.cells.size() == 3 * count_.size()) {
        for (std::size_t c = 0; c < count_.size(); ++c) {
            vir_xx_[c] += impulses.cells[3 * c];
            vir_xy_[c] += impulses.cells[3 * c + 1];
            vir_yy_[c] += impulses.cells[3 * c + 2];
        }
        virial_span_ += span;
    }
}

FieldFrame FieldAccumulator::take_frame(double t_end) {
    FieldFrame f;
    f.nx = nx_;
    f.ny = ny_;
    f.cell_width = width_ / nx_;
    f.cell_height = height_ / ny_;
    f.t_start = t_start_;
    f.t_end = samples_ > 0 ? t_last_ : t_end;
    f.samples = samples_;
    const double cell_area = f.cell_width * f.cell_height;
    const std::size_t n = f.cells();
    for (auto* v : {&f.number_density, &f.area_fraction, &f.vx, &f.vy, &f.kT, &f.p_xx, &f.p_xy, &f.p_yy})
        v->assign(n, 0.0);
    const double per_sample = samples_ > 0 ? 1.0 / samples_ : 0.0;
    const double per_time = virial_span_ > 0.0 ? 1.0 / virial_span_ : 0.0;
    for (std::size_t c = 0; c < n; ++c) {
        f.number_density[c] = count_[c] * per_sample / cell_area;
        f.area_fraction[c] = area_[c] * per_sample / cell_area;
        // the fluctuations about the cell's mean velocity, pooled over the samples
        double ux = 0.0, uy = 0.0, kxx = 0.0, kxy = 0.0, kyy = 0.0;
        if (mass_[c] > 0.0) {
            ux = px_[c] / mass_[c];
            uy = py_[c] / mass_[c];
            kxx = std::max(mvv_xx_[c] - mass_[c] * ux * ux, 0.0);
            kxy = mvv_xy_[c] - mass_[c] * ux * uy;
            kyy = std::max(mvv_yy_[c] - mass_[c] * uy * uy, 0.0);
        }
        f.vx[c] = ux;
        f.vy[c] = uy;
        f.kT[c] = count_[c] > 0.0 ? 0.5 * (kxx + kyy) / count_[c] : 0.0;
        f.p_xx[c] = (kxx * per_sample + vir_xx_[c] * per_time) / cell_area;
        f.p_xy[c] = (kxy * per_sample + vir_xy_[c] * per_time) / cell_area;
        f.p_yy[c] = (kyy * per_sample + vir_yy_[c] * per_time) / cell_area;
    }
    *this = FieldAccumulator(nx_, ny_, width_, height_);
    return f;
}

SpeedHistogram speed_histogram(const std::vector<double>& speeds, double kT, double mass, int bins) {
    SpeedHistogram h;
    h.kT = kT;
    h.mass = mass;
    bins = std::max(1, bins);
    double top = 0.0;
    for (double v : speeds) top = std::max(top, v);
    if (!(top > 0.0)) top = 1.0;
    const double width = top / bins;
    h.count.assign(bins, 0);
    for (double v : speeds) ++h.count[std::min<long>(bins - 1, static_cast<long>(v / width))];
    const double total = double(speeds.size());
    for (int k = 0; k < bins; ++k) {
        const double lo = k * width, hi = (k + 1) * width, v = 0.5 * (lo + hi);
        h.lower.push_back(lo);
        h.upper.push_back(hi);
        h.centre.push_back(v);
        h.density.push_back(total > 0.0 ? double(h.count[k]) / (total * width) : 0.0);
        h.maxwell_boltzmann.push_back(kT > 0.0 ? mass * v / kT * dmath::exp(-mass * v * v / (2.0 * kT)) : 0.0);
    }
    return h;
}

void append_peculiar_speeds(const State& s, std::vector<double>& speeds) {
    const Vec2 u = centre_of_mass_velocity(s);
    for (std::size_t i = 0; i < s.size(); ++i) speeds.push_back((s.velocity[i] - u).norm());
}

}  // namespace pb
