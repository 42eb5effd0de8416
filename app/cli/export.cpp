#include "export.hpp"

#include "output_files.hpp"
#include "vtk_writer.hpp"

#ifdef PARTICLEBOX_HAVE_RENDER
#include "render/offscreen_renderer.hpp"
#include "render/png.hpp"
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <regex>
#include <stdexcept>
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
    const double interval = scene.run.output_interval;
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
    return std::max(1L, std::lround(seconds / interval));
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

namespace {

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'') out += "'\\''";
        else out += c;
    }
    return out + "'";
}

double max_speed(const State& s) {
    double m = 0.0;
    for (const auto& v : s.velocity) m = std::max(m, v.norm());
    return m;
}

}  // namespace

#ifdef PARTICLEBOX_HAVE_RENDER
struct Exporter::RendererHolder {
    render::OffscreenRenderer renderer;
    std::vector<std::uint8_t> rgba;
    RendererHolder(int w, int h) : renderer(w, h) {}
};
#else
struct Exporter::RendererHolder {};
#endif

Exporter::Exporter(const ExportOptions& options, const Scene& scene, const fs::path& out_dir)
    : opt_(options), scene_(scene), out_(out_dir) {
#ifndef PARTICLEBOX_HAVE_RENDER
    if (needs_renderer())
        throw SceneError("--frames, --plot and --video: this particlebox was built without the renderer "
                         "(install libosmesa6-dev and libimgui-dev and rebuild); --vtk still works");
#endif
    if (!opt_.size.empty()) std::tie(width_, height_) = parse_frame_size(opt_.size);
    stride_ = frame_stride(opt_.frame_every, scene_);
    if (opt_.video) {
        if (width_ % 2 || height_ % 2)
            throw SceneError("--size " + std::to_string(width_) + "x" + std::to_string(height_) +
                             ": --video needs even W and H (H.264, yuv420p); accepted e.g. 1280x720");
        if (!(opt_.fps > 0.0 && opt_.fps <= 1000.0))
            throw SceneError("--fps " + format("%g", opt_.fps) + ": accepted 0 < F <= 1000");
        ffmpeg_ = find_on_path("ffmpeg");
        if (ffmpeg_.empty())
            throw SceneError("--video: ffmpeg not found on PATH; install it (Debian: apt-get install ffmpeg) "
                             "or use --frames to write PNG frames");
        fs::path file = opt_.video_file.empty() ? fs::path("video.mp4") : fs::path(opt_.video_file);
        video_path_ = file.is_absolute() ? file : out_ / file;
        video_tmp_ = video_path_;
        video_tmp_ += ".tmp.mp4";
    }
}

Exporter::~Exporter() { close_video(false); }

void Exporter::start(const Simulation& sim) {
    const auto t0 = std::chrono::steady_clock::now();
    std::error_code ec;
    // old frames or series must not pass for this run's
    auto clear = [&](const fs::path& dir, const std::string& prefix) {
        if (!fs::is_directory(dir, ec)) return;
        for (const auto& e : fs::directory_iterator(dir, ec)) {
            const std::string name = e.path().filename().string();
            if (name.rfind(prefix, 0) == 0) fs::remove(e.path(), ec);
        }
    };
    if (opt_.frames) {
        fs::create_directories(out_ / "frames", ec);
        if (!fs::is_directory(out_ / "frames"))
            throw std::runtime_error("cannot create " + (out_ / "frames").string());
        clear(out_ / "frames", "frame_");
    }
    if (opt_.vtk) {
        fs::create_directories(out_ / "vtk", ec);
        if (!fs::is_directory(out_ / "vtk")) throw std::runtime_error("cannot create " + (out_ / "vtk").string());
        clear(out_ / "vtk", "particles");
    }
    const double v0 = max_speed(sim.state());
    if (v0 > 0.0) {
        speed_max_ = 1.2 * v0;
    } else {
        // a scene starting at rest: the speed of a fall through the box height
        const double g = scene_.forces.gravity.norm();
        speed_max_ = g > 0.0 ? std::sqrt(2.0 * g * scene_.box.height) : 1.0;
    }
#ifdef PARTICLEBOX_HAVE_RENDER
    if (needs_renderer()) renderer_ = std::make_unique<RendererHolder>(width_, height_);
#endif
    if (opt_.video) {
        fs::create_directories(video_path_.parent_path(), ec);
        std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg is an error from fwrite, not a kill
        const std::string cmd = shell_quote(ffmpeg_) + " -y -f rawvideo -pix_fmt rgba -s " +
                                std::to_string(width_) + "x" + std::to_string(height_) + " -r " +
                                format("%g", opt_.fps) +
                                " -i - -c:v libx264 -pix_fmt yuv420p -loglevel error -f mp4 " +
                                shell_quote(video_tmp_.string());
        pipe_ = ::popen(cmd.c_str(), "w");
        if (!pipe_) throw std::runtime_error("--video: cannot start ffmpeg");
    }
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Exporter::on_sample(const Simulation& sim, const Sample& s) {
    const auto t0 = std::chrono::steady_clock::now();
    if (opt_.plot) {
        t_.push_back(s.t);
        ubar_.push_back(s.ubar ? *s.ubar : NAN);
        ke_trans_.push_back(s.kinetic.translational);
        ke_rot_.push_back(s.kinetic.rotational);
        ke_total_.push_back(s.kinetic.total());
    }
    last_sample_ = s;
    last_framed_ = false;
    if (sample_index_ % stride_ == 0) take_frame(sim, s);
    ++sample_index_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Exporter::take_frame(const Simulation& sim, const Sample& s) {
    last_framed_ = true;
    const State& state = sim.state();
    const std::string index = format("%05ld", frame_count_);
    if (opt_.frames || opt_.video) {
#ifdef PARTICLEBOX_HAVE_RENDER
        render::DrawOptions draw;
        draw.color_mode = render::ColorMode::Speed;
        draw.speed_max = speed_max_;
        render::OverlayInfo info;
        info.title = scene_.name;
        info.time_s = s.t;
        info.particles = static_cast<long long>(state.size());
        info.ubar = s.ubar ? *s.ubar : NAN;
        info.restitution = scene_.collision.restitution;
        info.friction = scene_.collision.friction;
        info.fluid = scene_.fluid.preset;
        auto& r = *renderer_;
        r.renderer.render_frame_rgba(state, scene_.box, draw, &info, width_, height_, r.rgba);
        if (opt_.frames)
            render::write_png((out_ / "frames" / ("frame_" + index + ".png")).string(), width_, height_, r.rgba);
        if (pipe_) {
            const std::size_t bytes = std::size_t(width_) * height_ * 4;
            if (std::fwrite(r.rgba.data(), 1, bytes, pipe_) != bytes)
                throw std::runtime_error("--video: writing to ffmpeg failed (ffmpeg exited early?)");
        }
#endif
    }
    if (opt_.vtk) {
        const std::string name = "particles_" + index + ".vtp";
        write_file_atomic((out_ / "vtk" / name).string(), vtp_text(state));
        vtk_entries_.emplace_back(s.t, name);
    }
    ++frame_count_;
}

void Exporter::finish(const Simulation& sim, const RunResult& result) {
    const auto t0 = std::chrono::steady_clock::now();
    if (sample_index_ > 0 && !last_framed_) take_frame(sim, last_sample_);
    if (opt_.vtk) write_file_atomic((out_ / "vtk" / "particles.pvd").string(), pvd_text(vtk_entries_));
    if (opt_.plot) write_plots(result);
    close_video(true);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Exporter::write_plots(const RunResult& result) {
#ifdef PARTICLEBOX_HAVE_RENDER
    const int pw = 1200, ph = 800;
    {
        render::PlotSpec spec;
        spec.title = scene_.name + ": mean-speed ratio";
        spec.x.label = "t (s)";
        spec.y.label = "Ubar";
        // a little room right of the end, where tau and the threshold meet
        if (!t_.empty() && t_.back() > 0.0) spec.x.min = 0.0, spec.x.max = 1.06 * t_.back();
        render::PlotCurve c;
        c.name = "Ubar";
        c.x = t_;
        c.y = ubar_;
        spec.curves.push_back(std::move(c));
        const double thr = scene_.run.tau_threshold;
        spec.ref_lines.push_back({thr, "Ubar = " + render::format_number(thr), 0});
        if (result.tau) spec.markers.push_back({*result.tau, "tau = " + format("%.4g", *result.tau) + " s", 0});
        spec.legend = false;
        renderer_->renderer.render_plot_png(spec, pw, ph, (out_ / "ubar.png").string());
    }
    {
        render::PlotSpec spec;
        spec.title = scene_.name + ": kinetic energy";
        spec.x.label = "t (s)";
        spec.y.label = "energy (J)";
        render::PlotCurve tr, rot, tot;
        tr.name = "translational";
        tr.x = t_;
        tr.y = ke_trans_;
        rot.name = "rotational";
        rot.x = t_;
        rot.y = ke_rot_;
        tot.name = "total";
        tot.x = t_;
        tot.y = ke_total_;
        spec.curves = {std::move(tr), std::move(rot), std::move(tot)};
        if (result.tau) spec.markers.push_back({*result.tau, "tau = " + format("%.4g", *result.tau) + " s", 0});
        spec.legend = true;
        renderer_->renderer.render_plot_png(spec, pw, ph, (out_ / "energy.png").string());
    }
#else
    (void)result;
#endif
}

void Exporter::close_video(bool keep) {
    if (!pipe_) return;
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    std::error_code ec;
    if (!keep) {
        fs::remove(video_tmp_, ec);
        return;
    }
    if (status != 0) {
        fs::remove(video_tmp_, ec);
        throw std::runtime_error("--video: ffmpeg failed (status " + std::to_string(status) + ") writing " +
                                 video_path_.string());
    }
    fs::rename(video_tmp_, video_path_, ec);
    if (ec) {
        fs::remove(video_tmp_, ec);
        throw std::runtime_error("--video: cannot rename the video into " + video_path_.string());
    }
}

std::vector<std::string> Exporter::written() const {
    std::vector<std::string> lines;
    const std::string cadence = format("every %ld output interval(s) = %.4g s of simulated time", stride_,
                                       double(stride_) * scene_.run.output_interval);
    if (opt_.frames)
        lines.push_back(format("frames: %s/frames/frame_00000.png .. frame_%05ld.png (%ld, %dx%d, %s)",
                               out_.string().c_str(), frame_count_ - 1, frame_count_, width_, height_,
                               cadence.c_str()));
    if (opt_.plot)
        lines.push_back("plots: " + (out_ / "ubar.png").string() + ", " + (out_ / "energy.png").string());
    if (opt_.video)
        lines.push_back(format("video: %s (%ld frames at %g fps, %dx%d)", video_path_.string().c_str(),
                               frame_count_, opt_.fps, width_, height_));
    if (opt_.vtk)
        lines.push_back(format("vtk: %s (%ld .vtp files, %s)", (out_ / "vtk" / "particles.pvd").string().c_str(),
                               frame_count_, cadence.c_str()));
    return lines;
}

}  // namespace pb
