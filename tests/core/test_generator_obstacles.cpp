// The generator keeps clear of [[wall]] obstacles (issue #12): particles
// generated at the start ([particles] random or grid, [[group]] in a region or
// the whole box) never touch a segment, a polyline or a thick polygon, and
// never lie inside a closed polygon. The check is an independent one: the
// distance from each centre to each segment by its own arithmetic here, and
// the inside of the polygons from their coordinates, not the generator's
// query.
#include "core/builtin_scenes.hpp"
#include "core/generator.hpp"
#include "core/init.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using pb::Vec2;

namespace {

// Distance from x to the segment a-b.
double segment_distance(const Vec2& x, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double s = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + s * d - x).norm();
}

struct Segment {
    Vec2 a, b;
    double thickness;
};

std::vector<Segment> segments_of(const pb::Scene& scene) {
    std::vector<Segment> out;
    for (const pb::WallParams& w : scene.walls) {
        const auto& p = w.points;
        const bool closed = w.kind == pb::WallShape::Polygon;
        const std::size_t n = closed ? p.size() : p.size() - 1;
        for (std::size_t i = 0; i < n; ++i) out.push_back({p[i], p[(i + 1) % p.size()], w.thickness});
    }
    return out;
}

// The smallest gap between any particle's surface and any obstacle's
// (centre-to-core distance minus radius minus thickness), m.
double smallest_wall_gap(const pb::Scene& scene, const pb::State& s) {
    double smallest = INFINITY;
    for (const Segment& seg : segments_of(scene))
        for (std::size_t i = 0; i < s.size(); ++i)
            smallest = std::min(smallest, segment_distance(s.position[i], seg.a, seg.b) - s.radius[i] - seg.thickness);
    return smallest;
}

// Obstacles across the whole box: a thick segment through the middle, a
// zigzag polyline, a thick triangle and a thin axis-aligned square (its
// inside is x in (0.30, 0.42), y in (0.06, 0.18)).
const char* kObstacles = R"(
[[wall]]
kind = "segment"
a = [0.02, 0.25]
b = [0.30, 0.33]
thickness = 0.006
[[wall]]
kind = "polyline"
points = [[0.05, 0.45], [0.15, 0.38], [0.25, 0.45], [0.35, 0.38], [0.45, 0.45]]
[[wall]]
kind = "polygon"
points = [[0.06, 0.06], [0.20, 0.06], [0.13, 0.18]]
thickness = 0.004
[[wall]]
kind = "polygon"
points = [[0.30, 0.06], [0.42, 0.06], [0.42, 0.18], [0.30, 0.18]]
)";

std::string obstacle_scene(const std::string& particles, const std::string& groups) {
    return std::string("name = \"obstacles\"\n[box]\nwidth = 0.5\nheight = 0.5\n[particles]\n") + particles +
           "\n[forces]\ngravity = [0.0, -9.81]\n" + groups + kObstacles;
}

bool inside_square(const Vec2& x) { return x.x() > 0.30 && x.x() < 0.42 && x.y() > 0.06 && x.y() < 0.18; }

}  // namespace

TEST_CASE("generator: particles and groups never touch an obstacle nor lie inside a polygon, for many seeds") {
    const std::string groups = R"(
[[group]]
name = "band"
count = 60
radius = 0.006
layout = "random"
region = [0.0, 0.2, 0.5, 0.5]
[[group]]
name = "lattice"
count = 30
radius = 0.005
layout = "grid"
region = [0.25, 0.0, 0.5, 0.25]
)";
    const std::string particles =
        "count = 150\nlayout = \"random\"\nradius_min = 0.004\nradius_max = 0.01\nmax_speed = 0.1";
    for (int seed = 1; seed <= 40; ++seed) {
        CAPTURE(seed);
        const pb::Scene scene = pb::parse_scene(obstacle_scene(particles, groups), "obstacles.toml",
                                                {"particles.seed=" + std::to_string(seed)});
        const pb::State s = pb::make_initial_state(scene);
        REQUIRE(s.size() == 240);
        // the closest may touch within the placement gap of 1e-6 r, no closer
        CHECK(smallest_wall_gap(scene, s) > 0.0);
        for (std::size_t i = 0; i < s.size(); ++i) CHECK_FALSE(inside_square(s.position[i]));
        // the random ones did reach the obstacles' neighbourhood: the test
        // would fail if they overlapped
        CHECK(smallest_wall_gap(scene, s) < 0.003);
    }
}

TEST_CASE("generator: without avoiding them, the same scenes would overlap the obstacles") {
    // the check above can fail: the same draws in the same box without the
    // obstacles put particles across them
    const std::string particles =
        "count = 150\nlayout = \"random\"\nradius_min = 0.004\nradius_max = 0.01\nmax_speed = 0.1";
    pb::Scene with = pb::parse_scene(obstacle_scene(particles, ""), "obstacles.toml");
    pb::Scene without = with;
    without.walls.clear();
    CHECK(smallest_wall_gap(with, pb::make_initial_state(without)) < 0.0);
    CHECK(smallest_wall_gap(with, pb::make_initial_state(with)) > 0.0);
}

TEST_CASE("generator: the grid layout skips the sites an obstacle covers") {
    const pb::Scene scene =
        pb::parse_scene(obstacle_scene("count = 200\nlayout = \"grid\"\nradius = 0.008", ""), "grid.toml");
    const pb::State s = pb::make_initial_state(scene);
    REQUIRE(s.size() == 200);
    CHECK(smallest_wall_gap(scene, s) > 0.0);
    for (std::size_t i = 0; i < s.size(); ++i) CHECK_FALSE(inside_square(s.position[i]));
    // on the grid still: every centre on one of the full grid's sites
    const std::vector<Vec2> sites = pb::grid_positions(scene.box, pb::grid_capacity(scene.box, 0.008), 0.008);
    for (std::size_t i = 0; i < s.size(); ++i)
        CHECK(std::find(sites.begin(), sites.end(), s.position[i]) != sites.end());
}

TEST_CASE("generator: the built-in hopper and silo filled at the start keep clear of their walls") {
    for (const char* name : {"hopper", "silo"}) {
        CAPTURE(name);
        for (int seed = 1; seed <= 10; ++seed) {
            const pb::Scene scene = pb::load_scene(name, {"particles.count=600", "particles.layout=\"random\"",
                                                          "particles.seed=" + std::to_string(seed)});
            pb::validate_scene(scene);
            const pb::State s = pb::make_initial_state(scene);
            REQUIRE(s.size() == 600);
            CHECK(smallest_wall_gap(scene, s) > 0.0);
        }
        // as shipped (no particles at the start, an inlet fills it) they are unchanged
        const pb::Scene shipped = pb::load_scene(name);
        CHECK(pb::make_initial_state(shipped).size() == 0);
    }
}

TEST_CASE("generator: a count the obstacles leave no room for is one clear error naming the key") {
    SUBCASE("a group whose region lies inside a polygon") {
        const std::string groups = R"(
[[group]]
name = "trapped"
count = 3
radius = 0.005
layout = "random"
region = [0.31, 0.07, 0.41, 0.17]
)";
        const pb::Scene scene = pb::parse_scene(obstacle_scene("count = 0", groups), "trapped.toml");
        try {
            pb::make_initial_state(scene);
            FAIL("no error");
        } catch (const pb::SceneError& e) {
            const std::string what = e.what();
            CHECK(what.rfind("trapped.toml: [[group]] #1 (\"trapped\") count = 3 does not fit its region: placed 0", 0) ==
                  0);
            CHECK(what.find("[[wall]] obstacle") != std::string::npos);
            CHECK(what.find('\n') == std::string::npos);
        }
    }
    SUBCASE("a grid that the obstacles leave too few sites for") {
        const long capacity = [] {
            pb::BoxParams box;
            box.width = box.height = 0.5;
            return pb::grid_capacity(box, 0.008);
        }();
        const pb::Scene scene = pb::parse_scene(
            obstacle_scene("count = " + std::to_string(capacity) + "\nlayout = \"grid\"\nradius = 0.008", ""),
            "grid.toml");
        try {
            pb::make_initial_state(scene);
            FAIL("no error");
        } catch (const pb::SceneError& e) {
            const std::string what = e.what();
            CHECK(what.rfind("grid.toml: particles.count = " + std::to_string(capacity) +
                                 " does not fit the grid layout: at most ",
                             0) == 0);
            CHECK(what.find("[[wall]] obstacle") != std::string::npos);
        }
    }
}
