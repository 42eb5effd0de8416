// Renders Dear ImGui draw data with OpenGL 3.3 core through GlFunctions, so it
// works under any context (OSMesa off-screen, SDL in the window). It replaces
// the OpenGL3 backend of Debian's libimgui, which loads GL through libGL/GLX
// and fails under OSMesa (docs/architecture.md, "The GL trap").
#pragma once

#include "gl_loader.hpp"

#include <imgui.h>

namespace pb::render {

class ImGuiGlRenderer {
public:
    ImGuiGlRenderer() = default;
    ~ImGuiGlRenderer();  // frees GL objects: destroy while the context is alive
    ImGuiGlRenderer(const ImGuiGlRenderer&) = delete;
    ImGuiGlRenderer& operator=(const ImGuiGlRenderer&) = delete;

    // Creates the program and buffers, declares the backend to the current
    // ImGui context (vertex offsets supported) and uploads its font atlas.
    // Needs a current GL context and ImGui context. gl must outlive this.
    void init(const GlFunctions& gl);
    void shutdown();
    bool initialized() const { return gl_ != nullptr; }

    // (Re)builds the current ImGui context's font atlas texture; call after
    // adding fonts. Sets io.Fonts->TexID.
    void upload_fonts();

    // Draws into the current framebuffer, whose size is DisplaySize *
    // FramebufferScale. Sets its own GL state (blend, scissor on, no depth)
    // and leaves scissor off.
    void render(const ImDrawData* draw_data);

private:
    const GlFunctions* gl_ = nullptr;
    GLuint program_ = 0, vao_ = 0, vbo_ = 0, ebo_ = 0, font_tex_ = 0;
    GLint u_projection_ = -1, u_texture_ = -1;
};

}  // namespace pb::render
