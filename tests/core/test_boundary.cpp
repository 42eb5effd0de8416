// The boundary module (core/boundary.hpp): the box sides of physics.md 3.1 as
// wall elements, the gap and normal of a particle, clamping, the inside test,
// the minimum image and the periodic wrap -- including at extreme coordinates.
#include "test_helpers.hpp"

#include "core/boundary.hpp"
#include "core/rng.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

using pb::BoxSide;
using pb::Vec2;

namespace {

pb::Scene box_scene(double width, double height, const char* boundary) {
    return pb::load_scene("friction", {"box.width=" + pb::format_number(width),
                                       "box.height=" + pb::format_number(height),
                                       std::string("box.boundary=\"") + boundary + "\"",
                                       "collision.wall_restitution=0.7", "collision.wall_friction=0.3",
                                       "particles.count=1"});
}

constexpr BoxSide kSides[] = {BoxSide::Left, BoxSide::Right, BoxSide::Floor, BoxSide::Ceiling};

}  // namespace

TEST_CASE("boundary: a walled box is its four sides, each with the scene's wall restitution and friction") {
    const pb::BoundaryModel b(box_scene(0.8, 0.5, "walls"));
    REQUIRE(b.wall_count() == 4);
    for (std::size_t k = 0; k < 4; ++k) {
        // the element order is the table's, so element k is the old side k
        CHECK(b.walls()[k].side == kSides[k]);
        CHECK(b.walls()[k].restitution == 0.7);
        CHECK(b.walls()[k].friction == 0.3);
    }
    CHECK_FALSE(b.periodic());
    CHECK(std::string(pb::to_string(BoxSide::Ceiling)) == "ceiling");

    // a periodic box has no wall to touch, and both axes wrap
    const pb::BoundaryModel p(box_scene(0.8, 0.5, "periodic"));
    CHECK(p.wall_count() == 0);
    CHECK(p.periodic_x());
    CHECK(p.periodic_y());
}

TEST_CASE("boundary: normal, tangent and gap follow physics.md 3.1 on every side") {
    const double W = 0.8, H = 0.5, r = 0.02;
    const pb::BoundaryModel b(box_scene(W, H, "walls"));
    // the normal points from the particle towards the wall; t0 = z x n
    for (BoxSide side : kSides) {
        const Vec2 n = pb::side_normal(side), t = pb::side_tangent(side);
        CHECK(n.norm() == 1.0);
        CHECK(t == Vec2(-n.y(), n.x()));
        // along_inward is the component along -n, exactly
        const Vec2 v(0.3, -0.7);
        CHECK(pb::along_inward(side, v) == -n.dot(v));
        CHECK(pb::side_axis(side) == (n.x() != 0.0 ? 0 : 1));
    }
    // a particle at (x, y): its gaps are its distances to the walls minus r
    const Vec2 x(0.1, 0.45);
    const double expected[4] = {0.1 - r, W - r - 0.1, 0.45 - r, H - r - 0.45};
    for (std::size_t k = 0; k < 4; ++k) {
        const pb::WallGap c = b.contact(k, x, r);
        CHECK(c.gap == expected[k]);
        CHECK(b.gap(k, x, r) == c.gap);
        CHECK(c.normal == pb::side_normal(kSides[k]));
        // moving the particle a distance s along the normal closes the gap by s
        const double s = 0.01;
        CHECK(b.gap(k, Vec2(x + s * c.normal), r) == doctest::Approx(c.gap - s).epsilon(1e-12));
    }
    // penetrating the ceiling by 0.005 m: gap -0.005, and put_at_contact makes it 0 exactly
    Vec2 deep(0.4, H - r + 0.005);
    CHECK(b.gap(3, deep, r) == doctest::Approx(-0.005).epsilon(1e-9));
    b.put_at_contact(3, deep, r);
    CHECK(b.gap(3, deep, r) == 0.0);
    CHECK(deep.x() == 0.4);
}

TEST_CASE("boundary: the contact search finds exactly the penetrated elements, with their gaps") {
    const double W = 0.8, H = 0.5;
    const pb::BoundaryModel b(box_scene(W, H, "walls"));
    pb::Rng rng(3);
    int found_total = 0;
    for (int k = 0; k < 20000; ++k) {
        // centres in and a little beyond the box, radii up to a quarter of it
        const Vec2 x(rng.uniform(-0.1, W + 0.1), rng.uniform(-0.1, H + 0.1));
        const double r = rng.uniform(0.001, 0.2);
        std::vector<std::pair<std::size_t, double>> found;
        b.for_each_penetration(x, r, [&](std::size_t e, double gap) { found.emplace_back(e, gap); });
        std::vector<std::pair<std::size_t, double>> expected;
        for (std::size_t e = 0; e < b.wall_count(); ++e)
            if (b.gap(e, x, r) < 0.0) expected.emplace_back(e, b.gap(e, x, r));
        CHECK(found == expected);
        found_total += static_cast<int>(found.size());
    }
    CHECK(found_total > 1000);
    // a periodic box has nothing to penetrate
    const pb::BoundaryModel p(box_scene(W, H, "periodic"));
    int calls = 0;
    p.for_each_penetration(Vec2(-1.0, -1.0), 0.1, [&](std::size_t, double) { ++calls; });
    CHECK(calls == 0);
}

TEST_CASE("boundary: clamping puts a centre back to contact; the inside test sees only centres beyond a wall") {
    const double W = 0.8, H = 0.5, r = 0.02;
    const pb::BoundaryModel b(box_scene(W, H, "walls"));
    const double huge = std::numeric_limits<double>::max();
    const Vec2 outside[] = {{-1.0, 0.2}, {2.0, 0.2}, {0.3, -3.0}, {0.3, 9.0}, {-huge, huge}, {1e-300, -1e-300}};
    for (Vec2 x : outside) {
        CHECK_FALSE(b.inside(x));
        b.clamp_to_walls(x, r);
        CHECK(b.inside(x));
        for (std::size_t k = 0; k < 4; ++k) CHECK(b.gap(k, x, r) >= 0.0);
    }
    // a centre within r of a wall has not left the box (the contact models' tolerance)
    CHECK(b.inside(Vec2(0.0, 0.0)));
    CHECK(b.inside(Vec2(W, H)));
    CHECK(b.inside(Vec2(0.5 * r, 0.3)));
    CHECK_FALSE(b.inside(Vec2(std::nextafter(0.0, -1.0), 0.3)));
    CHECK_FALSE(b.inside(Vec2(std::nextafter(W, 2.0), 0.3)));
    CHECK_FALSE(b.inside(Vec2(std::nan(""), 0.3)));
    // margin 0 (the report's wall rule): back into the closed box only
    Vec2 x(-0.5, 0.7);
    b.clamp_to_walls(x, 0.0);
    CHECK(x == Vec2(0.0, H));
    // a box narrower than the particle has no contact position: left alone
    Vec2 y(0.3, 0.2);
    b.clamp_to_walls(y, 0.5);
    CHECK(y.x() == 0.3);
    // a periodic box is not clamped (the wrap takes care of it)
    const pb::BoundaryModel p(box_scene(W, H, "periodic"));
    Vec2 z(-0.1, 0.6);
    p.clamp_to_walls(z, r);
    CHECK(z == Vec2(-0.1, 0.6));
}

TEST_CASE("boundary: the minimum image is the nearest image, and the wrap lands in [0, L)") {
    const double W = 0.8, H = 0.5;
    const pb::BoundaryModel p(box_scene(W, H, "periodic"));
    pb::Rng rng(7);
    for (int k = 0; k < 10000; ++k) {
        const Vec2 a(rng.uniform(0.0, W), rng.uniform(0.0, H));
        const Vec2 c(rng.uniform(0.0, W), rng.uniform(0.0, H));
        const Vec2 d = p.min_image(c - a);
        CHECK(std::abs(d.x()) <= 0.5 * W);
        CHECK(std::abs(d.y()) <= 0.5 * H);
        // it is the separation to some image: differs from c - a by whole periods
        const double kx = (c.x() - a.x() - d.x()) / W, ky = (c.y() - a.y() - d.y()) / H;
        CHECK(std::abs(kx - std::round(kx)) < 1e-12);
        CHECK(std::abs(ky - std::round(ky)) < 1e-12);
        // and no image is nearer
        for (int ix = -1; ix <= 1; ++ix)
            for (int iy = -1; iy <= 1; ++iy)
                CHECK(d.squaredNorm() <= Vec2(d.x() + ix * W, d.y() + iy * H).squaredNorm() * (1.0 + 1e-12));
        // antisymmetric
        CHECK(p.min_image(a - c) == -d);
    }
    // walls: the separation is untouched
    const pb::BoundaryModel b(box_scene(W, H, "walls"));
    CHECK(b.min_image(Vec2(0.7, -0.45)) == Vec2(0.7, -0.45));
    CHECK(pb::separation(Vec2(0.05, 0.1), Vec2(0.75, 0.1), box_scene(W, H, "periodic").box).x() ==
          doctest::Approx(-0.1).epsilon(1e-12));

    // the wrap, from near and far, and at the edges of the representable range
    const double far[] = {-1e-300, -0.0, 0.0, std::nextafter(W, 0.0), W, 1.5 * W, -3.25 * W, 1e12,
                          -1e12, -std::numeric_limits<double>::denorm_min(), std::nextafter(0.0, -1.0)};
    for (double q : far) {
        Vec2 x(q, q);
        p.wrap(x);
        INFO("q = " << q);
        CHECK(x.x() >= 0.0);
        CHECK(x.x() < W);
        CHECK(x.y() >= 0.0);
        CHECK(x.y() < H);
        CHECK(p.inside(x));
    }
    // inside the box the wrap changes nothing, bit for bit
    for (int k = 0; k < 1000; ++k) {
        const Vec2 x(rng.uniform(0.0, W), rng.uniform(0.0, H));
        Vec2 y = x;
        p.wrap(y);
        CHECK(y == x);
    }
    // a tiny negative whose wrap rounds up to exactly L becomes 0
    double q = -std::numeric_limits<double>::denorm_min();
    pb::wrap_coordinate(q, W);
    CHECK(q == 0.0);
    // the round-off clamp of the event-driven stepper keeps a centre strictly below L
    Vec2 edge(W, H);
    p.clamp_periodic(edge);
    CHECK(edge.x() < W);
    CHECK(edge.y() < H);
}
