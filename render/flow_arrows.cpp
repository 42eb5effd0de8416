#include "flow_arrows.hpp"

#include <algorithm>
#include <cmath>

namespace pb::render {

FlowSamples sample_flow(const pb::FlowField& flow, const pb::BoxParams& box, double t, int per_side,
                        int min_per_side) {
    FlowSamples out;
    const double longer = std::max(box.width, box.height);
    out.spacing = longer / std::max(1, per_side);
    const int least = std::max(1, min_per_side);
    const int nx = std::max(least, int(std::lround(box.width / out.spacing)));
    const int ny = std::max(least, int(std::lround(box.height / out.spacing)));
    const double dx = box.width / nx, dy = box.height / ny;
    out.spacing = std::min(dx, dy);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const pb::Vec2 p((i + 0.5) * dx, (j + 0.5) * dy);
            out.points.push_back(p);
            out.velocities.push_back(flow.velocity(p, t));
        }
    return out;
}

std::vector<WallLine> flow_arrow_lines(const FlowSamples& samples, const BoxView& view, const Rgb& color,
                                       float alpha) {
    std::vector<WallLine> lines;
    double fastest = 0.0;
    for (const auto& v : samples.velocities) fastest = std::max(fastest, v.norm());
    if (!(fastest > 0.0)) return lines;
    const double longest_px = 0.85 * view.to_pixels(samples.spacing);
    const double half_width = std::max(0.6, longest_px / 40.0);
    for (std::size_t k = 0; k < samples.points.size(); ++k) {
        const pb::Vec2& v = samples.velocities[k];
        const double length = longest_px * v.norm() / fastest;
        if (length < 2.0 * half_width) continue;
        // pixels have y down: the arrow's direction flips its y
        const pb::Vec2 dir(v.x() / v.norm(), -v.y() / v.norm());
        const pb::Vec2 centre = view.to_pixel(samples.points[k]);
        const pb::Vec2 tail = centre - 0.5 * length * dir, tip = centre + 0.5 * length * dir;
        const double head = std::min(0.35 * length, 0.3 * longest_px);
        const pb::Vec2 back = -dir * head, side = pb::Vec2(-dir.y(), dir.x()) * (0.5 * head);
        lines.push_back({tail, tip, half_width, color, alpha});
        lines.push_back({tip, tip + back + side, half_width, color, alpha});
        lines.push_back({tip, tip + back - side, half_width, color, alpha});
    }
    return lines;
}

}  // namespace pb::render
