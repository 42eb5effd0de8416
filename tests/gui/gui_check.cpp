// Checks for the window's test (test_gui.sh): what a screenshot shows and
// whether a dumped state is physical. Exit 0 when the check passes, 1 when it
// fails (with the reason on stderr), 2 on bad usage.
//
//   gui_check png FILE MIN_COLOURS MIN_PARTICLE_PIXELS [X0 Y0 X1 Y1]
//       the PNG has at least MIN_COLOURS distinct colours, and at least
//       MIN_PARTICLE_PIXELS saturated pixels (particle colours, not the grey
//       box or walls) inside the rect (default: the whole image)
//   gui_check state FILE WIDTH HEIGHT [N [FLOOR]]
//       every particle is inside the WIDTH x HEIGHT box (m), no two overlap
//       by more than 1 % of the smaller radius, ids are 0..N-1 (and N rows);
//       FLOOR: the lowest the floor goes (a vibrated floor moves down to -A)
//   gui_check colour FILE R G B TOL MIN MAX X0 Y0 X1 Y1
//       between MIN and MAX pixels inside the rect are within TOL (each
//       channel) of the colour R G B (MAX < 0: no upper limit)
//   gui_check sizes FILE RADIUS DENSITY
//       every particle has this radius and the mass of a sphere of it at
//       this density, 4/3 pi r^3 rho (relative 1e-9: the state file's digits)
//   gui_check crop IN OUT X Y W H SCALE
//       a magnified crop, for looking at details
#include "render/png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

int fail(const std::string& why) {
    std::fprintf(stderr, "gui_check: FAIL: %s\n", why.c_str());
    return 1;
}

int check_png(const std::string& path, long min_colours, long min_particle_px, int rx0, int ry0, int rx1, int ry1) {
    int w = 0, h = 0;
    std::vector<std::uint8_t> px;
    try {
        px = pb::render::read_png(path, w, h);
    } catch (const std::exception& e) {
        return fail(e.what());
    }
    std::set<std::uint32_t> colours;
    long saturated = 0;
    for (long i = 0; i < static_cast<long>(w) * h; ++i) {
        const int r = px[i * 4], g = px[i * 4 + 1], b = px[i * 4 + 2];
        colours.insert(static_cast<std::uint32_t>(r << 16 | g << 8 | b));
        const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
        const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
        const bool inside = rx1 <= rx0 || (x >= rx0 && x < rx1 && y >= ry0 && y < ry1);
        if (inside && hi - lo > 60 && hi > 70) ++saturated;
    }
    std::printf("png %s: %dx%d, %zu colours, %ld saturated pixels\n", path.c_str(), w, h, colours.size(), saturated);
    if (static_cast<long>(colours.size()) < min_colours)
        return fail(std::to_string(colours.size()) + " colours, expected at least " + std::to_string(min_colours));
    if (saturated < min_particle_px)
        return fail(std::to_string(saturated) + " saturated pixels, expected at least " + std::to_string(min_particle_px));
    return 0;
}

int check_state(const std::string& path, double W, double H, long expect_n, double floor_y) {
    std::ifstream in(path);
    if (!in) return fail("cannot read " + path);
    std::string line;
    std::getline(in, line);
    if (line.rfind("id,x,y,", 0) != 0) return fail("unexpected header: " + line);
    struct P {
        long id;
        double x, y, r;
    };
    std::vector<P> ps;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::vector<double> f;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) f.push_back(std::strtod(cell.c_str(), nullptr));
        if (f.size() < 9) return fail("short row: " + line);
        ps.push_back({static_cast<long>(f[0]), f[1], f[2], f[7]});
    }
    if (expect_n >= 0 && static_cast<long>(ps.size()) != expect_n)
        return fail(std::to_string(ps.size()) + " particles, expected " + std::to_string(expect_n));
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps[i].id != static_cast<long>(i)) return fail("ids are not 0..N-1 in order at row " + std::to_string(i));
        const auto& p = ps[i];
        const double tol = 0.01 * p.r;
        if (!(p.x - p.r >= -tol && p.x + p.r <= W + tol && p.y - p.r >= floor_y - tol && p.y + p.r <= H + tol))
            return fail("particle " + std::to_string(p.id) + " is outside the box");
    }
    // all pairs through a coarse grid
    double rmax = 0;
    for (const auto& p : ps) rmax = std::max(rmax, p.r);
    const double cell = std::max(2 * rmax, 1e-9);
    const long nx = std::max(1L, static_cast<long>(W / cell)), ny = std::max(1L, static_cast<long>(H / cell));
    std::vector<std::vector<std::size_t>> grid(nx * ny);
    auto cx = [&](double x) { return std::clamp(static_cast<long>(x / W * nx), 0L, nx - 1); };
    auto cy = [&](double y) { return std::clamp(static_cast<long>(y / H * ny), 0L, ny - 1); };
    for (std::size_t i = 0; i < ps.size(); ++i) grid[cx(ps[i].x) + cy(ps[i].y) * nx].push_back(i);
    double worst = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const long gx = cx(ps[i].x), gy = cy(ps[i].y);
        for (long dy = -1; dy <= 1; ++dy)
            for (long dx = -1; dx <= 1; ++dx) {
                const long x = gx + dx, y = gy + dy;
                if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
                for (std::size_t j : grid[x + y * nx]) {
                    if (j <= i) continue;
                    const double d = std::hypot(ps[i].x - ps[j].x, ps[i].y - ps[j].y);
                    const double overlap = (ps[i].r + ps[j].r - d) / std::min(ps[i].r, ps[j].r);
                    worst = std::max(worst, overlap);
                }
            }
    }
    std::printf("state %s: %zu particles, all inside, worst overlap %.3g %% of a radius\n", path.c_str(), ps.size(),
                worst * 100);
    if (worst > 0.01) return fail("particles overlap by " + std::to_string(worst * 100) + " % of a radius");
    return 0;
}

int check_colour(const std::string& path, int cr, int cg, int cb, int tol, long lo, long hi, int rx0, int ry0,
                 int rx1, int ry1) {
    int w = 0, h = 0;
    std::vector<std::uint8_t> px;
    try {
        px = pb::render::read_png(path, w, h);
    } catch (const std::exception& e) {
        return fail(e.what());
    }
    long n = 0;
    for (int y = std::max(0, ry0); y < std::min(h, ry1); ++y)
        for (int x = std::max(0, rx0); x < std::min(w, rx1); ++x) {
            const std::uint8_t* p = &px[(static_cast<std::size_t>(y) * w + x) * 4];
            if (std::abs(p[0] - cr) <= tol && std::abs(p[1] - cg) <= tol && std::abs(p[2] - cb) <= tol) ++n;
        }
    std::printf("png %s: %ld pixels near (%d, %d, %d) in [%d, %d) x [%d, %d)\n", path.c_str(), n, cr, cg, cb, rx0, rx1,
                ry0, ry1);
    if (n < lo) return fail(std::to_string(n) + " pixels of that colour, expected at least " + std::to_string(lo));
    if (hi >= 0 && n > hi) return fail(std::to_string(n) + " pixels of that colour, expected at most " + std::to_string(hi));
    return 0;
}

int check_sizes(const std::string& path, double radius, double density) {
    std::ifstream in(path);
    if (!in) return fail("cannot read " + path);
    std::string line;
    std::getline(in, line);
    long rows = 0;
    const double mass = density * 4.0 / 3.0 * 3.14159265358979323846 * radius * radius * radius;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::vector<double> f;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) f.push_back(std::strtod(cell.c_str(), nullptr));
        if (f.size() < 9) return fail("short row: " + line);
        if (std::abs(f[7] - radius) > 1e-9 * radius)
            return fail("radius " + std::to_string(f[7]) + " in row " + std::to_string(rows) + ", expected " +
                        std::to_string(radius));
        if (std::abs(f[8] - mass) > 1e-9 * mass)
            return fail("mass " + std::to_string(f[8]) + " in row " + std::to_string(rows) + ", expected " +
                        std::to_string(mass));
        ++rows;
    }
    if (rows == 0) return fail("no particles in " + path);
    std::printf("state %s: %ld particles of r = %.6g m, m = %.6g kg\n", path.c_str(), rows, radius, mass);
    return 0;
}

int crop(const std::string& in, const std::string& out, int x0, int y0, int cw, int ch, int scale) {
    int w = 0, h = 0;
    const auto px = pb::render::read_png(in, w, h);
    std::vector<std::uint8_t> o(static_cast<std::size_t>(cw) * scale * ch * scale * 4);
    for (int y = 0; y < ch * scale; ++y)
        for (int x = 0; x < cw * scale; ++x) {
            const int sx = std::clamp(x0 + x / scale, 0, w - 1), sy = std::clamp(y0 + y / scale, 0, h - 1);
            std::copy_n(&px[(static_cast<std::size_t>(sy) * w + sx) * 4], 4, &o[(static_cast<std::size_t>(y) * cw * scale + x) * 4]);
        }
    pb::render::write_png(out, cw * scale, ch * scale, o);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> a(argv + 1, argv + argc);
    if ((a.size() == 4 || a.size() == 8) && a[0] == "png") {
        int r[4] = {0, 0, 0, 0};
        for (int k = 0; k < 4 && a.size() == 8; ++k) r[k] = static_cast<int>(std::atof(a[4 + k].c_str()));
        return check_png(a[1], std::atol(a[2].c_str()), std::atol(a[3].c_str()), r[0], r[1], r[2], r[3]);
    }
    if (a.size() >= 4 && a.size() <= 6 && a[0] == "state")
        return check_state(a[1], std::atof(a[2].c_str()), std::atof(a[3].c_str()),
                           a.size() >= 5 ? std::atol(a[4].c_str()) : -1, a.size() == 6 ? std::atof(a[5].c_str()) : 0.0);
    if (a.size() == 12 && a[0] == "colour") {
        auto i = [&](int k) { return static_cast<int>(std::atof(a[k].c_str())); };
        return check_colour(a[1], i(2), i(3), i(4), i(5), std::atol(a[6].c_str()), std::atol(a[7].c_str()), i(8), i(9),
                            i(10), i(11));
    }
    if (a.size() == 4 && a[0] == "sizes")
        return check_sizes(a[1], std::atof(a[2].c_str()), std::atof(a[3].c_str()));
    if (a.size() == 8 && a[0] == "crop")
        return crop(a[1], a[2], std::atoi(a[3].c_str()), std::atoi(a[4].c_str()), std::atoi(a[5].c_str()),
                    std::atoi(a[6].c_str()), std::atoi(a[7].c_str()));
    std::fprintf(stderr, "usage: gui_check png FILE MIN_COLOURS MIN_PARTICLE_PIXELS [X0 Y0 X1 Y1] | state FILE W H [N] | "
                         "colour FILE R G B TOL MIN MAX X0 Y0 X1 Y1 | sizes FILE RADIUS DENSITY | crop IN OUT X Y W H SCALE\n");
    return 2;
}
