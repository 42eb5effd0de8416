// An OSMesa (Mesa llvmpipe, CPU) OpenGL 3.3+ core profile context drawing into
// an RGBA buffer in memory: no display, no window. Rendering goes to the
// context's default framebuffer; read_pixels returns it top row first.
#pragma once

#include "gl_loader.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pb::render {

class OffscreenContext {
public:
    // Creates the context and makes it current. Throws std::runtime_error if
    // OSMesa cannot give a 3.3 core profile context or the GL functions.
    OffscreenContext(int width_px, int height_px);
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    // Makes this context current on the calling thread (with its buffer).
    void make_current();
    // Reallocates the colour buffer and makes the context current at the new
    // size. Contents are undefined until the next draw.
    void resize(int width_px, int height_px);

    int width() const { return width_; }
    int height() const { return height_; }
    const GlFunctions& gl() const { return gl_; }

    // OSMesaGetProcAddress as a GetProcFn, for GlFunctions::load.
    static void* get_proc(const char* name);

    // The current framebuffer as RGBA8, width*height*4 bytes, top row first
    // (image order; GL's own order is bottom row first). Waits for rendering.
    std::vector<std::uint8_t> read_pixels() const;
    void read_pixels(std::uint8_t* rgba_top_first) const;

private:
    void* context_ = nullptr;            // OSMesaContext
    std::vector<std::uint8_t> buffer_;   // OSMesa's colour buffer (bottom row first)
    int width_ = 0, height_ = 0;         // px
    GlFunctions gl_;
};

}  // namespace pb::render
