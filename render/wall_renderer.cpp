#include "wall_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pb::render {

namespace {

// One instance per line; the quad spans the capsule plus 1 px of antialiased
// edge. Pixel coordinates, y down, as BoxView.
const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec2 corner;      // [-1, 1]^2: x along the line, y across
layout(location = 1) in vec4 ends;        // a.x, a.y, b.x, b.y (px)
layout(location = 2) in vec4 color;       // rgba
layout(location = 3) in float half_width; // px
uniform vec2 viewport;
out vec2 p;
flat out vec4 seg;
flat out vec4 rgba;
flat out float hw;
void main() {
    vec2 a = ends.xy, b = ends.zw;
    vec2 d = b - a;
    float len = length(d);
    vec2 u = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 n = vec2(-u.y, u.x);
    float grow = half_width + 1.0;
    p = mix(a, b, 0.5 * (corner.x + 1.0)) + u * (corner.x * grow) + n * (corner.y * grow);
    seg = ends;
    rgba = color;
    hw = half_width;
    gl_Position = vec4(2.0 * p.x / viewport.x - 1.0, 1.0 - 2.0 * p.y / viewport.y, 0.0, 1.0);
}
)";

// Coverage ramps over the pixel straddling the capsule's edge, as the disks'.
const char* kLineFragment = R"(#version 330 core
in vec2 p;
flat in vec4 seg;
flat in vec4 rgba;
flat in float hw;
out vec4 frag;
void main() {
    vec2 a = seg.xy, d = seg.zw - seg.xy;
    float s = dot(d, d) > 0.0 ? clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0) : 0.0;
    float dist = length(p - (a + s * d));
    float coverage = clamp(hw - dist + 0.5, 0.0, 1.0);
    if (coverage <= 0.0) discard;
    frag = vec4(rgba.rgb, rgba.a * coverage);
}
)";

constexpr double kMinHalfWidth = 1.0;  // px: a thin wall is still 2 px wide

void push_rect(std::vector<float>& v, double x0, double y0, double x1, double y1) {
    const float a = static_cast<float>(x0), b = static_cast<float>(y0);
    const float c = static_cast<float>(x1), d = static_cast<float>(y1);
    const float quad[] = {a, b, c, b, c, d, a, b, c, d, a, d};
    v.insert(v.end(), std::begin(quad), std::end(quad));
}

Rgb mix(const Rgb& a, const Rgb& b, float t) {
    return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

double cross(const pb::Vec2& a, const pb::Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

std::vector<int> triangulate_polygon(const std::vector<pb::Vec2>& points) {
    std::vector<int> out;
    const int n = static_cast<int>(points.size());
    if (n < 3) return out;
    double area = 0.0;
    for (int i = 0; i < n; ++i) area += cross(points[i], points[(i + 1) % n]);
    const double orient = area >= 0 ? 1.0 : -1.0;  // +1: counter-clockwise (y up)
    std::vector<int> left(n);
    for (int i = 0; i < n; ++i) left[i] = i;
    auto inside = [&](const pb::Vec2& p, const pb::Vec2& a, const pb::Vec2& b, const pb::Vec2& c) {
        return orient * cross(b - a, p - a) >= 0 && orient * cross(c - b, p - b) >= 0 &&
               orient * cross(a - c, p - c) >= 0;
    };
    // ear clipping: cut a convex corner with no other vertex inside, repeat
    int guard = 0;
    while (left.size() > 3 && guard < 4 * n * n) {
        ++guard;
        const int m = static_cast<int>(left.size());
        bool cut = false;
        for (int k = 0; k < m && !cut; ++k) {
            const int ia = left[(k + m - 1) % m], ib = left[k], ic = left[(k + 1) % m];
            const pb::Vec2 &a = points[ia], &b = points[ib], &c = points[ic];
            if (orient * cross(b - a, c - b) <= 0) continue;  // reflex or flat
            bool empty = true;
            for (int j : left)
                if (j != ia && j != ib && j != ic && inside(points[j], a, b, c)) {
                    empty = false;
                    break;
                }
            if (!empty) continue;
            out.insert(out.end(), {ia, ib, ic});
            left.erase(left.begin() + k);
            cut = true;
        }
        if (!cut) {  // degenerate (self-touching) input: fan what is left
            for (std::size_t k = 1; k + 1 < left.size(); ++k) out.insert(out.end(), {left[0], left[k], left[k + 1]});
            return out;
        }
    }
    if (left.size() == 3) out.insert(out.end(), {left[0], left[1], left[2]});
    return out;
}

void dashed_line(std::vector<WallLine>& out, const pb::Vec2& a, const pb::Vec2& b, double dash_px,
                 double gap_px, double half_width, const Rgb& color, float alpha) {
    const double len = (b - a).norm();
    if (len <= 0.0) return;
    const pb::Vec2 u = (b - a) / len;
    const double period = std::max(1.0, dash_px + gap_px);
    // centred, so that both ends look alike
    const int n = std::max(1, static_cast<int>(std::floor((len + gap_px) / period)));
    const double used = n * period - gap_px;
    double s = std::max(0.0, 0.5 * (len - used));
    for (int i = 0; i < n; ++i, s += period) {
        const double e = std::min(len, s + dash_px);
        // the round caps add half_width at each end: shorten by it
        const double s0 = std::min(e, s + half_width), e0 = std::max(s0, e - half_width);
        out.push_back({a + u * s0, a + u * e0, half_width, color, alpha});
    }
}

WallShapes wall_shapes(const pb::BoxParams& box, const pb::Scene* scene, double t, const BoxView& view,
                       const DrawOptions& options) {
    WallShapes S;
    const Rgb wall = options.wall_color;
    S.frame_color = wall;
    S.frame_dim_color = mix(wall, options.background, 0.5f);  // an open (periodic) edge: dimmer
    S.fill_color = mix(wall, options.background, 0.35f);

    // the frame, one band per side outside the interior; a side of kind wall
    // as before, moved along its normal by side_displacement
    const double w = view.wall_px;
    const bool periodic_box = box.boundary == pb::Boundary::Periodic;
    const pb::SideParams* sides[4] = {&box.left, &box.right, &box.floor, &box.ceiling};
    for (int k = 0; k < 4; ++k) {
        const pb::SideParams& side = *sides[k];
        const double d = view.to_pixels(side_displacement(side, t));  // inwards, px
        double x0, y0, x1, y1;  // the band
        pb::Vec2 a, b;          // the interior edge, for dashes
        switch (k) {
            case 0: x0 = view.left - w + d, x1 = view.left + d, y0 = view.top, y1 = view.bottom;
                    a = {x1 - 0.5 * w, y0}, b = {x1 - 0.5 * w, y1}; break;
            case 1: x0 = view.right - d, x1 = view.right + w - d, y0 = view.top, y1 = view.bottom;
                    a = {x0 + 0.5 * w, y0}, b = {x0 + 0.5 * w, y1}; break;
            case 2: x0 = view.left - w, x1 = view.right + w, y0 = view.bottom - d, y1 = view.bottom + w - d;
                    a = {view.left, y0 + 0.5 * w}, b = {view.right, y0 + 0.5 * w}; break;
            default: x0 = view.left - w, x1 = view.right + w, y0 = view.top - w + d, y1 = view.top + d;
                    a = {view.left, y1 - 0.5 * w}, b = {view.right, y1 - 0.5 * w}; break;
        }
        if (side.kind == pb::SideKind::Open)
            dashed_line(S.top, a, b, 4.0 * w, 3.0 * w, std::max(kMinHalfWidth, 0.5 * w), S.frame_dim_color, 1.0f);
        else if (side.kind == pb::SideKind::Periodic || periodic_box)
            push_rect(S.frame_dim, x0, y0, x1, y1);
        else
            push_rect(S.frame, x0, y0, x1, y1);
    }
    if (!scene) return S;

    // [[wall]] obstacles at their displaced position, lines of their thickness
    for (const pb::WallParams& wp : scene->walls) {
        const pb::Vec2 shift = wall_displacement(wp, t);
        std::vector<pb::Vec2> px;
        px.reserve(wp.points.size());
        for (const pb::Vec2& p : wp.points) px.push_back(view.to_pixel(p + shift));
        const double hw = std::max(kMinHalfWidth, view.to_pixels(wp.thickness));
        const bool closed = wp.kind == pb::WallShape::Polygon && px.size() >= 3;
        if (closed) {
            for (int i : triangulate_polygon(px)) {
                S.fill.push_back(static_cast<float>(px[i].x()));
                S.fill.push_back(static_cast<float>(px[i].y()));
            }
        }
        const std::size_t n = wp.kind == pb::WallShape::Segment ? std::min<std::size_t>(px.size(), 2) : px.size();
        if (n == 1) S.obstacles.push_back({px[0], px[0], hw, wall, 1.0f});  // a peg
        for (std::size_t i = 0; i + 1 < n; ++i) S.obstacles.push_back({px[i], px[i + 1], hw, wall, 1.0f});
        if (closed) S.obstacles.push_back({px.back(), px.front(), hw, wall, 1.0f});
    }
    // outlets: a bright band over the frame, so one in the floor shows
    for (const pb::OutletParams& o : scene->outlets)
        S.top.push_back({view.to_pixel(o.a), view.to_pixel(o.b), std::max(2.0, 0.75 * w), kOutletColor, 1.0f});
    // inlets: a faint dashed rectangle under the particles
    for (const pb::InletParams& in : scene->inlets) {
        const pb::Vec2 c[4] = {view.to_pixel(in.region_lo), view.to_pixel({in.region_hi.x(), in.region_lo.y()}),
                               view.to_pixel(in.region_hi), view.to_pixel({in.region_lo.x(), in.region_hi.y()})};
        const double dash = std::max(4.0, 2.0 * w);
        for (int i = 0; i < 4; ++i)
            dashed_line(S.under, c[i], c[(i + 1) % 4], dash, dash, kMinHalfWidth, kInletColor, 0.6f);
    }
    return S;
}

long wall_at(const pb::Scene& scene, double t, const pb::Vec2& p, double slack_m) {
    long best = -1;
    double best_d = 1e300;
    for (std::size_t k = 0; k < scene.walls.size(); ++k) {
        const pb::WallParams& w = scene.walls[k];
        if (w.points.empty()) continue;
        const pb::Vec2 q = p - wall_displacement(w, t);  // p in the wall's own frame
        const std::size_t n = w.kind == pb::WallShape::Segment ? std::min<std::size_t>(w.points.size(), 2)
                                                               : w.points.size();
        const bool closed = w.kind == pb::WallShape::Polygon && n >= 3;
        double d = (q - w.points[0]).norm();
        const std::size_t edges = closed ? n : n - 1;
        bool in = false;
        for (std::size_t i = 0; i < edges; ++i) {
            const pb::Vec2& a = w.points[i];
            const pb::Vec2& b = w.points[(i + 1) % n];
            const pb::Vec2 ab = b - a;
            const double len2 = ab.squaredNorm();
            const double s = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
            d = std::min(d, (q - (a + s * ab)).norm());
            // crossing number: a ray towards +x
            if (closed && ((a.y() > q.y()) != (b.y() > q.y())) &&
                q.x() < a.x() + (q.y() - a.y()) * ab.x() / ab.y())
                in = !in;
        }
        d = in ? 0.0 : std::max(0.0, d - w.thickness);
        if (d <= slack_m && d < best_d) {
            best_d = d;
            best = static_cast<long>(k);
        }
    }
    return best;
}

void translate_wall(pb::WallParams& wall, const pb::Vec2& delta) {
    for (pb::Vec2& p : wall.points) p += delta;
}

WallRenderer::~WallRenderer() { shutdown(); }

void WallRenderer::init(const GlFunctions& gl) {
    if (gl_) shutdown();
    if (!gl.loaded()) throw std::runtime_error("wall renderer: GL functions not loaded");
    program_ = build_program(gl, kLineVertex, kLineFragment, "wall renderer (lines)");
    gl_ = &gl;
    u_viewport_ = gl.GetUniformLocation(program_, "viewport");
    const int sizes[] = {4, 4, 1};  // ends | rgba | half width
    const InstancedQuad quad = make_instanced_quad(gl, sizes, 3);
    vao_ = quad.vao;
    quad_vbo_ = quad.quad_vbo;
    instance_vbo_ = quad.instance_vbo;
    gl.BindVertexArray(0);
}

void WallRenderer::shutdown() {
    if (!gl_) return;
    const GlFunctions& gl = *gl_;
    gl.DeleteProgram(program_);
    const GLuint buffers[] = {quad_vbo_, instance_vbo_};
    gl.DeleteBuffers(2, buffers);
    gl.DeleteVertexArrays(1, &vao_);
    program_ = vao_ = quad_vbo_ = instance_vbo_ = 0;
    gl_ = nullptr;
}

int WallRenderer::draw(const std::vector<WallLine>& lines, int vw, int vh) {
    if (!gl_) throw std::runtime_error("wall renderer: draw() before init()");
    if (lines.empty()) return 0;
    const GlFunctions& gl = *gl_;
    instances_.clear();
    instances_.reserve(lines.size() * 9);
    for (const WallLine& l : lines) {
        const float v[] = {static_cast<float>(l.a.x()), static_cast<float>(l.a.y()),
                           static_cast<float>(l.b.x()), static_cast<float>(l.b.y()),
                           l.color.r, l.color.g, l.color.b, l.alpha,
                           static_cast<float>(l.half_width)};
        instances_.insert(instances_.end(), std::begin(v), std::end(v));
    }
    gl.UseProgram(program_);
    gl.Uniform2f(u_viewport_, static_cast<float>(vw), static_cast<float>(vh));
    gl.BindVertexArray(vao_);
    gl.BindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
    gl.BufferData(GL_ARRAY_BUFFER, instances_.size() * sizeof(float), nullptr, GL_STREAM_DRAW);
    gl.BufferSubData(GL_ARRAY_BUFFER, 0, instances_.size() * sizeof(float), instances_.data());
    gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(lines.size()));
    gl.BindVertexArray(0);
    return 1;
}

}  // namespace pb::render
