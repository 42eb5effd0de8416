// particlebox run --frames --plot --video --vtk: the export files of the README.
#include "app_helpers.hpp"

// The walls writer is tested in process as well, with Scenes built in code
// (no scene file has [[wall]] keys yet): test_app links only pbcore, so its
// one file is compiled here.
#include "app/cli/vtk_writer.cpp"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

using namespace pbtest;
namespace fs = std::filesystem;

namespace {

// width and height from a PNG's IHDR chunk (0, 0 if not a PNG)
std::pair<int, int> png_size(const fs::path& p) {
    const std::string b = read_text(p);
    if (b.size() < 24 || b.compare(1, 3, "PNG") != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
    auto be32 = [&](std::size_t o) {
        return int((unsigned char)b[o] << 24 | (unsigned char)b[o + 1] << 16 | (unsigned char)b[o + 2] << 8 |
                   (unsigned char)b[o + 3]);
    };
    return {be32(16), be32(20)};
}

std::string run_shell(const std::string& cmd) {
    std::string out;
    if (FILE* f = ::popen(cmd.c_str(), "r")) {
        char buf[512];
        while (std::fgets(buf, sizeof buf, f)) out += buf;
        ::pclose(f);
    }
    return out;
}

// numbers of the DataArray named `name` in a .vtp text
std::vector<double> vtp_array(const std::string& text, const std::string& name) {
    const std::string tag = "Name=\"" + name + "\"";
    std::size_t at = text.find(tag);
    if (at == std::string::npos) return {};
    at = text.find('>', at) + 1;
    const std::size_t end = text.find("</DataArray>", at);
    std::istringstream in(text.substr(at, end - at));
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    return v;
}

std::string format_frame(int i) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    return name;
}

std::string format_number_for_test(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

int count_of(const std::string& s, const std::string& what) {
    int n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

TEST_CASE("run --frames --plot --vtk --video writes frames, plots, a video and a VTK series") {
    const auto dir = scratch_dir("export");
    const auto r = run_particlebox(
        "run friction --tmax 0.5 --frames --plot --vtk --video --size 320x240 --out " + dir.string(), "export");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);

    // frames: continuous numbering from 00000, each 320x240
    int frames = 0;
    while (fs::exists(dir / "frames" / format_frame(frames))) ++frames;
    CHECK(frames >= 10);
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir / "frames")) {
        ++files;
        CHECK(e.path().extension() == ".png");
    }
    CHECK(files == frames);
    CHECK(png_size(dir / "frames" / "frame_00000.png") == std::make_pair(320, 240));
    CHECK(png_size(dir / "frames" / format_frame(frames - 1)) == std::make_pair(320, 240));

    CHECK(png_size(dir / "ubar.png") == std::make_pair(1200, 800));
    CHECK(png_size(dir / "energy.png") == std::make_pair(1200, 800));

    // video: real time, 0.5 s at 30 fps = 15 frames, at the frame size
    REQUIRE(fs::exists(dir / "video.mp4"));
    CHECK_FALSE(fs::exists(dir / "video.mp4.tmp.mp4"));
    const std::string probe = run_shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                        "stream=nb_read_frames,width,height -of csv=p=0 " +
                                        (dir / "video.mp4").string());
    CHECK(probe == "320,240,15\n");
    CHECK(r.out.find("real time") != std::string::npos);

    // VTK: one .vtp of particles (part 0) and one of walls (part 1) per
    // frame, the .pvd lists each with its time
    const std::string pvd = read_text(dir / "vtk" / "particles.pvd");
    CHECK(count_of(pvd, "<DataSet ") == 2 * frames);
    CHECK(count_of(pvd, "part=\"0\"") == frames);
    CHECK(count_of(pvd, "part=\"1\"") == frames);
    for (int i = 0; i < frames; ++i) {
        char name[64], walls[64];
        std::snprintf(name, sizeof name, "particles_%05d.vtp", i);
        std::snprintf(walls, sizeof walls, "walls_%05d.vtp", i);
        CHECK_MESSAGE(fs::exists(dir / "vtk" / name), name);
        CHECK_MESSAGE(pvd.find(std::string("file=\"") + name + "\"") != std::string::npos, name);
        CHECK_MESSAGE(fs::exists(dir / "vtk" / walls), walls);
        CHECK_MESSAGE(pvd.find(std::string("part=\"1\" file=\"") + walls + "\"") != std::string::npos, walls);
    }
    CHECK(pvd.find("timestep=\"0\"") != std::string::npos);
    {
        // friction's walls: the four sides of its 0.8 m box, as four lines
        const std::string w = read_text(dir / "vtk" / "walls_00000.vtp");
        CHECK(w.find("NumberOfLines=\"4\"") != std::string::npos);
        const auto pts = vtp_array(w, "Points");
        REQUIRE(pts.size() == 24);
        double x_max = 0, y_max = 0;
        for (std::size_t k = 0; k < pts.size(); k += 3) x_max = std::max(x_max, pts[k]), y_max = std::max(y_max, pts[k + 1]);
        CHECK(x_max == doctest::Approx(0.8));
        CHECK(y_max == doctest::Approx(0.8));
        CHECK(vtp_array(w, "kind") == std::vector<double>{0, 0, 0, 0});
    }

    // the last .vtp is the final state: same positions and radii as final_state.csv
    char last[64];
    std::snprintf(last, sizeof last, "particles_%05d.vtp", frames - 1);
    const std::string vtp = read_text(dir / "vtk" / last);
    const auto points = vtp_array(vtp, "Points");
    const auto radius = vtp_array(vtp, "radius");
    std::istringstream fin(read_text(dir / "final_state.csv"));
    std::string line;
    std::getline(fin, line);  // header
    std::size_t i = 0;
    while (std::getline(fin, line)) {
        double id, x, y, vx, vy, angle, omega, rad, mass;
        REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &id, &x, &y, &vx, &vy, &angle,
                            &omega, &rad, &mass) == 9);
        REQUIRE(3 * i + 2 < points.size());
        REQUIRE(i < radius.size());
        CHECK(points[3 * i] == doctest::Approx(x).epsilon(1e-12));
        CHECK(points[3 * i + 1] == doctest::Approx(y).epsilon(1e-12));
        CHECK(points[3 * i + 2] == 0.0);
        CHECK(radius[i] == doctest::Approx(rad).epsilon(1e-12));
        ++i;
    }
    CHECK(i == 35);
    CHECK(points.size() == 3 * i);
    // and the .pvd's last time is the run's end time (0.5 s)
    const std::size_t last_entry = pvd.rfind("timestep=\"");
    REQUIRE(last_entry != std::string::npos);
    CHECK(std::stod(pvd.substr(last_entry + 10)) == doctest::Approx(0.5).epsilon(1e-9));
    for (const auto& e : fs::recursive_directory_iterator(dir)) CHECK(e.path().extension() != ".tmp");
    fs::remove_all(dir);
}

TEST_CASE("run --video without ffmpeg on PATH exits 2 naming ffmpeg, before writing anything") {
    const auto dir = scratch_dir("noffmpeg");
    const std::string bin = fs::absolute(binary()).string();
    const auto out = dir / "out";
    const auto r = run_shell("env PATH=/nonexistent " + bin + " run friction --tmax 0.1 --video --out " +
                             out.string() + " >/dev/null 2>" + (dir / "err").string() + "; echo $?");
    CHECK(r == "2\n");
    CHECK(read_text(dir / "err").find("ffmpeg") != std::string::npos);
    CHECK_FALSE(fs::exists(out / "timeseries.csv"));
    fs::remove_all(dir);
}

TEST_CASE("run --size and --frame-every reject bad values with exit 2") {
    const auto dir = scratch_dir("badsize");
    for (const char* size : {"0x0", "100000x100000", "abc", "320x", "15x100"}) {
        const auto r = run_particlebox(std::string("run friction --tmax 0.1 --frames --size ") + size + " --out " +
                                       dir.string());
        CHECK_MESSAGE(r.exit_code == 2, size);
        CHECK_MESSAGE(r.err.find("--size") != std::string::npos, size);
    }
    const auto odd = run_particlebox("run friction --tmax 0.1 --video --size 321x240 --out " + dir.string());
    CHECK(odd.exit_code == 2);
    for (const char* every : {"0", "-3", "x", "0.0s"}) {
        const auto r = run_particlebox(std::string("run friction --tmax 0.1 --frames --frame-every=") + every +
                                       " --out " + dir.string());
        CHECK_MESSAGE(r.exit_code == 2, every);
    }
    CHECK_FALSE(fs::exists(dir / "timeseries.csv"));
    fs::remove_all(dir);
}

TEST_CASE("run --frame-every in steps and in seconds sets the cadence") {
    const auto dir = scratch_dir("cadence");
    // friction: dt 1e-4 s, output_interval 0.01 s; 0.1 s every 0.05 s -> t = 0, 0.05, 0.1: 3 files
    REQUIRE(run_particlebox("run friction --tmax 0.1 --vtk --force --frame-every 500 --out " + dir.string()).exit_code == 0);
    CHECK(count_of(read_text(dir / "vtk" / "particles.pvd"), "part=\"0\"") == 3);
    REQUIRE(run_particlebox("run friction --tmax 0.1 --vtk --force --frame-every 100 --out " + dir.string()).exit_code == 0);
    CHECK(count_of(read_text(dir / "vtk" / "particles.pvd"), "part=\"0\"") == 11);
    REQUIRE(run_particlebox("run friction --tmax 0.1 --vtk --force --frame-every 0.05s --out " + dir.string()).exit_code == 0);
    CHECK(count_of(read_text(dir / "vtk" / "particles.pvd"), "part=\"0\"") == 3);
    REQUIRE(run_particlebox("run friction --tmax 0.1 --vtk --force --frame-every 0.05 --out " + dir.string()).exit_code == 0);
    CHECK(count_of(read_text(dir / "vtk" / "particles.pvd"), "part=\"0\"") == 3);
    CHECK_FALSE(fs::exists(dir / "vtk" / "particles_00003.vtp"));  // an earlier run's extra files are gone
    CHECK_FALSE(fs::exists(dir / "vtk" / "walls_00003.vtp"));
    fs::remove_all(dir);
}

namespace {

double video_seconds(const fs::path& file) {
    const std::string d = run_shell("ffprobe -v error -show_entries format=duration -of csv=p=0 " + file.string());
    return d.empty() ? -1.0 : std::stod(d);
}

}  // namespace

TEST_CASE("run --video plays in real time by default and at --speed X when asked") {
    const auto dir = scratch_dir("video_speed");
    struct Case {
        std::string args;
        double tmax, speed, fps;
    };
    // 0.7 s at 30 fps is 21 frames (the old cadence, rounded to 0.03 s, gave 24 = 0.8 s);
    // output_interval 0.05 s is coarser than a frame: frames repeat, the length stays exact
    const Case cases[] = {{"", 0.7, 1.0, 30.0},
                          {"--speed 2", 1.0, 2.0, 30.0},
                          {"--speed 0.5 --fps 24", 0.25, 0.5, 24.0},
                          {"--set run.output_interval=0.05", 0.7, 1.0, 30.0}};
    int k = 0;
    for (const Case& c : cases) {
        CAPTURE(c.args);
        const fs::path out = dir / ("v" + std::to_string(k++));
        const auto r = run_particlebox("run friction --tmax " + format_number_for_test(c.tmax) + " --video --size 160x120 " +
                                           c.args + " --out " + out.string(),
                                       "video_speed");
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        const double want = c.tmax / c.speed;
        const double got = video_seconds(out / "video.mp4");
        CHECK(std::abs(got - want) <= 1.0 / c.fps + 1e-6);
        CHECK(r.out.find(c.speed == 1.0 ? "real time" : "x real time") != std::string::npos);
    }
    fs::remove_all(dir);
}

TEST_CASE("run --plot writes no ubar.png when Ubar is undefined and says why") {
    const auto dir = scratch_dir("no_ubar");
    // an older run's ubar.png must not pass for this one's
    fs::create_directories(dir);
    { std::ofstream(dir / "ubar.png") << "old"; }
    const auto r = run_particlebox("run bounce --tmax 0.3 --plot --force --out " + dir.string(), "no_ubar");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK_FALSE(fs::exists(dir / "ubar.png"));
    CHECK(png_size(dir / "energy.png") == std::make_pair(1200, 800));
    CHECK(r.out.find("ubar.png not written: Ubar is undefined") != std::string::npos);
    // with Ubar defined, it is written
    const auto r2 = run_particlebox("run friction --tmax 0.2 --plot --force --out " + dir.string(), "no_ubar");
    REQUIRE(r2.exit_code == 0);
    CHECK(png_size(dir / "ubar.png") == std::make_pair(1200, 800));
    fs::remove_all(dir);
}

TEST_CASE("run --overlay, --color, --color-range, --speed and --plot-log reject bad values with exit 2") {
    const auto dir = scratch_dir("bad_render_opts");
    const char* bad[] = {"--frames --overlay left",     "--frames --color rainbow", "--frames --color-range 1:0",
                         "--frames --color-range fast", "--video --speed 0",        "--plot --plot-log z"};
    for (const char* b : bad) {
        CAPTURE(b);
        const auto r = run_particlebox(std::string("run friction --tmax 0.1 ") + b + " --out " + (dir / "o").string(),
                                       "bad_render_opts");
        CHECK(r.exit_code == 2);
        CHECK_FALSE(fs::exists(dir / "o" / "frames"));
    }
    // good ones run
    const auto ok = run_particlebox("run friction --tmax 0.05 --frames --overlay top --color spin --color-range -1:1 "
                                    "--plot --plot-log xy --out " + (dir / "ok").string(),
                                    "bad_render_opts");
    INFO(ok.err);
    CHECK(ok.exit_code == 0);
    CHECK(fs::exists(dir / "ok" / "frames" / "frame_00000.png"));
    fs::remove_all(dir);
}

TEST_CASE("walls_NNNNN.vtp: obstacles as lines and chains at their displaced position, outlets, open sides left out") {
    pb::Scene sc;
    sc.box.width = 1.0;
    sc.box.height = 0.5;
    sc.box.left.kind = pb::SideKind::Open;      // not a wall: not written
    sc.box.floor.amplitude = 0.01;              // vibrating floor
    sc.box.floor.frequency = 10.0;
    pb::WallParams seg;
    seg.points = {{0.1, 0.2}, {0.3, 0.2}};
    seg.thickness = 0.005;
    seg.amplitude = {0.0, 0.05};
    seg.frequency = 10.0;
    pb::WallParams poly;
    poly.kind = pb::WallShape::Polygon;
    poly.points = {{0.5, 0.1}, {0.7, 0.1}, {0.6, 0.3}};
    poly.velocity = {0.1, 0.0};
    sc.walls = {seg, poly};
    pb::OutletParams out;
    out.a = {0.4, 0.0};
    out.b = {0.6, 0.0};
    sc.outlets.push_back(out);

    const double t = 1.0 / (4.0 * 10.0);  // a quarter period: sin = 1
    const std::string w = pb::walls_vtp_text(sc, t);
    // right, floor, ceiling; the segment; the triangle closed (4 points); the outlet
    CHECK(w.find("NumberOfPoints=\"14\"") != std::string::npos);
    CHECK(w.find("NumberOfLines=\"6\"") != std::string::npos);
    CHECK(vtp_array(w, "kind") == std::vector<double>{0, 0, 0, 1, 1, 2});
    CHECK(vtp_array(w, "offsets") == std::vector<double>{2, 4, 6, 8, 12, 14});
    const auto th = vtp_array(w, "thickness");
    REQUIRE(th.size() == 6);
    CHECK(th[3] == doctest::Approx(0.005));
    const auto p = vtp_array(w, "Points");
    REQUIRE(p.size() == 14 * 3);
    auto point = [&](int i) { return std::make_pair(p[3 * i], p[3 * i + 1]); };
    CHECK(point(2).second == doctest::Approx(0.01));             // the floor raised by its amplitude
    CHECK(point(6).second == doctest::Approx(0.25));             // the segment at 0.2 + 0.05
    CHECK(point(8).first == doctest::Approx(0.5 + 0.1 * t));     // the triangle translated
    CHECK(point(11).first == point(8).first);                    // and closed
    CHECK(point(12).first == doctest::Approx(0.4));              // the outlet
    // the connectivity is 0..13 in order
    const auto conn = vtp_array(w, "connectivity");
    REQUIRE(conn.size() == 14);
    for (int i = 0; i < 14; ++i) CHECK(conn[i] == i);

    const std::string pvd = pb::pvd_text({{0.0, "particles_00000.vtp"}}, {{0.0, "walls_00000.vtp"}});
    CHECK(pvd.find("part=\"0\" file=\"particles_00000.vtp\"") != std::string::npos);
    CHECK(pvd.find("part=\"1\" file=\"walls_00000.vtp\"") != std::string::npos);
}
