// PNG files (write, read back, clean errors) and plots (curves, reference
// line and marker where the data says), off-screen.
#include "render_test_util.hpp"

#include "render/png.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace pb::render;
using pbtest::Image;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir() {
    const fs::path dir = fs::temp_directory_path() / "pb_test_render";
    fs::create_directories(dir);
    return dir;
}

}  // namespace

TEST_CASE("a frame PNG reads back with its size and pixels") {
    pb::BoxParams box;
    pb::State s;
    s.add({0.6, 0.2}, {0.0, 0.0}, 0.1, 1, 0.4);  // clear of the overlay box
    DrawOptions o;
    OverlayInfo info;
    info.title = "test";
    info.time_s = 1.5;
    info.particles = 1;
    info.ubar = 0.5;
    info.restitution = 0.8;
    info.friction = 0.5;
    info.fluid = "water";
    auto& r = pbtest::renderer();
    const auto rgba = r.render_frame_rgba(s, box, o, &info, 300, 200);
    const std::string path = (scratch_dir() / "frame.png").string();
    fs::remove(path);
    r.render_state_png(s, box, o, &info, 300, 200, path);
    REQUIRE(fs::exists(path));
    CHECK_FALSE(fs::exists(path + ".tmp"));
    int w = 0, h = 0;
    const auto back = read_png(path, w, h);
    CHECK(w == 300);
    CHECK(h == 200);
    CHECK(back == rgba);
    // upright: the disk's centre pixel is the particle colour
    const BoxView v = r.last_view();
    const pb::Vec2 c = v.to_pixel({0.6, 0.2});
    Image img{w, h, back};
    CHECK(pbtest::near(img.at(c.x(), c.y()), pbtest::to8(o.flat_color)));
    // the overlay drew light text into its panel, outside the box
    float pr[4];
    overlay_rect(v, r.last_overlay(), pr);
    CHECK((pr[2] <= v.left - v.wall_px || pr[3] <= v.top - v.wall_px || pr[1] >= v.bottom + v.wall_px));
    int light = 0;
    for (int y = std::max(0, int(pr[1])); y < std::min(h, int(pr[3])); ++y)
        for (int x = std::max(0, int(pr[0])); x < std::min(w, int(pr[2])); ++x)
            if (pbtest::brightness(img.at(x, y)) > 500) ++light;
    CHECK(light > 20);
}

TEST_CASE("writing a PNG into a missing directory fails cleanly") {
    const std::vector<std::uint8_t> rgba(4 * 4 * 4, 255);
    const std::string path = "/nonexistent-particlebox-dir/sub/frame.png";
    CHECK_THROWS_AS(write_png(path, 4, 4, rgba), PngError);
    try {
        write_png(path, 4, 4, rgba);
    } catch (const PngError& e) {
        const std::string what = e.what();
        CHECK(what.find(path) != std::string::npos);
        CHECK(what.find("No such file or directory") != std::string::npos);
    }
    CHECK_FALSE(fs::exists(path + ".tmp"));
    int w = 0, h = 0;
    CHECK_THROWS_AS(read_png("/nonexistent-particlebox-dir/x.png", w, h), PngError);
}

TEST_CASE("nice ticks are 1, 2 or 5 times a power of ten") {
    const auto t = nice_ticks(0.0, 1.0, 5, false);
    REQUIRE(t.size() == 6);
    CHECK(t[1] == doctest::Approx(0.2));
    CHECK(t[5] == doctest::Approx(1.0));
    CHECK(nice_step(30.0, 6) == doctest::Approx(5.0));
    CHECK(nice_step(0.07, 7) == doctest::Approx(0.01));
    CHECK(nice_step(1700.0, 4) == doctest::Approx(500.0));
    const auto l = nice_ticks(1e-4, 1e2, 8, true);
    REQUIRE(l.size() == 7);
    CHECK(l.front() == doctest::Approx(1e-4));
    CHECK(l.back() == doctest::Approx(1e2));
    const auto fine = nice_ticks(0.05, 1.0, 8, true);  // under two decades: 1-2-5
    CHECK(fine.size() == 5);  // 0.05 0.1 0.2 0.5 1
}

TEST_CASE("plot: curve, dashed 0.2 line and tau marker land where the data says") {
    const ImU32 blue = IM_COL32(0, 0, 255, 255);
    const ImU32 green = IM_COL32(0, 160, 0, 255);
    const ImU32 red = IM_COL32(230, 0, 0, 255);
    PlotSpec spec;
    spec.title = "Mean-speed ratio";
    spec.x.label = "t (s)";
    spec.y.label = "Ubar (-)";
    PlotCurve curve;
    curve.name = "e = 0.8";
    curve.color = blue;
    const double decay = 10.0;  // s
    for (int i = 0; i <= 400; ++i) {
        const double t = i * 0.1;
        curve.x.push_back(t);
        curve.y.push_back(std::exp(-t / decay));
    }
    spec.curves.push_back(curve);
    const double tau = decay * std::log(5.0);  // Ubar = 0.2
    spec.ref_lines.push_back({0.2, "0.2", green});
    spec.markers.push_back({tau, "tau = 16.1 s", red});
    spec.legend = false;  // keep the area free for the checks below

    for (bool log_y : {false, true}) {
        CAPTURE(log_y);
        spec.y.log = log_y;
        PlotTransform T;
        const int w = 900, h = 600;
        const std::string path = (scratch_dir() / (log_y ? "plot_log.png" : "plot.png")).string();
        pbtest::renderer().render_plot_png(spec, w, h, path, &T);
        // the pure transform agrees with the one drawn
        const PlotTransform P = plot_transform(PixelRect{0, 0, float(w), float(h)}, spec);
        CHECK(P.area.x0 == T.area.x0);
        CHECK(P.area.y1 == T.area.y1);
        CHECK(P.y0 == doctest::Approx(T.y0));
        int rw = 0, rh = 0;
        const Image img{w, h, read_png(path, rw, rh)};

        auto close_to = [&](double px, double py, ImU32 col, int radius) {
            const std::array<int, 3> want = {int(col & 0xff), int((col >> 8) & 0xff), int((col >> 16) & 0xff)};
            for (int dy = -radius; dy <= radius; ++dy)
                for (int dx = -radius; dx <= radius; ++dx)
                    if (pbtest::distance(img.at(int(std::floor(px)) + dx, int(std::floor(py)) + dy), want) < 90)
                        return true;
            return false;
        };
        // the curve at sample points (away from the line and the marker)
        for (double t : {1.0, 5.0, 9.0, 25.0, 35.0}) {
            CAPTURE(t);
            const ImVec2 p = T.to_pixel(t, std::exp(-t / decay));
            CHECK(close_to(p.x, p.y, blue, 1));
        }
        // the dashed line at y = 0.2: a good share of its row is green
        const int row = static_cast<int>(std::floor(T.pixel_y(0.2)));
        int on = 0, total = 0;
        for (int x = int(T.area.x0) + 2; x < int(T.pixel_x(tau)) - 5; ++x, ++total)
            if (close_to(x, row, green, 0)) ++on;
        CHECK(on > total / 3);
        CHECK(on < total);  // dashed, not solid
        // nothing green two rows off
        int off = 0;
        for (int x = int(T.area.x0) + 2; x < int(T.pixel_x(tau)) - 5; ++x)
            if (close_to(x, row + 3, green, 0) || close_to(x, row - 3, green, 0)) ++off;
        CHECK(off == 0);
        // the marker at x = tau: a dashed red column
        const int col = static_cast<int>(std::floor(T.pixel_x(tau)));
        on = total = 0;
        for (int y = int(T.area.y0) + 40; y < int(T.area.y1) - 2; ++y, ++total)
            if (close_to(col, y, red, 0)) ++on;
        CHECK(on > total / 3);
        int beside = 0;
        for (int y = int(T.area.y0) + 40; y < int(T.area.y1) - 2; ++y)
            if (close_to(col + 3, y, red, 0) || close_to(col - 3, y, red, 0)) ++beside;
        CHECK(beside == 0);
    }
}
