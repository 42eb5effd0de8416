#include "offscreen_renderer.hpp"

#include "png.hpp"
#include "text.hpp"

#include <imgui.h>

namespace pb::render {

namespace {

// Makes ctx current for a scope, then restores the previous one.
struct ContextScope {
    ImGuiContext* previous;
    explicit ContextScope(ImGuiContext* ctx) : previous(ImGui::GetCurrentContext()) {
        ImGui::SetCurrentContext(ctx);
    }
    ~ContextScope() { ImGui::SetCurrentContext(previous); }
};

}  // namespace

OffscreenRenderer::OffscreenRenderer(int width_px, int height_px)
    : context_(width_px, height_px) {
    particles_.init(context_.gl());
    ImGuiContext* previous = ImGui::GetCurrentContext();
    imgui_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(previous);
    ContextScope scope(imgui_);
    try {
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.LogFilename = nullptr;
        add_text_fonts(io.Fonts);
        imgui_renderer_.init(context_.gl());
    } catch (...) {
        ImGui::DestroyContext(imgui_);
        throw;
    }
}

OffscreenRenderer::~OffscreenRenderer() {
    context_.make_current();
    {
        ContextScope scope(imgui_);
        imgui_renderer_.shutdown();
    }
    particles_.shutdown();
    ImGui::DestroyContext(imgui_);
}

template <class Draw>
void OffscreenRenderer::imgui_pass(int width_px, int height_px, Draw&& draw) {
    ContextScope scope(imgui_);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(width_px), static_cast<float>(height_px));
    io.DisplayFramebufferScale = ImVec2(1, 1);
    io.DeltaTime = 1.0f / 60.0f;
    ImGui::NewFrame();
    draw(ImGui::GetForegroundDrawList());
    ImGui::Render();
    imgui_renderer_.render(ImGui::GetDrawData());
}

void OffscreenRenderer::render_frame_rgba(const pb::State& state, const pb::BoxParams& box,
                                          const DrawOptions& options, const OverlayInfo* overlay,
                                          int width_px, int height_px,
                                          std::vector<std::uint8_t>& rgba) {
    frame(state, box, nullptr, options, overlay, width_px, height_px, rgba);
}

void OffscreenRenderer::render_frame_rgba(const pb::State& state, const pb::Scene& scene,
                                          const DrawOptions& options, const OverlayInfo* overlay,
                                          int width_px, int height_px,
                                          std::vector<std::uint8_t>& rgba) {
    frame(state, scene.box, &scene, options, overlay, width_px, height_px, rgba);
}

std::vector<std::uint8_t> OffscreenRenderer::render_frame_rgba(
    const pb::State& state, const pb::Scene& scene, const DrawOptions& options,
    const OverlayInfo* overlay, int width_px, int height_px) {
    std::vector<std::uint8_t> rgba;
    frame(state, scene.box, &scene, options, overlay, width_px, height_px, rgba);
    return rgba;
}

void OffscreenRenderer::render_state_png(const pb::State& state, const pb::Scene& scene,
                                         const DrawOptions& options, const OverlayInfo* overlay,
                                         int width_px, int height_px, const std::string& path) {
    write_png(path, width_px, height_px, render_frame_rgba(state, scene, options, overlay, width_px, height_px));
}

void OffscreenRenderer::frame(const pb::State& state, const pb::BoxParams& box, const pb::Scene* scene,
                              const DrawOptions& options, const OverlayInfo* overlay, int width_px,
                              int height_px, std::vector<std::uint8_t>& rgba) {
    context_.resize(width_px, height_px);
    // the panel's room is decided (text measured) before the box is placed
    DrawOptions used = options;
    OverlayPlan plan;
    if (overlay) {
        ContextScope scope(imgui_);
        plan = plan_overlay(box, width_px, height_px, *overlay, used);
    }
    overlay_plan_ = plan;
    view_ = scene ? particles_.draw(state, *scene, used, width_px, height_px)
                  : particles_.draw(state, box, used, width_px, height_px);
    if (overlay || view_.has_color_bar) {
        const ColorRange range = resolve_color_range(state, used);
        imgui_pass(width_px, height_px, [&](ImDrawList* dl) {
            if (view_.has_color_bar) draw_color_bar(dl, view_, range);
            if (overlay) draw_overlay(dl, view_, *overlay, plan);
        });
    }
    rgba.resize(static_cast<std::size_t>(width_px) * height_px * 4);
    context_.read_pixels(rgba.data());
}

std::vector<std::uint8_t> OffscreenRenderer::render_frame_rgba(
    const pb::State& state, const pb::BoxParams& box, const DrawOptions& options,
    const OverlayInfo* overlay, int width_px, int height_px) {
    std::vector<std::uint8_t> rgba;
    render_frame_rgba(state, box, options, overlay, width_px, height_px, rgba);
    return rgba;
}

void OffscreenRenderer::render_state_png(const pb::State& state, const pb::BoxParams& box,
                                         const DrawOptions& options, const OverlayInfo* overlay,
                                         int width_px, int height_px, const std::string& path) {
    const auto rgba = render_frame_rgba(state, box, options, overlay, width_px, height_px);
    write_png(path, width_px, height_px, rgba);
}

std::vector<std::uint8_t> OffscreenRenderer::render_plot_rgba(const PlotSpec& spec, int width_px,
                                                              int height_px,
                                                              PlotTransform* transform) {
    context_.resize(width_px, height_px);
    const GlFunctions& gl = context_.gl();
    gl.Viewport(0, 0, width_px, height_px);
    gl.ClearColor(1, 1, 1, 1);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    PlotTransform used;
    imgui_pass(width_px, height_px, [&](ImDrawList* dl) {
        used = draw_plot(dl, PixelRect{0, 0, static_cast<float>(width_px), static_cast<float>(height_px)},
                         spec);
    });
    if (transform) *transform = used;
    return context_.read_pixels();
}

void OffscreenRenderer::render_plot_png(const PlotSpec& spec, int width_px, int height_px,
                                        const std::string& path, PlotTransform* transform) {
    const auto rgba = render_plot_rgba(spec, width_px, height_px, transform);
    write_png(path, width_px, height_px, rgba);
}

}  // namespace pb::render
