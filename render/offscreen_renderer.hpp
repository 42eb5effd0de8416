// Screenless frames and plots for the app: an OSMesa context, the particle,
// ImGui and plot renderers, and PNG output, behind a few calls. Not
// thread-safe; one instance per thread. Uses its own ImGui context and
// restores whichever was current, so it can live next to the window's.
// Pitfall: every call makes the OSMesa GL context current on the calling
// thread; a window sharing the thread must make its own context current again
// (SDL_GL_MakeCurrent) before drawing.
#pragma once

#include "draw_data_renderer.hpp"
#include "offscreen_context.hpp"
#include "overlay.hpp"
#include "particle_renderer.hpp"
#include "plot.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct ImGuiContext;

namespace pb::render {

class OffscreenRenderer {
public:
    // Creates the context (any size; each call resizes as needed). Throws
    // std::runtime_error if no OpenGL 3.3 core context can be had.
    explicit OffscreenRenderer(int width_px = 1280, int height_px = 720);
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    // One frame of a state as RGBA8, top row first, width_px x height_px.
    // overlay: the text box (nullptr: none). The colour bar follows options.
    std::vector<std::uint8_t> render_frame_rgba(const pb::State& state, const pb::BoxParams& box,
                                                const DrawOptions& options, const OverlayInfo* overlay,
                                                int width_px, int height_px);
    // The same into a caller's buffer (resized), for video without reallocation.
    void render_frame_rgba(const pb::State& state, const pb::BoxParams& box,
                           const DrawOptions& options, const OverlayInfo* overlay,
                           int width_px, int height_px, std::vector<std::uint8_t>& rgba);
    // The same with the scene's walls, outlets and inlets at state.time.
    void render_frame_rgba(const pb::State& state, const pb::Scene& scene,
                           const DrawOptions& options, const OverlayInfo* overlay,
                           int width_px, int height_px, std::vector<std::uint8_t>& rgba);
    std::vector<std::uint8_t> render_frame_rgba(const pb::State& state, const pb::Scene& scene,
                                                const DrawOptions& options, const OverlayInfo* overlay,
                                                int width_px, int height_px);
    // The frame written to a PNG (atomically). Throws PngError on I/O failure.
    void render_state_png(const pb::State& state, const pb::BoxParams& box,
                          const DrawOptions& options, const OverlayInfo* overlay,
                          int width_px, int height_px, const std::string& path);
    void render_state_png(const pb::State& state, const pb::Scene& scene,
                          const DrawOptions& options, const OverlayInfo* overlay,
                          int width_px, int height_px, const std::string& path);

    // A plot filling the image. transform (optional) receives the data ->
    // pixel mapping used.
    std::vector<std::uint8_t> render_plot_rgba(const PlotSpec& spec, int width_px, int height_px,
                                               PlotTransform* transform = nullptr);
    void render_plot_png(const PlotSpec& spec, int width_px, int height_px,
                         const std::string& path, PlotTransform* transform = nullptr);

    // The layout and stats of the last frame.
    const BoxView& last_view() const { return view_; }
    const OverlayPlan& last_overlay() const { return overlay_plan_; }
    const DrawStats& last_stats() const { return particles_.stats(); }

    OffscreenContext& context() { return context_; }
    std::string description() const { return gl_description(context_.gl()); }

private:
    OffscreenContext context_;          // first: destroyed last
    ImGuiContext* imgui_ = nullptr;
    ParticleRenderer particles_;
    ImGuiGlRenderer imgui_renderer_;
    BoxView view_;
    OverlayPlan overlay_plan_;

    void frame(const pb::State& state, const pb::BoxParams& box, const pb::Scene* scene,
               const DrawOptions& options, const OverlayInfo* overlay, int width_px, int height_px,
               std::vector<std::uint8_t>& rgba);
    template <class Draw>
    void imgui_pass(int width_px, int height_px, Draw&& draw);
};

}  // namespace pb::render
