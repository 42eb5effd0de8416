// The boundaries of a scene drawn at a time t: the box sides by kind (wall:
// the frame as before; periodic: dimmer; open: dashed), the [[wall]]
// obstacles as antialiased capsules of their thickness (polygons filled),
// outlets as highlighted segments and inlets as faint dashed rectangles.
// Moving walls and vibrating sides are drawn where core/scene.hpp's motion law
// (wall_displacement, side_displacement) puts them. wall_shapes() is the
// geometry (no GL, testable); WallRenderer draws its lines.
#pragma once

#include "gl_loader.hpp"
#include "particle_renderer.hpp"

#include "core/scene.hpp"

#include <vector>

namespace pb::render {

// A line of pixel width 2 * half_width with round caps (a capsule), in image
// pixels (BoxView coordinates: origin top-left, y down).
struct WallLine {
    pb::Vec2 a = pb::Vec2::Zero(), b = pb::Vec2::Zero();
    double half_width = 1.0;  // px
    Rgb color;
    float alpha = 1.0f;
};

struct WallShapes {
    std::vector<WallLine> under;      // beneath the particles: inlets
    std::vector<float> fill;          // polygon interiors, triangles (x, y px pairs)
    std::vector<WallLine> obstacles;  // [[wall]] outlines, over the particles
    std::vector<float> frame;         // box sides of kind wall, triangles
    std::vector<float> frame_dim;     // periodic sides, triangles
    std::vector<WallLine> top;        // open sides (dashes) and outlets, over everything
    Rgb fill_color, frame_color, frame_dim_color;
};

// Colours used for walls (fill is a darker tone of DrawOptions::wall_color).
inline const Rgb kOutletColor{1.00f, 0.62f, 0.18f};
inline const Rgb kInletColor{0.55f, 0.85f, 0.55f};

// What draw() paints for the box and, when scene is not null, its walls,
// outlets and inlets, at time t (s) in the layout view.
WallShapes wall_shapes(const pb::BoxParams& box, const pb::Scene* scene, double t, const BoxView& view,
                       const DrawOptions& options);

// Triangulates a simple polygon (either orientation) by ear clipping:
// indices into points, three per triangle; n - 2 triangles for n >= 3.
std::vector<int> triangulate_polygon(const std::vector<pb::Vec2>& points);

// Appends dashes along a -> b (dash and gap in px) as lines to out.
void dashed_line(std::vector<WallLine>& out, const pb::Vec2& a, const pb::Vec2& b, double dash_px,
                 double gap_px, double half_width, const Rgb& color, float alpha);

// Picking, for dragging an obstacle: the index of the [[wall]] of scene.walls
// drawn under p (box metres) at time t -- within slack_m of a segment's
// capsule or inside a polygon -- the nearest if several; -1 if none.
long wall_at(const pb::Scene& scene, double t, const pb::Vec2& p, double slack_m);
// Moves every point of a wall by delta (m): the drag of an obstacle.
void translate_wall(pb::WallParams& wall, const pb::Vec2& delta);

// Draws WallLines with one instanced call: a quad per line, the coverage of
// the capsule computed per pixel (antialiased edges, round caps).
class WallRenderer {
public:
    WallRenderer() = default;
    ~WallRenderer();  // frees GL objects: destroy while the context is alive
    WallRenderer(const WallRenderer&) = delete;
    WallRenderer& operator=(const WallRenderer&) = delete;

    void init(const GlFunctions& gl);
    void shutdown();
    // Into the current framebuffer of vw x vh px, blending on. Returns the
    // number of draw calls (0 or 1).
    int draw(const std::vector<WallLine>& lines, int vw, int vh);

private:
    const GlFunctions* gl_ = nullptr;
    GLuint program_ = 0, vao_ = 0, quad_vbo_ = 0, instance_vbo_ = 0;
    GLint u_viewport_ = -1;
    std::vector<float> instances_;
};

}  // namespace pb::render
