#include "offscreen_context.hpp"

// osmesa.h includes GL/gl.h, which should not meet GL/glcorearb.h (already in
// via gl_loader.hpp) in one file. glcorearb.h has every type osmesa.h uses, so
// keep gl.h out and give osmesa.h the two macros it wants from it.
#define __gl_h_
#ifndef GLAPI
#define GLAPI extern
#endif
#ifndef GLAPIENTRY
#define GLAPIENTRY
#endif
#include <GL/osmesa.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace pb::render {

namespace {

void check_size(int w, int h) {
    // llvmpipe's limit is 16384; refuse nonsense early with a clear message.
    if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
        throw std::runtime_error("off-screen context: bad image size " + std::to_string(w) +
                                 "x" + std::to_string(h) + " (each side 1..16384 px)");
}

}  // namespace

void* OffscreenContext::get_proc(const char* name) {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

OffscreenContext::OffscreenContext(int width_px, int height_px) {
    check_size(width_px, height_px);
    const int attribs[] = {
        OSMESA_FORMAT, OSMESA_RGBA,
        OSMESA_DEPTH_BITS, 0,
        OSMESA_STENCIL_BITS, 0,
        OSMESA_ACCUM_BITS, 0,
        OSMESA_PROFILE, OSMESA_CORE_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 3,
        OSMESA_CONTEXT_MINOR_VERSION, 3,
        0,
    };
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context_)
        throw std::runtime_error(
            "off-screen context: OSMesa could not create an OpenGL 3.3 core profile context");
    try {
        resize(width_px, height_px);
        gl_.load(&OffscreenContext::get_proc);
    } catch (...) {
        OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
        context_ = nullptr;
        throw;
    }
}

OffscreenContext::~OffscreenContext() {
    if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OffscreenContext::make_current() {
    if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(),
                           GL_UNSIGNED_BYTE, width_, height_))
        throw std::runtime_error("off-screen context: OSMesaMakeCurrent failed");
}

void OffscreenContext::resize(int width_px, int height_px) {
    check_size(width_px, height_px);
    if (width_px == width_ && height_px == height_) {
        make_current();
        return;
    }
    buffer_.assign(static_cast<std::size_t>(width_px) * height_px * 4, 0);
    width_ = width_px;
    height_ = height_px;
    make_current();
}

std::vector<std::uint8_t> OffscreenContext::read_pixels() const {
    std::vector<std::uint8_t> out(static_cast<std::size_t>(width_) * height_ * 4);
    read_pixels(out.data());
    return out;
}

void OffscreenContext::read_pixels(std::uint8_t* rgba_top_first) const {
    // glReadPixels gives the bottom row first; read into place, then swap rows.
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_top_first);
    const std::size_t row = static_cast<std::size_t>(width_) * 4;
    std::vector<std::uint8_t> tmp(row);
    for (int y = 0; y < height_ / 2; ++y) {
        std::uint8_t* a = rgba_top_first + row * y;
        std::uint8_t* b = rgba_top_first + row * (height_ - 1 - y);
        std::memcpy(tmp.data(), a, row);
        std::memcpy(a, b, row);
        std::memcpy(b, tmp.data(), row);
    }
}

}  // namespace pb::render
