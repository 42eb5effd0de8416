#include "flow_field.hpp"

#include "det_math.hpp"
#include "format.hpp"
#include "forces.hpp"
#include "scene_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pb {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> split_fields(const std::string& line) {
    std::vector<std::string> out;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ',')) {
        const auto b = field.find_first_not_of(" \t\r"), e = field.find_last_not_of(" \t\r");
        out.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
    }
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

bool parse_number(const std::string& text, double& x) {
    if (text.empty()) return false;
    char* end = nullptr;
    x = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size();
}

// The sorted distinct values of a column, checked to be evenly spaced
// (relative 1e-6 of the spacing: what a CSV written with 7 digits keeps).
std::vector<double> axis_of(std::vector<double> values, const char* name, const std::string& fail_prefix,
                            const std::string& where, std::size_t min_count) {
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    if (values.size() < min_count)
        scene_detail::fail(where, fail_prefix + "the grid has " + std::to_string(values.size()) + " distinct " + name +
                                      " value(s): accepted at least " + std::to_string(min_count));
    if (values.size() >= 2 && std::string(name) != "t") {
        const double step = (values.back() - values.front()) / double(values.size() - 1);
        for (std::size_t i = 0; i < values.size(); ++i)
            if (std::abs(values[i] - (values.front() + step * double(i))) > 1e-6 * step)
                scene_detail::fail(where, fail_prefix + "the " + name + " values are not evenly spaced (" +
                                              format_number(values[i]) + " is off the step " + format_number(step) +
                                              "): accepted a regular grid");
    }
    return values;
}
}  // namespace

std::shared_ptr<const FlowGrid> read_flow_grid(const std::string& path, const std::string& where) {
    const std::string prefix = "fluid.flow_file = " + quoted_string(path) + ": ";
    auto fail = [&](const std::string& what) { scene_detail::fail(where, prefix + what); };
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))  // not a folder, device or pipe that never ends
        fail("is not a file; accepted a CSV file x,y,ux,uy[,t] (a relative path is taken from the scene file's folder)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail("cannot be read; accepted a CSV file x,y,ux,uy[,t] (a relative path is taken from the scene file's folder)");

    // column order: x, y, ux, uy, t (t optional); a header may reorder them
    int col[5] = {0, 1, 2, 3, 4};
    bool has_t = false, header_seen = false;
    std::size_t expected = 0;  // fields per row, fixed by the first row
    struct Row { double x, y, ux, uy, t; long line; };
    std::vector<Row> rows;
    std::string line;
    long number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
        const std::vector<std::string> fields = split_fields(line);
        double probe;
        if (rows.empty() && !header_seen && !parse_number(fields[0], probe)) {
            header_seen = true;
            static const char* const names[5] = {"x", "y", "ux", "uy", "t"};
            std::fill(col, col + 5, -1);
            for (std::size_t f = 0; f < fields.size(); ++f) {
                int which = -1;
                for (int c = 0; c < 5; ++c)
                    if (fields[f] == names[c]) which = c;
                if (which < 0 || col[which] >= 0)
                    fail("line " + std::to_string(number) + ": header column " + quoted_string(fields[f]) +
                         " is unknown or repeated: accepted x, y, ux, uy and optionally t");
                col[which] = int(f);
            }
            for (int c = 0; c < 4; ++c)
                if (col[c] < 0)
                    fail("line " + std::to_string(number) + ": the header has no column " + names[c] +
                         ": accepted x, y, ux, uy and optionally t");
            has_t = col[4] >= 0;
            expected = fields.size();
            continue;
        }
        if (expected == 0) {
            if (fields.size() != 4 && fields.size() != 5)
                fail("line " + std::to_string(number) + " has " + std::to_string(fields.size()) +
                     " fields: accepted 4 (x,y,ux,uy) or 5 (x,y,ux,uy,t)");
            expected = fields.size();
            has_t = expected == 5;
        }
        if (fields.size() != expected)
            fail("line " + std::to_string(number) + " has " + std::to_string(fields.size()) + " fields, the rows before " +
                 std::to_string(expected) + ": accepted the same columns on every row");
        double v[5] = {0, 0, 0, 0, 0};
        static const char* const names[5] = {"x", "y", "ux", "uy", "t"};
        for (int c = 0; c < (has_t ? 5 : 4); ++c) {
            if (!parse_number(fields[col[c]], v[c]))
                fail("line " + std::to_string(number) + ": " + names[c] + " = " + quoted_string(fields[col[c]]) +
                     " is not a number: accepted finite numbers");
            if (!std::isfinite(v[c]))
                fail("line " + std::to_string(number) + ": " + names[c] + " = " + fields[col[c]] +
                     " is not finite: accepted finite numbers");
        }
        rows.push_back({v[0], v[1], v[2], v[3], v[4], number});
    }
    if (rows.empty()) fail("has no data rows: accepted CSV rows x,y,ux,uy[,t]");

    auto grid = std::make_shared<FlowGrid>();
    grid->path = path;
    std::vector<double> xs, ys, ts;
    for (const Row& r : rows) {
        xs.push_back(r.x);
        ys.push_back(r.y);
        ts.push_back(r.t);
    }
    grid->x = axis_of(xs, "x", prefix, where, 2);
    grid->y = axis_of(ys, "y", prefix, where, 2);
    grid->t = axis_of(ts, "t", prefix, where, 1);
    const std::size_t nx = grid->nx(), ny = grid->ny(), nt = grid->t.size();
    if (rows.size() != nx * ny * nt)
        fail("ragged grid: " + std::to_string(rows.size()) + " rows for " + std::to_string(nx) + " x values, " +
             std::to_string(ny) + " y values" + (nt > 1 ? " and " + std::to_string(nt) + " times" : "") +
             ": accepted every (x, y) of a regular grid exactly once" + (nt > 1 ? " per time" : "") + " (" +
             std::to_string(nx * ny * nt) + " rows)");
    grid->u.assign(nx * ny * nt, Vec2::Zero());
    std::vector<char> seen(nx * ny * nt, 0);
    auto index_of = [](const std::vector<double>& axis, double v) {
        return std::size_t(std::lower_bound(axis.begin(), axis.end(), v) - axis.begin());
    };
    for (const Row& r : rows) {
        const std::size_t k = (index_of(grid->t, r.t) * ny + index_of(grid->y, r.y)) * nx + index_of(grid->x, r.x);
        if (seen[k])
            fail("ragged grid: line " + std::to_string(r.line) + " repeats the point (" + format_number(r.x) + ", " +
                 format_number(r.y) + (has_t ? ", t = " + format_number(r.t) : "") +
                 "): accepted every (x, y) of a regular grid exactly once" + (nt > 1 ? " per time" : ""));
        seen[k] = 1;
        grid->u[k] = Vec2(r.ux, r.uy);
    }
    return grid;
}

FlowField::FlowField(const Scene& scene) {
    const FluidParams& fl = scene.fluid;
    kind_ = fl.flow;
    const double w = scene.box.width, h = scene.box.height;
    switch (kind_) {
        case FlowKind::Still: break;
        case FlowKind::Uniform: uniform_ = fl.flow_velocity; break;
        case FlowKind::Shear:
            shear_rate_ = fl.flow_shear_rate;
            mid_height_ = 0.5 * h;
            break;
        case FlowKind::TaylorGreen:
            // a whole number of vortex pairs across the box: the sides are streamlines
            speed_ = fl.flow_speed;
            turns_x_ = fl.flow_cells.x() / w;
            turns_y_ = fl.flow_cells.y() / h;
            kx_ = 2.0 * kPi * turns_x_;
            ky_ = 2.0 * kPi * turns_y_;
            {
                // each term's constant factor, multiplied in the order the formulas below state
                const double ratio = kx_ / ky_;
                taylor_green_ = {speed_,        -speed_ * ratio,       speed_ * kx_,
                                 speed_ * ratio * kx_, -speed_ * ky_, -speed_ * ratio * ky_};
                // omega_f = duy/dx - dux/dy = U0 (kx/ky) kx sx sy + U0 ky sx sy, and
                // Du/Dt = (u . grad) u = (U0^2 kx sx cx (cy^2 + sy^2), U0^2 (kx/ky) kx sy cy (sx^2 + cx^2))
                tg_vorticity_ = taylor_green_[3] - taylor_green_[4];
                tg_accel_x_ = speed_ * speed_ * kx_;
                tg_accel_y_ = speed_ * speed_ * ratio * kx_;
            }
            break;
        case FlowKind::Poiseuille:
            speed_ = fl.flow_speed;
            height_ = h;
            break;
        case FlowKind::File:
            grid_ = fl.flow_grid;
            if (!grid_) throw SceneError(scene.source + ": fluid.flow = \"file\" but fluid.flow_file was not read");
            break;
    }
}

FlowPoint FlowField::at(const Vec2& x, double t) const {
    FlowPoint p;
    switch (kind_) {
        case FlowKind::Still: break;
        case FlowKind::Uniform: p.u = uniform_; break;
        case FlowKind::Shear:
            p.u = Vec2(shear_rate_ * (x.y() - mid_height_), 0.0);
            p.du_dy = Vec2(shear_rate_, 0.0);
            break;
        case FlowKind::TaylorGreen: {
            // u = U0 (sin kx x cos ky y, -(kx/ky) cos kx x sin ky y): divergence-free;
            // the phases in turns (cells crossed), whose reduction is exact
            const double phase[2] = {turns_x_ * x.x(), turns_y_ * x.y()};
            double sine[2], cosine[2];
            dmath::sin_cos_turns(phase, sine, cosine, 2);
            const double sx = sine[0], sy = sine[1], cx = cosine[0], cy = cosine[1];
            // u = (U0 sx cy, -U0 (kx/ky) cx sy), du/dx = (U0 kx cx cy, U0 (kx/ky) kx sx sy),
            // du/dy = (-U0 ky sx sy, -U0 (kx/ky) ky cx cy)
            const auto& c = taylor_green_;
            p.u = Vec2(c[0] * sx * cy, c[1] * cx * sy);
            p.du_dx = Vec2(c[2] * cx * cy, c[3] * sx * sy);
            p.du_dy = Vec2(c[4] * sx * sy, c[5] * cx * cy);
            break;
        }
        case FlowKind::Poiseuille: {
            const double eta = 2.0 * x.y() / height_ - 1.0;  // -1 at the floor, +1 at the ceiling
            p.u = Vec2(speed_ * (1.0 - eta * eta), 0.0);
            p.du_dy = Vec2(-4.0 * speed_ * eta / height_, 0.0);
            break;
        }
        case FlowKind::File: return grid_at(x, t);
    }
    return p;
}

void FlowField::sample(const Vec2* x, std::size_t count, double t, FlowSample* out) const {
    if (kind_ != FlowKind::TaylorGreen) {
        for (std::size_t k = 0; k < count; ++k) {
            const FlowPoint p = at(x[k], t);
            out[k] = {p.u, p.vorticity(), p.material_acceleration()};
        }
        return;
    }
    constexpr std::size_t kChunk = 16;  // points a call into det_math
    double phase[2 * kChunk], sine[2 * kChunk], cosine[2 * kChunk];
    const auto& c = taylor_green_;
    for (std::size_t first = 0; first < count; first += kChunk) {
        const std::size_t m = std::min(kChunk, count - first);
        for (std::size_t k = 0; k < m; ++k) {
            phase[2 * k] = turns_x_ * x[first + k].x();
            phase[2 * k + 1] = turns_y_ * x[first + k].y();
        }
        dmath::sin_cos_turns(phase, sine, cosine, 2 * m);
        for (std::size_t k = 0; k < m; ++k) {
            const double sx = sine[2 * k], sy = sine[2 * k + 1], cx = cosine[2 * k], cy = cosine[2 * k + 1];
            FlowSample& o = out[first + k];
            o.u = Vec2(c[0] * sx * cy, c[1] * cx * sy);
            o.vorticity = tg_vorticity_ * sx * sy;
            o.material_acceleration = Vec2(tg_accel_x_ * sx * cx, tg_accel_y_ * sy * cy);
        }
    }
}

FlowPoint FlowField::grid_at(const Vec2& x, double t) const {
    const FlowGrid& g = *grid_;
    const std::size_t nx = g.nx(), ny = g.ny();
    const double dx = (g.x.back() - g.x.front()) / double(nx - 1);
    const double dy = (g.y.back() - g.y.front()) / double(ny - 1);
    auto cell = [](double coordinate, double origin, double step, std::size_t n, double& frac) {
        const double f = (coordinate - origin) / step;
        const double i = std::clamp(std::floor(f), 0.0, double(n - 2));
        frac = std::clamp(f - i, 0.0, 1.0);
        return std::size_t(i);
    };
    double fx, fy;
    const std::size_t i = cell(x.x(), g.x.front(), dx, nx, fx);
    const std::size_t j = cell(x.y(), g.y.front(), dy, ny, fy);
    // the frames around t (the ends are held before the first and after the last)
    std::size_t k0 = 0, k1 = 0;
    double ft = 0.0;
    if (g.t.size() > 1 && t > g.t.front()) {
        if (t >= g.t.back()) {
            k0 = k1 = g.t.size() - 1;
        } else {
            k1 = std::size_t(std::upper_bound(g.t.begin(), g.t.end(), t) - g.t.begin());
            k0 = k1 - 1;
            ft = (t - g.t[k0]) / (g.t[k1] - g.t[k0]);
        }
    }
    // bilinear value and its derivatives in one frame
    auto frame = [&](std::size_t k, Vec2& u, Vec2& ux, Vec2& uy) {
        const Vec2* base = g.u.data() + k * nx * ny;
        const Vec2& u00 = base[j * nx + i];
        const Vec2& u10 = base[j * nx + i + 1];
        const Vec2& u01 = base[(j + 1) * nx + i];
        const Vec2& u11 = base[(j + 1) * nx + i + 1];
        u = (1.0 - fy) * ((1.0 - fx) * u00 + fx * u10) + fy * ((1.0 - fx) * u01 + fx * u11);
        ux = ((1.0 - fy) * (u10 - u00) + fy * (u11 - u01)) / dx;
        uy = ((1.0 - fx) * (u01 - u00) + fx * (u11 - u10)) / dy;
    };
    FlowPoint p;
    frame(k0, p.u, p.du_dx, p.du_dy);
    if (k1 != k0) {
        FlowPoint q;
        frame(k1, q.u, q.du_dx, q.du_dy);
        p.du_dt = (q.u - p.u) / (g.t[k1] - g.t[k0]);
        p.u += ft * (q.u - p.u);
        p.du_dx += ft * (q.du_dx - p.du_dx);
        p.du_dy += ft * (q.du_dy - p.du_dy);
    }
    return p;
}

std::optional<double> strain_fraction(const State& s, const FlowField& flow) {
    if (s.size() == 0) return std::nullopt;
    std::size_t strained = 0;
    for (std::size_t i = 0; i < s.size(); ++i) strained += flow.at(s.position[i], s.time).okubo_weiss() > 0.0;
    return double(strained) / double(s.size());
}

std::optional<double> mean_settling_speed(const State& s, const Vec2& gravity) {
    if (s.size() == 0 || !(gravity.squaredNorm() > 0.0)) return std::nullopt;
    const Vec2 down = gravity.normalized();
    double sum = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) sum += s.velocity[i].dot(down);
    return sum / double(s.size());
}

std::optional<double> particle_response_time(const Scene& s) {
    const FluidParams& fl = s.fluid;
    if (!(fl.viscosity > 0.0)) return std::nullopt;
    const double d = 2.0 * s.particles.radius;
    const double rho = s.particles.density + (fl.added_mass ? fl.added_mass_coefficient * fl.density : 0.0);
    return rho * d * d / (18.0 * fl.viscosity);
}

std::optional<double> flow_time_scale(const Scene& s) {
    const FluidParams& fl = s.fluid;
    switch (fl.flow) {
        case FlowKind::Shear:
            if (fl.flow_shear_rate != 0.0) return 1.0 / std::abs(fl.flow_shear_rate);
            break;
        case FlowKind::TaylorGreen: {
            const double k = 2.0 * kPi * std::sqrt(fl.flow_cells.x() / s.box.width * fl.flow_cells.y() / s.box.height);
            if (fl.flow_speed != 0.0) return 1.0 / (std::abs(fl.flow_speed) * k);
            break;
        }
        case FlowKind::Poiseuille:
            if (fl.flow_speed != 0.0) return s.box.height / (4.0 * std::abs(fl.flow_speed));
            break;
        default: break;
    }
    return std::nullopt;
}

std::optional<double> stokes_number(const Scene& s) {
    const auto tau_p = particle_response_time(s), tau_f = flow_time_scale(s);
    if (!tau_p || !tau_f) return std::nullopt;
    return *tau_p / *tau_f;
}

std::optional<double> terminal_speed(const Scene& s) {
    const FluidParams& fl = s.fluid;
    const double g = s.forces.gravity.norm();
    if (!(g > 0.0) || !(fl.density > 0.0) || fl.drag == DragModel::Off) return std::nullopt;
    const double r = s.particles.radius, d = 2.0 * r, volume = s.volume(r);
    const double weight = (s.particles.density - (fl.buoyancy ? fl.density : 0.0)) * volume * g;  // N
    if (!(weight > 0.0)) return std::nullopt;
    if (fl.drag == DragModel::Quadratic) {
        if (!(fl.drag_coefficient > 0.0)) return std::nullopt;
        return std::sqrt(2.0 * weight / (fl.density * fl.drag_coefficient * kPi * r * r));
    }
    // Schiller-Naumann: 3 pi mu d phi(Re) v = weight; phi >= 1 and rises with v,
    // so the root lies in (0, Stokes speed] and bisection finds it
    const double stokes = weight / (3.0 * kPi * fl.viscosity * d);
    double lo = 0.0, hi = stokes;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * stokes; ++it) {
        const double v = 0.5 * (lo + hi);
        const double re = fl.density * v * d / fl.viscosity;
        (3.0 * kPi * fl.viscosity * d * schiller_naumann_phi(re) * v > weight ? hi : lo) = v;
    }
    return 0.5 * (lo + hi);
}

}  // namespace pb
