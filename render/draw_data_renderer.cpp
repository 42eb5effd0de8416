#include "draw_data_renderer.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace pb::render {

namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec2 position;
layout(location = 1) in vec2 uv;
layout(location = 2) in vec4 color;
uniform mat4 projection;
out vec2 frag_uv;
out vec4 frag_color;
void main() {
    frag_uv = uv;
    frag_color = color;
    gl_Position = projection * vec4(position, 0.0, 1.0);
}
)";

const char* kFragment = R"(#version 330 core
in vec2 frag_uv;
in vec4 frag_color;
uniform sampler2D tex;
out vec4 frag;
void main() { frag = frag_color * texture(tex, frag_uv); }
)";

GLuint texture_name(ImTextureID id) {
    return static_cast<GLuint>(reinterpret_cast<std::uintptr_t>(id));
}

}  // namespace

ImGuiGlRenderer::~ImGuiGlRenderer() { shutdown(); }

void ImGuiGlRenderer::init(const GlFunctions& gl) {
    if (gl_) shutdown();
    if (!gl.loaded()) throw std::runtime_error("ImGui renderer: GL functions not loaded");
    if (!ImGui::GetCurrentContext()) throw std::runtime_error("ImGui renderer: no ImGui context");
    program_ = build_program(gl, kVertex, kFragment, "ImGui renderer");
    gl_ = &gl;
    u_projection_ = gl.GetUniformLocation(program_, "projection");
    u_texture_ = gl.GetUniformLocation(program_, "tex");

    gl.GenVertexArrays(1, &vao_);
    gl.GenBuffers(1, &vbo_);
    gl.GenBuffers(1, &ebo_);
    gl.BindVertexArray(vao_);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);  // recorded in the VAO
    const GLsizei stride = sizeof(ImDrawVert);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride,
                           reinterpret_cast<const void*>(offsetof(ImDrawVert, pos)));
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride,
                           reinterpret_cast<const void*>(offsetof(ImDrawVert, uv)));
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                           reinterpret_cast<const void*>(offsetof(ImDrawVert, col)));
    gl.BindVertexArray(0);

    ImGuiIO& io = ImGui::GetIO();
    io.BackendRendererName = "particlebox_gl33";
    io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
    upload_fonts();
}

void ImGuiGlRenderer::upload_fonts() {
    if (!gl_) throw std::runtime_error("ImGui renderer: upload_fonts() before init()");
    const GlFunctions& gl = *gl_;
    ImGuiIO& io = ImGui::GetIO();
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    if (!font_tex_) gl.GenTextures(1, &font_tex_);
    gl.BindTexture(GL_TEXTURE_2D, font_tex_);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    gl.BindTexture(GL_TEXTURE_2D, 0);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(font_tex_)));
}

void ImGuiGlRenderer::shutdown() {
    if (!gl_) return;
    const GlFunctions& gl = *gl_;
    gl.DeleteProgram(program_);
    const GLuint buffers[] = {vbo_, ebo_};
    gl.DeleteBuffers(2, buffers);
    gl.DeleteVertexArrays(1, &vao_);
    if (font_tex_) gl.DeleteTextures(1, &font_tex_);
    if (ImGui::GetCurrentContext() &&
        ImGui::GetIO().Fonts->TexID == reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(font_tex_)))
        ImGui::GetIO().Fonts->SetTexID(nullptr);
    program_ = vao_ = vbo_ = ebo_ = font_tex_ = 0;
    gl_ = nullptr;
}

void ImGuiGlRenderer::render(const ImDrawData* draw_data) {
    if (!gl_) throw std::runtime_error("ImGui renderer: render() before init()");
    if (!draw_data || draw_data->CmdListsCount == 0) return;
    const GlFunctions& gl = *gl_;
    const ImVec2 scale = draw_data->FramebufferScale;
    const int fb_w = static_cast<int>(draw_data->DisplaySize.x * scale.x);
    const int fb_h = static_cast<int>(draw_data->DisplaySize.y * scale.y);
    if (fb_w <= 0 || fb_h <= 0) return;

    gl.Viewport(0, 0, fb_w, fb_h);
    gl.Enable(GL_BLEND);
    gl.BlendEquation(GL_FUNC_ADD);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_DEPTH_TEST);
    gl.Enable(GL_SCISSOR_TEST);

    // orthographic: DisplayPos at the top-left, y down
    const float l = draw_data->DisplayPos.x, r = l + draw_data->DisplaySize.x;
    const float t = draw_data->DisplayPos.y, b = t + draw_data->DisplaySize.y;
    const float projection[16] = {
        2.0f / (r - l), 0, 0, 0,
        0, 2.0f / (t - b), 0, 0,
        0, 0, -1, 0,
        (r + l) / (l - r), (t + b) / (b - t), 0, 1,
    };
    gl.UseProgram(program_);
    gl.Uniform1i(u_texture_, 0);
    gl.UniformMatrix4fv(u_projection_, 1, GL_FALSE, projection);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindVertexArray(vao_);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);

    const ImVec2 clip_off = draw_data->DisplayPos;
    for (int n = 0; n < draw_data->CmdListsCount; ++n) {
        const ImDrawList* list = draw_data->CmdLists[n];
        gl.BufferData(GL_ARRAY_BUFFER, list->VtxBuffer.Size * sizeof(ImDrawVert),
                      list->VtxBuffer.Data, GL_STREAM_DRAW);
        gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, list->IdxBuffer.Size * sizeof(ImDrawIdx),
                      list->IdxBuffer.Data, GL_STREAM_DRAW);
        for (const ImDrawCmd& cmd : list->CmdBuffer) {
            if (cmd.UserCallback) {
                // ImDrawCallback_ResetRenderState is a sentinel we need not act on:
                // state is set once per render and not changed by commands
                if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(list, &cmd);
                continue;
            }
            const float x0 = (cmd.ClipRect.x - clip_off.x) * scale.x;
            const float y0 = (cmd.ClipRect.y - clip_off.y) * scale.y;
            const float x1 = (cmd.ClipRect.z - clip_off.x) * scale.x;
            const float y1 = (cmd.ClipRect.w - clip_off.y) * scale.y;
            if (x1 <= x0 || y1 <= y0) continue;
            // GL's scissor origin is the bottom-left corner
            gl.Scissor(static_cast<int>(x0), static_cast<int>(fb_h - y1),
                       static_cast<int>(x1 - x0), static_cast<int>(y1 - y0));
            gl.BindTexture(GL_TEXTURE_2D, texture_name(cmd.GetTexID()));
            gl.DrawElementsBaseVertex(
                GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
                sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                reinterpret_cast<const void*>(cmd.IdxOffset * sizeof(ImDrawIdx)),
                static_cast<GLint>(cmd.VtxOffset));
        }
    }
    gl.Disable(GL_SCISSOR_TEST);
    gl.BindVertexArray(0);
    gl.BindTexture(GL_TEXTURE_2D, 0);
    gl.UseProgram(0);
}

}  // namespace pb::render
