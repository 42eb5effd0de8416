// The flowing fluid (physics.md 12) drawn beneath the particles: arrows of the
// fluid velocity on a regular grid of sample points. The samples are plain
// arrays (points and velocities), taken by the caller from core's FlowField
// (sample_flow); flow_arrow_lines turns them into lines for WallRenderer (no
// GL, testable).
#pragma once

#include "wall_renderer.hpp"

#include "core/flow_field.hpp"

#include <vector>

namespace pb::render {

struct FlowSamples {
    std::vector<pb::Vec2> points;      // m, box coordinates
    std::vector<pb::Vec2> velocities;  // m/s, the fluid there
    double spacing = 0.0;              // m between neighbouring points
};

// The flow at time t on a grid of about per_side points along the box's
// longer side and at least min_per_side along the shorter (a narrow channel
// still shows its profile), at cell centres, so none lies on a wall.
FlowSamples sample_flow(const pb::FlowField& flow, const pb::BoxParams& box, double t, int per_side = 16,
                        int min_per_side = 5);

// Each sample as an arrow (a shaft and two head strokes) in view pixels, the
// fastest 0.85 of the spacing long, the others in proportion (a still sample
// draws nothing). Empty when every sample is at rest.
std::vector<WallLine> flow_arrow_lines(const FlowSamples& samples, const BoxView& view, const Rgb& color,
                                       float alpha = 0.55f);

inline const Rgb kFlowArrowColor{0.55f, 0.60f, 0.72f};

}  // namespace pb::render
