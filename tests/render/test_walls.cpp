// Walls, outlets, inlets and box sides drawn from a Scene (wall_renderer.hpp):
// pixels on each, inside a polygon and in empty space; moving walls and a
// vibrating floor where the motion law puts them.
#include "render_test_util.hpp"

#include "render/png.hpp"
#include "render/wall_renderer.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace pb::render;
using pbtest::Image;

namespace {

Image render(const pb::Scene& scene, double t, const char* png_name, int w = 500, int h = 400) {
    pb::State s;
    s.time = t;
    DrawOptions o;
    Image img;
    img.w = w;
    img.h = h;
    img.rgba = pbtest::renderer().render_frame_rgba(s, scene, o, nullptr, w, h);
    // kept for a look (tests/render writes its PNGs to the temp directory)
    const auto dir = std::filesystem::temp_directory_path() / "pb_test_render";
    std::filesystem::create_directories(dir);
    write_png((dir / png_name).string(), w, h, img.rgba);
    return img;
}

pb::WallParams segment(pb::Vec2 a, pb::Vec2 b, double thickness) {
    pb::WallParams w;
    w.kind = pb::WallShape::Segment;
    w.points = {a, b};
    w.thickness = thickness;
    return w;
}

// The scene of the first test: a polygon, a thick and a thin segment, an
// outlet in the floor and an inlet near the top.
pb::Scene obstacle_scene() {
    pb::Scene sc;
    sc.box.width = 1.0;
    sc.box.height = 0.8;
    pb::WallParams tri;
    tri.kind = pb::WallShape::Polygon;
    tri.points = {{0.1, 0.1}, {0.35, 0.1}, {0.225, 0.35}};
    sc.walls.push_back(tri);
    sc.walls.push_back(segment({0.5, 0.6}, {0.8, 0.6}, 0.02));
    sc.walls.push_back(segment({0.5, 0.2}, {0.8, 0.3}, 0.0));
    pb::OutletParams out;
    out.a = {0.4, 0.0};
    out.b = {0.6, 0.0};
    sc.outlets.push_back(out);
    pb::InletParams in;
    in.name = "top";
    in.region_lo = {0.05, 0.5};
    in.region_hi = {0.35, 0.75};
    sc.inlets.push_back(in);
    return sc;
}

}  // namespace

TEST_CASE("walls, a filled polygon, an outlet and an inlet are drawn from the scene") {
    const pb::Scene sc = obstacle_scene();
    const Image img = render(sc, 0.0, "walls.png");
    const BoxView v = pbtest::renderer().last_view();
    const DrawOptions o;
    auto at = [&](double x, double y) { return img.at(v.to_pixel({x, y}).x(), v.to_pixel({x, y}).y()); };
    const auto bg = pbtest::to8(o.background), wall = pbtest::to8(o.wall_color);

    // empty space and the inlet's interior: the background
    CHECK(pbtest::near(at(0.9, 0.45), bg));
    CHECK(pbtest::near(at(0.2, 0.62), bg));
    // inside the polygon: filled (not background), a tone of the wall colour
    const auto inside = at(0.225, 0.18);
    CHECK(pbtest::distance(inside, bg) > 60);
    CHECK(pbtest::near(inside, pbtest::to8(wall_shapes(sc.box, &sc, 0.0, v, o).fill_color), 8));
    // the polygon's edge, in wall colour
    CHECK(pbtest::near(at(0.225, 0.1), wall, 12));
    // the thick segment: a capsule of radius 0.02 m
    CHECK(pbtest::near(at(0.65, 0.6 + 0.015), wall));
    CHECK(pbtest::near(at(0.65, 0.6 - 0.015), wall));
    CHECK(pbtest::near(at(0.65, 0.6 + 0.03), bg));
    CHECK(pbtest::near(at(0.8 + 0.015, 0.6), wall));  // round cap
    // the thin segment (thickness 0) is still at least 2 px wide
    const pb::Vec2 mid = v.to_pixel({0.65, 0.25});
    CHECK(pbtest::near(img.at(mid.x(), mid.y()), wall, 12));
    CHECK(pbtest::distance(img.at(mid.x(), mid.y() - 1.0), bg) > 60);
    CHECK(pbtest::near(img.at(mid.x(), mid.y() - 6.0), bg));
    // the outlet in the floor: highlighted over the floor's band
    const auto outlet = pbtest::to8(kOutletColor);
    CHECK(pbtest::near(at(0.5, 0.0), outlet, 12));
    CHECK(pbtest::near(img.at(v.to_pixel({0.5, 0.0}).x(), v.bottom + 0.5 * v.wall_px), outlet, 12));
    CHECK(pbtest::near(img.at(v.to_pixel({0.2, 0.0}).x(), v.bottom + 0.5 * v.wall_px), wall));
    // the inlet's top edge is dashed: some pixels lit, some background
    int lit = 0, dark = 0;
    for (double x = 0.07; x < 0.33; x += 0.002) {
        const auto c = at(x, 0.75);
        if (pbtest::distance(c, bg) > 40) ++lit;
        if (pbtest::near(c, bg)) ++dark;
    }
    CHECK(lit > 20);
    CHECK(dark > 20);
}

TEST_CASE("a moving wall is drawn where wall_displacement puts it at t = 1/(4f)") {
    pb::Scene sc;
    sc.box.width = 1.0;
    sc.box.height = 0.8;
    pb::WallParams w = segment({0.3, 0.2}, {0.3, 0.6}, 0.01);
    w.amplitude = {0.2, 0.0};
    w.frequency = 2.0;
    sc.walls.push_back(w);
    const DrawOptions o;
    const auto bg = pbtest::to8(o.background), wall = pbtest::to8(o.wall_color);
    {
        const Image img = render(sc, 0.0, "wall_t0.png");
        const BoxView v = pbtest::renderer().last_view();
        const pb::Vec2 p0 = v.to_pixel({0.3, 0.4}), p1 = v.to_pixel({0.5, 0.4});
        CHECK(pbtest::near(img.at(p0.x(), p0.y()), wall));
        CHECK(pbtest::near(img.at(p1.x(), p1.y()), bg));
    }
    {
        const double t = 1.0 / (4.0 * w.frequency);  // sin = 1: displaced by the whole amplitude
        REQUIRE(pb::wall_displacement(w, t).x() == doctest::Approx(0.2));
        const Image img = render(sc, t, "wall_quarter.png");
        const BoxView v = pbtest::renderer().last_view();
        const pb::Vec2 p0 = v.to_pixel({0.3, 0.4}), p1 = v.to_pixel({0.5, 0.4});
        CHECK(pbtest::near(img.at(p0.x(), p0.y()), bg));
        CHECK(pbtest::near(img.at(p1.x(), p1.y()), wall));
    }
    // a translating wall: velocity * t
    sc.walls[0].amplitude = pb::Vec2::Zero();
    sc.walls[0].velocity = {0.0, -0.1};
    const Image img = render(sc, 1.0, "wall_translated.png");
    const BoxView v = pbtest::renderer().last_view();
    const pb::Vec2 low = v.to_pixel({0.3, 0.15}), high = v.to_pixel({0.3, 0.55});
    CHECK(pbtest::near(img.at(low.x(), low.y()), wall));
    CHECK(pbtest::near(img.at(high.x(), high.y()), bg));
}

TEST_CASE("a vibrating floor moves by side_displacement; open sides are dashed, not walls") {
    pb::Scene sc;
    sc.box.width = 1.0;
    sc.box.height = 0.8;
    sc.box.floor.amplitude = 0.05;
    sc.box.floor.frequency = 5.0;
    sc.box.left.kind = pb::SideKind::Open;
    const DrawOptions o;
    const auto bg = pbtest::to8(o.background), wall = pbtest::to8(o.wall_color);
    const auto outside = pbtest::to8(o.outside);

    const double t = 1.0 / (4.0 * sc.box.floor.frequency);
    const Image img = render(sc, t, "floor_vibrating.png");
    const BoxView v = pbtest::renderer().last_view();
    const double raised = v.to_pixel({0.5, 0.05}).y();  // the floor's surface, px
    const double x = v.to_pixel({0.5, 0.0}).x();
    CHECK(pbtest::near(img.at(x, raised + 0.5 * v.wall_px), wall));
    CHECK(pbtest::near(img.at(x, raised - 3.0), bg));
    // below the raised floor band: no longer a wall at y = 0's band
    CHECK_FALSE(pbtest::near(img.at(x, v.bottom + 0.5 * v.wall_px), wall));

    // the left side: dashes (some lit, some outside colour); the right: a solid band
    int lit = 0, gap = 0, right_wall = 0, samples = 0;
    for (double y = v.top + 2; y < v.bottom - 2; y += 1.0, ++samples) {
        const auto c = img.at(v.left - 0.5 * v.wall_px, y);
        if (pbtest::distance(c, outside) > 40) ++lit;
        if (pbtest::near(c, outside)) ++gap;
        if (pbtest::near(img.at(v.right + 0.5 * v.wall_px, y), wall)) ++right_wall;
    }
    CHECK(lit > samples / 5);
    CHECK(gap > samples / 5);
    CHECK(right_wall == samples);
}

TEST_CASE("a concave polygon is triangulated into n - 2 triangles covering its area") {
    // an L: area 0.3 * 0.1 + 0.1 * 0.2 = 0.05
    const std::vector<pb::Vec2> L = {{0, 0}, {0.3, 0}, {0.3, 0.1}, {0.1, 0.1}, {0.1, 0.3}, {0, 0.3}};
    for (bool reversed : {false, true}) {
        std::vector<pb::Vec2> p = L;
        if (reversed) std::reverse(p.begin(), p.end());
        const auto tri = triangulate_polygon(p);
        REQUIRE(tri.size() == 3 * (p.size() - 2));
        double area = 0;
        for (std::size_t k = 0; k < tri.size(); k += 3) {
            const pb::Vec2 a = p[tri[k]], b = p[tri[k + 1]], c = p[tri[k + 2]];
            area += std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()) / 2;
        }
        CHECK(area == doctest::Approx(0.05));
    }
}

TEST_CASE("picking a wall for a drag: on a capsule, inside a polygon, at its moved position; translation") {
    pb::Scene sc = obstacle_scene();  // 0: triangle, 1: thick segment y = 0.6, 2: thin segment
    const double slack = 0.005;
    CHECK(wall_at(sc, 0.0, {0.225, 0.18}, slack) == 0);         // inside the triangle
    CHECK(wall_at(sc, 0.0, {0.65, 0.6 + 0.018}, slack) == 1);   // within the capsule's radius 0.02
    CHECK(wall_at(sc, 0.0, {0.65, 0.6 + 0.024}, slack) == 1);   // within the slack beyond it
    CHECK(wall_at(sc, 0.0, {0.65, 0.6 + 0.03}, slack) == -1);
    CHECK(wall_at(sc, 0.0, {0.65, 0.25 + 0.003}, slack) == 2);  // the thin one, by the slack
    CHECK(wall_at(sc, 0.0, {0.9, 0.45}, slack) == -1);          // empty space
    CHECK(wall_at(sc, 0.0, {0.2, 0.62}, slack) == -1);          // an inlet is not a wall

    // a wall oscillating in x: picked where it is drawn at t = 1/(4f)
    sc.walls[1].amplitude = {0.1, 0.0};
    sc.walls[1].frequency = 1.0;
    CHECK(wall_at(sc, 0.25, {0.85, 0.6}, slack) == 1);
    CHECK(wall_at(sc, 0.25, {0.55, 0.6}, slack) == -1);

    // the drag: every point moves by the mouse's displacement
    translate_wall(sc.walls[0], {0.3, 0.2});
    CHECK(sc.walls[0].points[0].x() == doctest::Approx(0.4));
    CHECK(sc.walls[0].points[2].y() == doctest::Approx(0.55));
    CHECK(wall_at(sc, 0.0, {0.225, 0.18}, slack) == -1);
    CHECK(wall_at(sc, 0.0, {0.525, 0.38}, slack) == 0);
}

TEST_CASE("obstacles are drawn over the particles, inlets under them") {
    pb::Scene sc = obstacle_scene();
    pb::State s;
    // a disk straddling the thick segment (y = 0.6), one inside the inlet region
    s.add({0.65, 0.6}, {0.0, 0.0}, 0.04, 1.0, 0.4, 0.0, 0.0);
    s.add({0.2, 0.62}, {0.0, 0.0}, 0.04, 1.0, 0.4, 0.0, 0.0);
    s.add({0.07, 0.75}, {0.0, 0.0}, 0.03, 1.0, 0.4, 0.0, 0.0);  // on the inlet's edge
    DrawOptions o;
    o.show_spot = false;
    const int w = 500, h = 400;
    Image img;
    img.w = w;
    img.h = h;
    img.rgba = pbtest::renderer().render_frame_rgba(s, sc, o, nullptr, w, h);
    const auto dir = std::filesystem::temp_directory_path() / "pb_test_render";
    write_png((dir / "walls_particles.png").string(), w, h, img.rgba);
    const BoxView v = pbtest::renderer().last_view();
    auto at = [&](double x, double y) { return img.at(v.to_pixel({x, y}).x(), v.to_pixel({x, y}).y()); };
    const auto disk = pbtest::to8(o.flat_color), wall = pbtest::to8(o.wall_color);
    CHECK(pbtest::near(at(0.65, 0.6), wall));          // the wall covers the disk
    CHECK(pbtest::near(at(0.65, 0.6 + 0.03), disk));   // beyond the capsule, the disk
    CHECK(pbtest::near(at(0.2, 0.62), disk));
    CHECK(pbtest::near(at(0.07, 0.75), disk));          // the inlet's dashes are beneath
    CHECK(pbtest::renderer().last_stats().instances == 3);
}
