#include "boundary.hpp"

namespace pb {

const char* to_string(BoxSide side) {
    switch (side) {
        case BoxSide::Left: return "left";
        case BoxSide::Right: return "right";
        case BoxSide::Floor: return "floor";
        default: return "ceiling";
    }
}

void BoundaryModel::build(const Scene& scene) {
    width_ = scene.box.width;
    height_ = scene.box.height;
    const bool periodic = scene.box.boundary == Boundary::Periodic;
    periodic_x_ = periodic_y_ = periodic;
    report_walls_ = !periodic && scene.box.wall_model == WallModel::Report;
    walls_.clear();
    box_sides_ = false;
    for (auto& k : side_element_) k = -1;
    // the sides of the walled axes, in the order of physics.md 3.1's table
    open_sides_ = false;
    const SideParams* sides[4] = {&scene.box.left, &scene.box.right, &scene.box.floor, &scene.box.ceiling};
    auto add_side = [&](BoxSide side) {
        // an open side is no wall element: particles cross it and leave (open_boundaries.hpp)
        if (sides[static_cast<int>(side)]->kind == SideKind::Open) {
            open_sides_ = true;
            return;
        }
        WallElement w;
        w.kind = WallElement::Kind::BoxSide;
        w.side = side;
        w.restitution = scene.collision.wall_restitution;
        w.friction = scene.collision.wall_friction;
        side_element_[static_cast<int>(side)] = static_cast<std::int32_t>(walls_.size());
        box_sides_ = true;
        walls_.push_back(w);
    };
    if (!periodic_x_) {
        add_side(BoxSide::Left);
        add_side(BoxSide::Right);
    }
    if (!periodic_y_) {
        add_side(BoxSide::Floor);
        add_side(BoxSide::Ceiling);
    }
}

}  // namespace pb
