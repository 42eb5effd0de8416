// The flow drawn beneath the particles (render/flow_arrows.hpp): the samples
// are the flow at the grid's cell centres, and each arrow points along the
// fluid velocity with a length in proportion to its speed.

#include "render/flow_arrows.hpp"
#include "render/particle_renderer.hpp"

#include <doctest/doctest.h>

#include <cmath>

using pb::Vec2;

TEST_CASE("flow arrows: samples at cell centres, arrows along the velocity, the fastest 0.85 of the spacing") {
    pb::Scene scene;
    scene.box.width = 0.2;
    scene.box.height = 0.1;
    scene.fluid.flow = pb::FlowKind::Shear;  // u = (rate (y - H/2), 0): right above mid-height, left below
    scene.fluid.flow_shear_rate = 2.0;
    const pb::FlowField flow(scene);
    const auto samples = pb::render::sample_flow(flow, scene.box, 0.0, 8, 4);
    REQUIRE(samples.points.size() == 8 * 4);
    CHECK(samples.spacing == doctest::Approx(0.025));
    for (std::size_t k = 0; k < samples.points.size(); ++k)
        CHECK(samples.velocities[k].x() == doctest::Approx(2.0 * (samples.points[k].y() - 0.05)));

    const pb::render::BoxView view = pb::render::fit_box(scene.box, 800, 400, pb::render::DrawOptions{});
    const auto lines = pb::render::flow_arrow_lines(samples, view, pb::render::kFlowArrowColor);
    REQUIRE(lines.size() == 3 * samples.points.size());  // shaft and two head strokes each
    double longest = 0.0;
    for (std::size_t k = 0; k < samples.points.size(); ++k) {
        const auto& shaft = lines[3 * k];
        const Vec2 d = shaft.b - shaft.a;
        longest = std::max(longest, d.norm());
        // image y is down, the flow here is along x: the shaft is horizontal, pointing with u_x
        CHECK(std::abs(d.y()) <= 1e-9);
        CHECK((d.x() > 0) == (samples.velocities[k].x() > 0));
        const double expected = 0.85 * view.to_pixels(0.025) * std::abs(samples.velocities[k].x()) / 0.075;
        CHECK(d.norm() == doctest::Approx(expected));
    }
    CHECK(longest == doctest::Approx(0.85 * view.to_pixels(0.025)));

    // a narrow channel keeps at least min_per_side rows: 40 x 5 in a 1 x 0.025 m box
    pb::BoxParams channel = scene.box;
    channel.width = 1.0;
    channel.height = 0.025;
    const auto narrow = pb::render::sample_flow(flow, channel, 0.0, 40, 5);
    CHECK(narrow.points.size() == 40 * 5);
    CHECK(narrow.spacing == doctest::Approx(0.005));

    scene.fluid.flow = pb::FlowKind::Still;
    CHECK(pb::render::flow_arrow_lines(pb::render::sample_flow(pb::FlowField(scene), scene.box, 0.0), view,
                                       pb::render::kFlowArrowColor)
              .empty());
}
