// PNG files through stb_image_write (Debian's libstb carries the implementation).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pb::render {

struct PngError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Writes width x height RGBA8 pixels, top row first. Atomic: the image goes to
// "<path>.tmp" and is renamed over path only when complete, so a reader never
// sees half a file. Throws PngError naming the path and the reason.
void write_png(const std::string& path, int width, int height,
               const std::uint8_t* rgba_top_first);
inline void write_png(const std::string& path, int width, int height,
                      const std::vector<std::uint8_t>& rgba_top_first) {
    if (rgba_top_first.size() < static_cast<std::size_t>(width) * height * 4)
        throw PngError("cannot write PNG '" + path + "': pixel buffer smaller than the image");
    write_png(path, width, height, rgba_top_first.data());
}

// Reads a PNG as RGBA8, top row first. Throws PngError.
std::vector<std::uint8_t> read_png(const std::string& path, int& width, int& height);

}  // namespace pb::render
