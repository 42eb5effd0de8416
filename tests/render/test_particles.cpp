// Particle frames drawn off-screen (OSMesa): positions, radii, spots, walls,
// colour modes, at several image sizes and box aspect ratios.
#include "render_test_util.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace pb::render;
using pbtest::Image;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Disk {
    double x, y, r, angle;
};

pb::State make_state(const std::vector<Disk>& disks) {
    pb::State s;
    for (const Disk& d : disks) s.add({d.x, d.y}, {0.0, 0.0}, d.r, 1.0, 0.4, d.angle, 0.0);
    return s;
}

Image render(const pb::State& s, const pb::BoxParams& box, const DrawOptions& o, int w, int h) {
    Image img;
    img.w = w;
    img.h = h;
    img.rgba = pbtest::renderer().render_frame_rgba(s, box, o, nullptr, w, h);
    return img;
}

}  // namespace

TEST_CASE("box fit keeps the aspect ratio, centres the box and maps both ways") {
    DrawOptions o;
    pb::BoxParams box;
    box.width = 1.6;
    box.height = 0.8;
    for (auto [w, h] : {std::pair{400, 400}, std::pair{640, 360}, std::pair{1280, 720}}) {
        const BoxView v = fit_box(box, w, h, o);
        CHECK((v.right - v.left) / (v.bottom - v.top) == doctest::Approx(2.0));
        CHECK(v.left >= v.wall_px);
        CHECK(v.right <= w - v.wall_px);
        CHECK(v.top >= v.wall_px);
        CHECK(v.bottom <= h - v.wall_px);
        // centred: equal gaps on opposite sides
        CHECK(v.left == doctest::Approx(w - v.right));
        CHECK(v.top == doctest::Approx(h - v.bottom));
        // the box corner (0, 0) is bottom-left, y up
        const pb::Vec2 p = v.to_pixel({0.0, 0.0});
        CHECK(p.x() == doctest::Approx(v.left));
        CHECK(p.y() == doctest::Approx(v.bottom));
        const pb::Vec2 q = v.to_box(v.to_pixel({0.3, 0.7}));
        CHECK(q.x() == doctest::Approx(0.3));
        CHECK(q.y() == doctest::Approx(0.7));
    }
}

TEST_CASE("flat mode: centres, background, spot direction and wall contact") {
    DrawOptions o;
    o.color_mode = ColorMode::Flat;
    const auto flat = pbtest::to8(o.flat_color);
    const auto background = pbtest::to8(o.background);
    const auto wall = pbtest::to8(o.wall_color);

    struct Case {
        double bw, bh;
        int w, h;
    };
    const Case cases[] = {{0.8, 0.8, 400, 400}, {0.8, 0.8, 640, 360},
                          {1.6, 0.8, 400, 400}, {1.6, 0.8, 640, 360}};
    for (const Case& c : cases) {
        CAPTURE(c.bw);
        CAPTURE(c.w);
        CAPTURE(c.h);
        pb::BoxParams box;
        box.width = c.bw;
        box.height = c.bh;
        // a disk touching the left wall, one the bottom wall, two inside at
        // angles 0 and 90 degrees (counter-clockwise: the spot goes up)
        const std::vector<Disk> disks = {
            {0.05, 0.40, 0.05, kPi},   // touches x = 0
            {0.40, 0.06, 0.06, 0.0},   // touches y = 0
            {0.45, 0.55, 0.08, 0.0},
            {0.20, 0.65, 0.07, kPi / 2},
        };
        const Image img = render(make_state(disks), box, o, c.w, c.h);
        const BoxView v = pbtest::renderer().last_view();

        for (const Disk& d : disks) {
            CAPTURE(d.x);
            CAPTURE(d.y);
            const pb::Vec2 centre = v.to_pixel({d.x, d.y});
            CHECK(pbtest::near(img.at(centre.x(), centre.y()), flat));
            // half a radius towards the angle: the lighter spot
            const pb::Vec2 spot = v.to_pixel({d.x + 0.5 * d.r * std::cos(d.angle),
                                              d.y + 0.5 * d.r * std::sin(d.angle)});
            const auto s = img.at(spot.x(), spot.y());
            CHECK(pbtest::brightness(s) > pbtest::brightness(flat) + 60);
            // the opposite side is plain
            const pb::Vec2 back = v.to_pixel({d.x - 0.5 * d.r * std::cos(d.angle),
                                              d.y - 0.5 * d.r * std::sin(d.angle)});
            CHECK(pbtest::near(img.at(back.x(), back.y()), flat));
        }

        // empty space is the background
        for (pb::Vec2 p : {pb::Vec2(0.7, 0.7), pb::Vec2(0.75, 0.25), pb::Vec2(0.1, 0.1)}) {
            const pb::Vec2 q = v.to_pixel(p);
            CHECK(pbtest::near(img.at(q.x(), q.y()), background));
        }

        // touching the left wall: the first pixel column whose centre is at
        // least half a pixel inside the wall line is particle-coloured, the
        // wall's own column is the wall
        const pb::Vec2 left_c = v.to_pixel({disks[0].x, disks[0].y});
        const int inside_col = static_cast<int>(std::ceil(v.left));
        CHECK(pbtest::near(img.at(inside_col, static_cast<int>(left_c.y())), flat, 12));
        CHECK(pbtest::near(img.at(v.left - v.wall_px / 2, left_c.y()), wall));
        // touching the bottom wall: the last pixel row inside
        const pb::Vec2 bottom_c = v.to_pixel({disks[1].x, disks[1].y});
        const int inside_row = static_cast<int>(std::floor(v.bottom - 1.0));
        CHECK(pbtest::near(img.at(static_cast<int>(bottom_c.x()), inside_row), flat, 12));
        CHECK(pbtest::near(img.at(bottom_c.x(), v.bottom + v.wall_px / 2), wall));
    }
}

TEST_CASE("polydisperse disks are drawn at their true radius (within 1 px)") {
    DrawOptions o;
    o.show_spot = false;
    const auto flat = pbtest::to8(o.flat_color);
    const auto background = pbtest::to8(o.background);
    pb::BoxParams box;
    box.width = 1.0;
    box.height = 0.5;
    const std::vector<Disk> disks = {{0.08, 0.25, 0.01, 0}, {0.2, 0.25, 0.025, 0},
                                     {0.4, 0.25, 0.05, 0},  {0.7, 0.25, 0.12, 0}};
    for (auto [w, h] : {std::pair{500, 300}, std::pair{1280, 720}}) {
        const Image img = render(make_state(disks), box, o, w, h);
        const BoxView v = pbtest::renderer().last_view();
        for (const Disk& d : disks) {
            CAPTURE(d.r);
            // the row and column through the centre: count disk pixels (more
            // disk colour than background, i.e. coverage over one half)
            const pb::Vec2 c = v.to_pixel({d.x, d.y});
            const int row = static_cast<int>(c.y()), col = static_cast<int>(c.x());
            int across = 0, down = 0;
            for (int x = 0; x < w; ++x)
                if (std::abs(x + 0.5 - c.x()) < d.r * v.scale + 3 &&
                    pbtest::distance(img.at(x, row), flat) < pbtest::distance(img.at(x, row), background))
                    ++across;
            for (int y = 0; y < h; ++y)
                if (std::abs(y + 0.5 - c.y()) < d.r * v.scale + 3 &&
                    pbtest::distance(img.at(col, y), flat) < pbtest::distance(img.at(col, y), background))
                    ++down;
            const double diameter = 2 * d.r * v.scale;
            CHECK(std::abs(across - diameter) <= 1.0);
            CHECK(std::abs(down - diameter) <= 1.0);
        }
    }
}

TEST_CASE("speed and spin modes colour through their maps") {
    pb::BoxParams box;
    pb::State s;
    s.add({0.2, 0.4}, {0.0, 0.0}, 0.05, 1, 0.4, 0.0, -2.0);   // at rest, spinning clockwise
    s.add({0.6, 0.4}, {0.3, 0.4}, 0.05, 1, 0.4, 0.0, 2.0);    // 0.5 m/s, counter-clockwise
    DrawOptions o;
    o.show_spot = false;

    o.color_mode = ColorMode::Speed;
    const ColorRange speed = resolve_color_range(s, o);
    CHECK(speed.lo == 0.0);
    CHECK(speed.hi == doctest::Approx(0.5));
    CHECK(speed.unit == "m/s");
    Image img = render(s, box, o, 400, 300);
    BoxView v = pbtest::renderer().last_view();
    CHECK(v.has_color_bar);
    pb::Vec2 a = v.to_pixel({0.2, 0.4}), b = v.to_pixel({0.6, 0.4});
    CHECK(pbtest::near(img.at(a.x(), a.y()), pbtest::to8(colormap(Colormap::Viridis, 0.0)), 9));
    CHECK(pbtest::near(img.at(b.x(), b.y()), pbtest::to8(colormap(Colormap::Viridis, 1.0)), 9));
    // viridis starts dark purple and ends yellow
    CHECK(pbtest::near(pbtest::to8(colormap(Colormap::Viridis, 0.0)), {0x44, 0x01, 0x54}, 3));
    CHECK(pbtest::near(pbtest::to8(colormap(Colormap::Viridis, 1.0)), {0xfd, 0xe7, 0x25}, 3));

    o.color_mode = ColorMode::Spin;
    img = render(s, box, o, 400, 300);
    v = pbtest::renderer().last_view();
    a = v.to_pixel({0.2, 0.4});
    b = v.to_pixel({0.6, 0.4});
    const auto cw = img.at(a.x(), a.y()), ccw = img.at(b.x(), b.y());
    CHECK(cw[2] > cw[0] + 60);   // clockwise (omega < 0): blue
    CHECK(ccw[0] > ccw[2] + 60); // counter-clockwise: red
    CHECK(pbtest::near(pbtest::to8(colormap(Colormap::BlueRed, 0.5)), {0xf7, 0xf7, 0xf7}, 3));
}

TEST_CASE("periodic boxes draw the image of a disk crossing an edge") {
    pb::BoxParams box;
    box.set_boundary(pb::Boundary::Periodic);
    DrawOptions o;
    o.show_spot = false;
    const auto flat = pbtest::to8(o.flat_color);
    // centre 0.01 m left of the right edge, radius 0.04: 0.03 m pokes out
    const Image img = render(make_state({{0.79, 0.4, 0.04, 0}}), box, o, 400, 400);
    const BoxView v = pbtest::renderer().last_view();
    const pb::Vec2 wrapped = v.to_pixel({0.015, 0.4});
    CHECK(pbtest::near(img.at(wrapped.x(), wrapped.y()), flat));
    CHECK(pbtest::renderer().last_stats().instances == 2);
}

namespace {
int g_instanced_calls = 0, g_plain_calls = 0;
PFNGLDRAWARRAYSINSTANCEDPROC g_real_instanced = nullptr;
PFNGLDRAWARRAYSPROC g_real_arrays = nullptr;
void APIENTRY count_instanced(GLenum mode, GLint first, GLsizei count, GLsizei instances) {
    ++g_instanced_calls;
    g_real_instanced(mode, first, count, instances);
}
void APIENTRY count_arrays(GLenum mode, GLint first, GLsizei count) {
    ++g_plain_calls;
    g_real_arrays(mode, first, count);
}
}  // namespace

TEST_CASE("100 000 particles are one instanced draw call") {
    auto& r = pbtest::renderer();
    pb::BoxParams box;
    box.width = 1.6;
    box.height = 0.9;
    pb::State s;
    // a 400 x 250 lattice of small disks
    for (int i = 0; i < 400; ++i)
        for (int j = 0; j < 250; ++j)
            s.add({0.002 + i * 0.004, 0.0018 + j * 0.0036}, {0.01 * i, 0.0}, 0.0015, 1, 0.4, 0.1 * j, 0.0);
    REQUIRE(s.size() == 100000);

    // the renderer through a GL table whose draw calls are counted
    GlFunctions counted = r.context().gl();
    g_real_instanced = counted.DrawArraysInstanced;
    g_real_arrays = counted.DrawArrays;
    counted.DrawArraysInstanced = count_instanced;
    counted.DrawArrays = count_arrays;
    r.context().resize(1280, 720);
    ParticleRenderer pr;
    pr.init(counted);
    DrawOptions o;
    o.color_mode = ColorMode::Speed;
    pr.draw(s, box, o, 1280, 720);
    CHECK(g_instanced_calls == 1);
    CHECK(g_plain_calls == 2);  // the box interior and the wall frame
    CHECK(pr.stats().instances == 100000);
    CHECK(counted.GetError() == GL_NO_ERROR);
    pr.shutdown();

    // and through the app's path, with the overlay
    OverlayInfo info;
    info.time_s = 1.0;
    info.particles = 100000;
    const auto rgba = r.render_frame_rgba(s, box, o, &info, 1280, 720);
    CHECK(rgba.size() == 1280u * 720u * 4u);
    CHECK(r.context().gl().GetError() == GL_NO_ERROR);
}
