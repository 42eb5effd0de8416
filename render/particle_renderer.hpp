// Draws a core state: the box (interior, walls as a frame around it) fitted to
// the viewport with the box's aspect ratio kept, and every particle as an
// antialiased disk at its true radius with a light spot showing its angle.
// All particles are one instanced draw call.
#pragma once

#include "colormap.hpp"
#include "gl_loader.hpp"

#include "core/scene.hpp"
#include "core/state.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace pb::render {

enum class ColorMode {
    Flat,   // every particle DrawOptions::flat_color
    Speed,  // |v| through viridis, [0, speed_max]
    Spin,   // omega through blue-white-red, [-omega_max, omega_max]
    Group,  // the particle's population (State::group) in the group palette, a legend of group_names
};

struct DrawOptions {
    ColorMode color_mode = ColorMode::Flat;
    Rgb flat_color{0.30f, 0.62f, 0.92f};
    double speed_max = 0.0;   // m/s, top of the speed scale; 0: the state's largest speed
    double omega_max = 0.0;   // rad/s, half-width of the spin scale; 0: the state's largest |omega|
    // A fixed scale (both finite, lo < hi): overrides speed_max / omega_max.
    double range_lo = NAN, range_hi = NAN;
    std::vector<std::string> group_names;  // Group: the legend's names, by population ("": left out)
    bool show_spot = true;    // the light spot at half radius in the angle direction
    // Small disks (whole disk within the image margin) as GL points, one
    // vertex each instead of an instanced quad of four: the same coverage
    // formula, a quarter of the vertex work and half the primitives, which
    // is what software GL (llvmpipe) spends its time on with many particles.
    // The window sets it; frames keep the quads.
    bool small_disks_as_points = false;
    bool color_bar = true;    // reserve room for (and, with an overlay pass, draw) a colour bar
    Rgb background{0.12f, 0.13f, 0.16f};  // box interior
    Rgb outside{0.06f, 0.06f, 0.08f};     // letterbox around the box
    Rgb wall_color{0.78f, 0.79f, 0.82f};
    float wall_px = 0.0f;     // wall frame thickness; 0: automatic (about 1/200 of the image)
    // A flowing fluid's samples (flow_arrows.hpp), drawn as arrows beneath the
    // particles; null: none. Not owned.
    const struct FlowSamples* flow = nullptr;
    // Room kept free outside the box (beyond the margin) for an info panel,
    // px: the box shrinks or moves so that nothing is drawn there.
    double reserve_left = 0.0, reserve_top = 0.0, reserve_bottom = 0.0;
};

// The colour scale actually used for a state: value range and unit.
struct ColorRange {
    double lo = 0.0, hi = 1.0;
    Colormap map = Colormap::Viridis;
    std::string label;  // "speed" | "spin" | "group"
    std::string unit;   // "m/s" | "rad/s" | ""
    std::vector<std::string> categories;  // Group: a legend of these names instead of a bar
};
// The range of DrawOptions' colour mode for this state (Flat: an unused 0..1).
ColorRange resolve_color_range(const pb::State& state, const DrawOptions& options);

// Where the box lands in an image of width x height pixels. Pixel coordinates
// have the origin at the top-left image corner and y down; pixel (i, j) covers
// [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5). Box coordinates
// are metres with the origin at the bottom-left box corner and y up.
struct BoxView {
    int width = 0, height = 0;    // image, px
    double scale = 1.0;           // px per m
    double left = 0.0, top = 0.0; // box interior's top-left corner, px
    double right = 0.0, bottom = 0.0;
    double wall_px = 2.0;         // frame thickness, drawn outside the interior
    double margin = 0.0;          // px kept clear at the image edges
    float font_px = 13.0f;        // text size the overlay uses at this image size
    bool has_color_bar = false;
    double bar_x0 = 0, bar_y0 = 0, bar_x1 = 0, bar_y1 = 0;  // colour bar rect, px

    pb::Vec2 to_pixel(const pb::Vec2& box_m) const {
        return {left + box_m.x() * scale, bottom - box_m.y() * scale};
    }
    pb::Vec2 to_box(const pb::Vec2& pixel) const {
        return {(pixel.x() - left) / scale, (bottom - pixel.y()) / scale};
    }
    double to_pixels(double length_m) const { return length_m * scale; }
};

// The layout draw() uses: centred, a small margin, the box aspect ratio kept,
// room on the right for a colour bar when the mode has one.
BoxView fit_box(const pb::BoxParams& box, int width_px, int height_px,
                const DrawOptions& options);

// Text size for overlays at an image size (ImGui font pixels).
float frame_font_px(int width_px, int height_px);

class WallRenderer;

struct DrawStats {
    int draw_calls = 0;   // GL draw calls of the last draw()
    int instances = 0;    // disks drawn (periodic ghosts included)
    bool points = false;  // drawn as GL points (DrawOptions::small_disks_as_points)
};

class ParticleRenderer {
public:
    ParticleRenderer();
    ~ParticleRenderer();  // frees GL objects: destroy while the context is alive
    ParticleRenderer(const ParticleRenderer&) = delete;
    ParticleRenderer& operator=(const ParticleRenderer&) = delete;

    // Creates programs, buffers and colour map textures in the current
    // context. gl must outlive the renderer. Throws std::runtime_error.
    void init(const GlFunctions& gl);
    void shutdown();
    bool initialized() const { return gl_ != nullptr; }

    // Draws into the current framebuffer over its whole viewport_w x
    // viewport_h and returns the layout used. Leaves blending on.
    BoxView draw(const pb::State& state, const pb::BoxParams& box,
                 const DrawOptions& options, int viewport_w, int viewport_h);
    // The same with the scene's walls, outlets and inlets (wall_renderer.hpp),
    // moving ones where they are at state.time.
    BoxView draw(const pb::State& state, const pb::Scene& scene,
                 const DrawOptions& options, int viewport_w, int viewport_h);

    const DrawStats& stats() const { return stats_; }

private:
    const GlFunctions* gl_ = nullptr;
    GLuint disk_program_ = 0, rect_program_ = 0;
    GLuint point_program_ = 0, point_vao_ = 0;  // small_disks_as_points
    GLuint disk_vao_ = 0, quad_vbo_ = 0, instance_vbo_ = 0;
    GLuint rect_vao_ = 0, rect_vbo_ = 0;
    GLuint colormap_tex_[3] = {0, 0, 0};  // Viridis, BlueRed, Groups
    GLint u_disk_viewport_ = -1, u_disk_origin_ = -1, u_disk_scale_ = -1,
          u_disk_value_ = -1, u_disk_use_map_ = -1, u_disk_flat_ = -1,
          u_disk_spot_ = -1, u_disk_map_ = -1;
    GLint u_rect_viewport_ = -1, u_rect_color_ = -1;
    GLint u_point_viewport_ = -1, u_point_origin_ = -1, u_point_scale_ = -1, u_point_value_ = -1,
          u_point_use_map_ = -1, u_point_flat_ = -1, u_point_spot_ = -1, u_point_map_ = -1;
    std::vector<float> instances_;  // (M x 5): x m, y m, r m, angle rad, colour value
    DrawStats stats_;
    std::unique_ptr<WallRenderer> walls_;

    BoxView draw_scene(const pb::State& state, const pb::BoxParams& box, const pb::Scene* scene,
                       const DrawOptions& options, int vw, int vh);
    void draw_rects(const float* xy_px, int vertex_count, const Rgb& color, int vw, int vh);
};

}  // namespace pb::render
