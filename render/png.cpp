#include "png.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace pb::render {

namespace {

void append(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(context);
    const auto* bytes = static_cast<const unsigned char*>(data);
    out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

void write_png(const std::string& path, int width, int height,
               const std::uint8_t* rgba_top_first) {
    const std::string what = "cannot write PNG '" + path + "': ";
    if (width <= 0 || height <= 0 || !rgba_top_first)
        throw PngError(what + "empty image");

    // An opaque image (every frame and plot) is written as RGB, and with the
    // "sub" row filter instead of stb's trial of all five per row: 5x faster
    // (a 1280x720 frame: ~40 ms instead of ~230 ms here) for files ~25 % larger.
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    bool opaque = true;
    for (std::size_t i = 0; i < pixels && opaque; ++i) opaque = rgba_top_first[4 * i + 3] == 255;
    std::vector<unsigned char> rgb;
    if (opaque) {
        rgb.resize(pixels * 3);
        for (std::size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < 3; ++c) rgb[3 * i + c] = rgba_top_first[4 * i + c];
    }
    stbi_write_force_png_filter = 1;
    // encode in memory first so that file errors come with errno
    std::vector<unsigned char> encoded;
    const int channels = opaque ? 3 : 4;
    if (!stbi_write_png_to_func(append, &encoded, width, height, channels, opaque ? rgb.data() : rgba_top_first,
                                width * channels))
        throw PngError(what + "PNG encoding failed");

    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw PngError(what + std::strerror(errno));
    const bool written = std::fwrite(encoded.data(), 1, encoded.size(), f) == encoded.size();
    const int write_errno = errno;
    if (std::fclose(f) != 0 || !written) {
        const int e = written ? errno : write_errno;
        std::remove(tmp.c_str());
        throw PngError(what + std::strerror(e));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        std::remove(tmp.c_str());
        throw PngError(what + std::strerror(e));
    }
}

std::vector<std::uint8_t> read_png(const std::string& path, int& width, int& height) {
    int channels = 0;
    unsigned char* data = stbi_load(path.c_str(), &width, &height, &channels, 4);
    if (!data)
        throw PngError("cannot read PNG '" + path + "': " + stbi_failure_reason());
    std::vector<std::uint8_t> out(data, data + static_cast<std::size_t>(width) * height * 4);
    stbi_image_free(data);
    return out;
}

}  // namespace pb::render
