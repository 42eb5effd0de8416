#include "particle_renderer.hpp"

#include <string>
#include "flow_arrows.hpp"

#include "wall_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pb::render {

namespace {

// One instance per disk; the quad's corners span the disk plus 1 px for the
// antialiased edge. Positions arrive in metres and are mapped to pixels here
// with the same formula as BoxView::to_pixel.
const char* kDiskVertex = R"(#version 330 core
layout(location = 0) in vec2 corner;      // [-1, 1]^2
layout(location = 1) in vec4 disk;        // centre x, y (box coordinates, m), radius m, angle rad (ccw from +x)
layout(location = 2) in float value;      // colour value (speed or spin)
uniform vec2 viewport;                    // px
uniform vec2 origin;                      // pixel of box (0, 0): (left, bottom)
uniform float scale;                      // px per m
uniform vec2 value_map;                   // t = (value - x) * y
out vec2 local;                           // px from the centre, y down
flat out float radius;                    // px
flat out vec2 spot;                       // spot centre, px from the centre, y down
flat out float t;
void main() {
    // a disk never shrinks below a visible dot
    radius = max(disk.z * scale, 0.75);
    local = corner * (radius + 1.0);
    spot = 0.5 * radius * vec2(cos(disk.w), -sin(disk.w));
    t = clamp((value - value_map.x) * value_map.y, 0.0, 1.0);
    vec2 p = origin + vec2(disk.x, -disk.y) * scale + local;
    gl_Position = vec4(2.0 * p.x / viewport.x - 1.0, 1.0 - 2.0 * p.y / viewport.y, 0.0, 1.0);
}
)";

// Analytic antialiasing: coverage ramps from 1 to 0 over the pixel that
// straddles the edge (distance radius - 0.5 .. radius + 0.5).
// The shading both ways of drawing a disk share: coverage, colour and the
// orientation spot at `local` (px from the centre, y down).
const char* kDiskShading = R"(
flat in float radius;
flat in vec2 spot;
flat in float t;
uniform sampler2D colormap;
uniform int use_map;
uniform vec3 flat_color;
uniform float spot_size;                  // spot radius / disk radius (0: no spot)
out vec4 frag;
void shade(vec2 local) {
    float coverage = clamp(radius - length(local) + 0.5, 0.0, 1.0);
    if (coverage <= 0.0) discard;
    vec3 c = use_map != 0 ? texture(colormap, vec2(t * (255.0 / 256.0) + 0.5 / 256.0, 0.5)).rgb
                          : flat_color;
    // lighter spot; on an already light colour (white spin 0) a darker one
    float luma = dot(c, vec3(0.299, 0.587, 0.114));
    vec3 spot_color = luma > 0.8 ? c * 0.55 : mix(c, vec3(1.0), 0.55);
    float in_spot = clamp(spot_size * radius - length(local - spot) + 0.5, 0.0, 1.0);
    frag = vec4(mix(c, spot_color, spot_size > 0.0 ? in_spot : 0.0), coverage);
}
)";

const std::string kDiskFragment = std::string("#version 330 core\nin vec2 local;\n") + kDiskShading +
                                  "void main() { shade(local); }\n";

// The same disk as one GL point (DrawOptions::small_disks_as_points): the
// point covers the quad's square, and gl_PointCoord (origin top-left, so y
// down like `local`) gives the offset from the centre.
const char* kPointVertex = R"(#version 330 core
layout(location = 0) in vec4 disk;        // centre x, y (m), radius m, angle rad
layout(location = 1) in float value;
uniform vec2 viewport;
uniform vec2 origin;
uniform float scale;
uniform vec2 value_map;
flat out float radius;
flat out float half_side;                 // px, half the point's side
flat out vec2 spot;
flat out float t;
void main() {
    radius = max(disk.z * scale, 0.75);
    half_side = radius + 1.0;
    gl_PointSize = 2.0 * half_side;
    spot = 0.5 * radius * vec2(cos(disk.w), -sin(disk.w));
    t = clamp((value - value_map.x) * value_map.y, 0.0, 1.0);
    vec2 p = origin + vec2(disk.x, -disk.y) * scale;
    gl_Position = vec4(2.0 * p.x / viewport.x - 1.0, 1.0 - 2.0 * p.y / viewport.y, 0.0, 1.0);
}
)";

const std::string kPointFragment = std::string("#version 330 core\nflat in float half_side;\n") + kDiskShading +
                                   "void main() { shade((gl_PointCoord - vec2(0.5)) * (2.0 * half_side)); }\n";

const char* kRectVertex = R"(#version 330 core
layout(location = 0) in vec2 pixel;
uniform vec2 viewport;
void main() {
    gl_Position = vec4(2.0 * pixel.x / viewport.x - 1.0, 1.0 - 2.0 * pixel.y / viewport.y, 0.0, 1.0);
}
)";

const char* kRectFragment = R"(#version 330 core
uniform vec3 color;
out vec4 frag;
void main() { frag = vec4(color, 1.0); }
)";

constexpr float kSpotSize = 0.28f;  // spot radius as a fraction of the disk radius

// Appends the two triangles of an axis-aligned rectangle (pixel coordinates).
void push_rect(std::vector<float>& v, double x0, double y0, double x1, double y1) {
    const float a = static_cast<float>(x0), b = static_cast<float>(y0);
    const float c = static_cast<float>(x1), d = static_cast<float>(y1);
    const float quad[] = {a, b, c, b, c, d, a, b, c, d, a, d};
    v.insert(v.end(), std::begin(quad), std::end(quad));
}

}  // namespace

float frame_font_px(int width_px, int height_px) {
    const int side = std::min(width_px, height_px);
    return std::clamp(std::round(side / 30.0f), 13.0f, 40.0f);
}

ColorRange resolve_color_range(const pb::State& state, const DrawOptions& options) {
    ColorRange range;
    switch (options.color_mode) {
        case ColorMode::Flat:
            break;
        case ColorMode::Speed: {
            double top = options.speed_max;
            if (!(top > 0.0)) {
                top = 0.0;
                for (const auto& v : state.velocity) top = std::max(top, v.norm());
            }
            range = {0.0, top > 0.0 ? top : 1.0, Colormap::Viridis, "speed", "m/s", {}};
            if (options.range_hi > options.range_lo) range.lo = options.range_lo, range.hi = options.range_hi;
            break;
        }
        case ColorMode::Spin: {
            double top = options.omega_max;
            if (!(top > 0.0)) {
                top = 0.0;
                for (double w : state.omega) top = std::max(top, std::abs(w));
            }
            if (!(top > 0.0)) top = 1.0;
            range = {-top, top, Colormap::BlueRed, "spin", "rad/s", {}};
            if (options.range_hi > options.range_lo) range.lo = options.range_lo, range.hi = options.range_hi;
            break;
        }
        case ColorMode::Group: {
            // value k mod kGroupColors lands at the middle of its block
            range = {0.0, double(kGroupColors), Colormap::Groups, "group", "", {}};
            range.categories = options.group_names;
            if (range.categories.empty()) range.categories = {"particles"};
            break;
        }
    }
    return range;
}

BoxView fit_box(const pb::BoxParams& box, int width_px, int height_px,
                const DrawOptions& options) {
    BoxView view;
    view.width = width_px;
    view.height = height_px;
    view.font_px = frame_font_px(width_px, height_px);
    const double side = std::min(width_px, height_px);
    view.wall_px = options.wall_px > 0 ? options.wall_px : std::max(2.0, std::round(side / 200.0));
    const double margin = std::max(view.wall_px + 2.0, std::round(side * 0.025));

    // room on the right: a bar and tick labels like "0.123"
    view.has_color_bar = options.color_bar && options.color_mode != ColorMode::Flat;
    const double bar_w = std::max(8.0, std::round(view.font_px * 0.9));
    const double strip = view.has_color_bar ? bar_w + view.font_px * 5.5 : 0.0;

    view.margin = margin;
    const double rl = std::max(0.0, options.reserve_left);
    const double rt = std::max(0.0, options.reserve_top), rb = std::max(0.0, options.reserve_bottom);
    const double avail_w = std::max(1.0, width_px - 2 * margin - strip - rl);
    const double avail_h = std::max(1.0, height_px - 2 * margin - rt - rb);
    const double bw = box.width > 0 ? box.width : 1.0;
    const double bh = box.height > 0 ? box.height : 1.0;
    view.scale = std::min(avail_w / bw, avail_h / bh);
    // with a side panel the pair (panel, box) is centred, not the box alone
    view.left = margin + rl + (avail_w - bw * view.scale) / 2;
    view.top = margin + rt + (avail_h - bh * view.scale) / 2;
    view.right = view.left + bw * view.scale;
    view.bottom = view.top + bh * view.scale;

    if (view.has_color_bar) {
        const double x0 = view.right + view.wall_px + std::max(6.0, view.font_px * 0.6);
        // below a two-line caption ("speed" / "(m/s)"), down to the box bottom
        view.bar_x0 = x0;
        view.bar_x1 = x0 + bar_w;
        view.bar_y0 = view.top + std::round(view.font_px * 2.8);
        view.bar_y1 = std::max(view.bar_y0 + 1.0, view.bottom - std::round(view.font_px * 0.6));
    }
    return view;
}

ParticleRenderer::ParticleRenderer() = default;
ParticleRenderer::~ParticleRenderer() { shutdown(); }

void ParticleRenderer::init(const GlFunctions& gl) {
    if (gl_) shutdown();
    if (!gl.loaded()) throw std::runtime_error("particle renderer: GL functions not loaded");
    disk_program_ = build_program(gl, kDiskVertex, kDiskFragment.c_str(), "particle renderer (disks)");
    rect_program_ = build_program(gl, kRectVertex, kRectFragment, "particle renderer (box)");
    gl_ = &gl;

    u_disk_viewport_ = gl.GetUniformLocation(disk_program_, "viewport");
    u_disk_origin_ = gl.GetUniformLocation(disk_program_, "origin");
    u_disk_scale_ = gl.GetUniformLocation(disk_program_, "scale");
    u_disk_value_ = gl.GetUniformLocation(disk_program_, "value_map");
    u_disk_use_map_ = gl.GetUniformLocation(disk_program_, "use_map");
    u_disk_flat_ = gl.GetUniformLocation(disk_program_, "flat_color");
    u_disk_spot_ = gl.GetUniformLocation(disk_program_, "spot_size");
    u_disk_map_ = gl.GetUniformLocation(disk_program_, "colormap");
    point_program_ = build_program(gl, kPointVertex, kPointFragment.c_str(), "particle renderer (points)");
    u_point_viewport_ = gl.GetUniformLocation(point_program_, "viewport");
    u_point_origin_ = gl.GetUniformLocation(point_program_, "origin");
    u_point_scale_ = gl.GetUniformLocation(point_program_, "scale");
    u_point_value_ = gl.GetUniformLocation(point_program_, "value_map");
    u_point_use_map_ = gl.GetUniformLocation(point_program_, "use_map");
    u_point_flat_ = gl.GetUniformLocation(point_program_, "flat_color");
    u_point_spot_ = gl.GetUniformLocation(point_program_, "spot_size");
    u_point_map_ = gl.GetUniformLocation(point_program_, "colormap");
    u_rect_viewport_ = gl.GetUniformLocation(rect_program_, "viewport");
    u_rect_color_ = gl.GetUniformLocation(rect_program_, "color");

    // disks: a static corner strip plus the per-instance stream, packed in
    // two attributes (llvmpipe's cost grows with the attribute count: five
    // separate ones took twice as long)
    const int sizes[] = {4, 1};  // centre, radius, angle | value
    const InstancedQuad quad = make_instanced_quad(gl, sizes, 2);
    disk_vao_ = quad.vao;
    quad_vbo_ = quad.quad_vbo;
    instance_vbo_ = quad.instance_vbo;

    // points: the instance stream read per vertex
    gl.GenVertexArrays(1, &point_vao_);
    gl.BindVertexArray(point_vao_);
    gl.BindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<const void*>(4 * sizeof(float)));
    gl.BindVertexArray(0);

    gl.GenVertexArrays(1, &rect_vao_);
    gl.BindVertexArray(rect_vao_);
    gl.GenBuffers(1, &rect_vbo_);
    gl.BindBuffer(GL_ARRAY_BUFFER, rect_vbo_);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    gl.BindVertexArray(0);

    gl.GenTextures(3, colormap_tex_);
    const Colormap maps[] = {Colormap::Viridis, Colormap::BlueRed, Colormap::Groups};
    for (int i = 0; i < 3; ++i) {
        const auto table = colormap_table(maps[i]);
        gl.BindTexture(GL_TEXTURE_2D, colormap_tex_[i]);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                      table.data());
    }
    gl.BindTexture(GL_TEXTURE_2D, 0);
    walls_ = std::make_unique<WallRenderer>();
    walls_->init(gl);
}

void ParticleRenderer::shutdown() {
    if (!gl_) return;
    walls_.reset();
    const GlFunctions& gl = *gl_;
    gl.DeleteProgram(disk_program_);
    gl.DeleteProgram(rect_program_);
    gl.DeleteProgram(point_program_);
    const GLuint buffers[] = {quad_vbo_, instance_vbo_, rect_vbo_};
    gl.DeleteBuffers(3, buffers);
    const GLuint arrays[] = {disk_vao_, rect_vao_, point_vao_};
    gl.DeleteVertexArrays(3, arrays);
    gl.DeleteTextures(3, colormap_tex_);
    disk_program_ = rect_program_ = point_program_ = 0;
    point_vao_ = 0;
    disk_vao_ = quad_vbo_ = instance_vbo_ = rect_vao_ = rect_vbo_ = 0;
    colormap_tex_[0] = colormap_tex_[1] = colormap_tex_[2] = 0;
    gl_ = nullptr;
}

void ParticleRenderer::draw_rects(const float* xy_px, int vertex_count, const Rgb& color,
                                  int vw, int vh) {
    const GlFunctions& gl = *gl_;
    gl.UseProgram(rect_program_);
    gl.Uniform2f(u_rect_viewport_, static_cast<float>(vw), static_cast<float>(vh));
    gl.Uniform3f(u_rect_color_, color.r, color.g, color.b);
    gl.BindVertexArray(rect_vao_);
    gl.BindBuffer(GL_ARRAY_BUFFER, rect_vbo_);
    gl.BufferData(GL_ARRAY_BUFFER, vertex_count * 2 * sizeof(float), xy_px, GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, vertex_count);
    ++stats_.draw_calls;
}

BoxView ParticleRenderer::draw(const pb::State& state, const pb::BoxParams& box,
                               const DrawOptions& options, int vw, int vh) {
    return draw_scene(state, box, nullptr, options, vw, vh);
}

BoxView ParticleRenderer::draw(const pb::State& state, const pb::Scene& scene,
                               const DrawOptions& options, int vw, int vh) {
    return draw_scene(state, scene.box, &scene, options, vw, vh);
}

BoxView ParticleRenderer::draw_scene(const pb::State& state, const pb::BoxParams& box, const pb::Scene* scene,
                                     const DrawOptions& options, int vw, int vh) {
    if (!gl_) throw std::runtime_error("particle renderer: draw() before init()");
    const GlFunctions& gl = *gl_;
    const BoxView view = fit_box(box, vw, vh, options);
    const ColorRange range = resolve_color_range(state, options);
    const bool periodic_x = box.periodic_x(), periodic_y = box.periodic_y();
    const bool periodic = periodic_x || periodic_y;
    stats_ = {};

    gl.Viewport(0, 0, vw, vh);
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_SCISSOR_TEST);
    gl.Enable(GL_BLEND);
    gl.BlendEquation(GL_FUNC_ADD);
    // colour blends; destination alpha stays 1 so the image is opaque
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.ClearColor(options.outside.r, options.outside.g, options.outside.b, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);

    std::vector<float> rects;
    push_rect(rects, view.left, view.top, view.right, view.bottom);
    draw_rects(rects.data(), 6, options.background, vw, vh);
    const WallShapes shapes = wall_shapes(box, scene, state.time, view, options);
    stats_.draw_calls += walls_->draw(shapes.under, vw, vh);
    if (options.flow) stats_.draw_calls += walls_->draw(flow_arrow_lines(*options.flow, view, kFlowArrowColor), vw, vh);

    // instance stream: x, y, r, angle, value; periodic boxes add the images
    // of disks that cross an edge, and clip to the interior
    const std::size_t n = state.size();
    instances_.clear();
    instances_.reserve(n * 5);
    const double W = box.width, H = box.height;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = state.position[i].x(), y = state.position[i].y();
        const double r = state.radius[i];
        const double a = i < state.angle.size() ? pb::angle_at(state, i) : 0.0;
        double value = 0.0;
        if (options.color_mode == ColorMode::Speed) value = state.velocity[i].norm();
        if (options.color_mode == ColorMode::Spin) value = state.omega[i];
        if (options.color_mode == ColorMode::Group)
            value = (i < state.group.size() ? state.group[i] % kGroupColors : 0) + 0.5;
        auto push = [&](double px, double py) {
            const float inst[] = {static_cast<float>(px), static_cast<float>(py),
                                  static_cast<float>(r), static_cast<float>(a),
                                  static_cast<float>(value)};
            instances_.insert(instances_.end(), std::begin(inst), std::end(inst));
        };
        push(x, y);
        if (periodic) {
            const double sx = !periodic_x ? 0.0 : x < r ? W : (x > W - r ? -W : 0.0);
            const double sy = !periodic_y ? 0.0 : y < r ? H : (y > H - r ? -H : 0.0);
            if (sx != 0.0) push(x + sx, y);
            if (sy != 0.0) push(x, y + sy);
            if (sx != 0.0 && sy != 0.0) push(x + sx, y + sy);
        }
    }
    const int count = static_cast<int>(instances_.size() / 5);
    if (count > 0) {
        if (periodic) {
            gl.Enable(GL_SCISSOR_TEST);
            const int x0 = static_cast<int>(std::floor(view.left));
            const int y1 = static_cast<int>(std::ceil(view.bottom));
            gl.Scissor(x0, vh - y1, static_cast<int>(std::ceil(view.right)) - x0,
                       y1 - static_cast<int>(std::floor(view.top)));
        }
        // points while every disk fits in the image margin (a point whose
        // centre leaves the viewport is dropped whole: periodic images)
        double r_max = 0.0;
        if (options.small_disks_as_points)
            for (double r : state.radius) r_max = std::max(r_max, r);
        const bool points = options.small_disks_as_points && std::max(r_max * view.scale, 0.75) + 1.0 < view.margin;
        stats_.points = points;
        const GLuint program = points ? point_program_ : disk_program_;
        gl.UseProgram(program);
        gl.Uniform2f(points ? u_point_viewport_ : u_disk_viewport_, static_cast<float>(vw), static_cast<float>(vh));
        gl.Uniform2f(points ? u_point_origin_ : u_disk_origin_, static_cast<float>(view.left),
                     static_cast<float>(view.bottom));
        gl.Uniform1f(points ? u_point_scale_ : u_disk_scale_, static_cast<float>(view.scale));
        gl.Uniform2f(points ? u_point_value_ : u_disk_value_, static_cast<float>(range.lo),
                     static_cast<float>(1.0 / (range.hi - range.lo)));
        gl.Uniform1i(points ? u_point_use_map_ : u_disk_use_map_, options.color_mode != ColorMode::Flat);
        gl.Uniform3f(points ? u_point_flat_ : u_disk_flat_, options.flat_color.r, options.flat_color.g,
                     options.flat_color.b);
        gl.Uniform1f(points ? u_point_spot_ : u_disk_spot_, options.show_spot ? kSpotSize : 0.0f);
        gl.Uniform1i(points ? u_point_map_ : u_disk_map_, 0);
        gl.ActiveTexture(GL_TEXTURE0);
        gl.BindTexture(GL_TEXTURE_2D, colormap_tex_[range.map == Colormap::BlueRed ? 1 : range.map == Colormap::Groups ? 2 : 0]);
        gl.BindVertexArray(points ? point_vao_ : disk_vao_);
        gl.BindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
        // orphan last frame's storage, then fill
        gl.BufferData(GL_ARRAY_BUFFER, instances_.size() * sizeof(float), nullptr, GL_STREAM_DRAW);
        gl.BufferSubData(GL_ARRAY_BUFFER, 0, instances_.size() * sizeof(float), instances_.data());
        if (points) {
            gl.Enable(GL_PROGRAM_POINT_SIZE);
            gl.DrawArrays(GL_POINTS, 0, count);
            gl.Disable(GL_PROGRAM_POINT_SIZE);
        } else {
            gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, count);
        }
        ++stats_.draw_calls;
        stats_.instances = count;
        gl.Disable(GL_SCISSOR_TEST);
    }

    // the walls, drawn last so they cover any sub-pixel overlap of a disk
    // resting on one: obstacles, the frame around the interior, then open
    // sides and outlets on top
    auto triangles = [&](const std::vector<float>& xy, const Rgb& color) {
        if (!xy.empty()) draw_rects(xy.data(), static_cast<int>(xy.size() / 2), color, vw, vh);
    };
    triangles(shapes.fill, shapes.fill_color);
    stats_.draw_calls += walls_->draw(shapes.obstacles, vw, vh);
    triangles(shapes.frame, shapes.frame_color);
    triangles(shapes.frame_dim, shapes.frame_dim_color);
    stats_.draw_calls += walls_->draw(shapes.top, vw, vh);
    gl.BindVertexArray(0);
    gl.UseProgram(0);
    return view;
}

}  // namespace pb::render
