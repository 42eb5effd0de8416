// The export options that are parsed before a run: frame size, frame
// cadence, and finding ffmpeg on PATH (export.hpp).
#include "export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <unistd.h>

namespace pb {

namespace fs = std::filesystem;

std::pair<int, int> parse_frame_size(const std::string& text) {
    static const std::regex re(R"(^\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*$)");
    std::smatch m;
    if (std::regex_match(text, m, re)) {
        const int w = std::stoi(m[1]), h = std::stoi(m[2]);
        if (w >= 16 && w <= 8192 && h >= 16 && h <= 8192) return {w, h};
    }
    throw SceneError("--size " + text + ": accepted WxH with 16 <= W,H <= 8192 (e.g. 1280x720)");
}

long frame_stride(const std::string& frame_every, const Scene& scene) {
    return std::max(1L, std::lround(frame_stride_seconds(frame_every, scene) / scene.run.output_interval));
}

double frame_stride_seconds(const std::string& frame_every, const Scene& scene) {
    double seconds = 1.0 / 30.0;
    if (!frame_every.empty()) {
        static const std::regex steps_re(R"(^\s*(\d{1,12})\s*$)");
        static const std::regex secs_re(R"(^\s*((\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?)\s*(s?)\s*$)");
        std::smatch m;
        const auto bad = [&]() {
            return SceneError("--frame-every " + frame_every +
                              ": accepted a whole number of steps K >= 1 (e.g. 10) or a simulated "
                              "time with a decimal point or an 's' (e.g. 0.05 or 0.05s)");
        };
        if (std::regex_match(frame_every, m, steps_re)) {
            const long k = std::stol(m[1]);
            if (k < 1) throw bad();
            seconds = double(k) * scene.integrator.dt;
        } else if (std::regex_match(frame_every, m, secs_re)) {
            seconds = std::strtod(m[1].str().c_str(), nullptr);
            if (!(seconds > 0.0) || !std::isfinite(seconds)) throw bad();
        } else {
            throw bad();
        }
    }
    return seconds;
}

std::string find_on_path(const std::string& name) {
    const char* path = std::getenv("PATH");
    if (!path) return "";
    std::string p = path;
    std::size_t start = 0;
    while (start <= p.size()) {
        std::size_t end = p.find(':', start);
        if (end == std::string::npos) end = p.size();
        std::string dir = p.substr(start, end - start);
        if (dir.empty()) dir = ".";
        const std::string candidate = dir + "/" + name;
        std::error_code ec;
        if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0)
            return fs::absolute(candidate, ec).string();
        start = end + 1;
    }
    return "";
}

}  // namespace pb
