#include "export.hpp"

#include "output_files.hpp"
#include "vtk_writer.hpp"

#ifdef PARTICLEBOX_HAVE_RENDER
#include "render/flow_arrows.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/png.hpp"
#include "render/run_frame.hpp"
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace pb {

namespace fs = std::filesystem;

namespace {

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'') out += "'\\''";
        else out += c;
    }
    return out + "'";
}

// "1x", "2.5x", "0.1x" with the multiplication sign
std::string times(double speed) { return format("%g\xC3\x97", speed); }

std::string playback_text(double speed) {
    if (speed == 1.0) return "video: real time";
    return "video: " + times(speed) + (speed > 1 ? " real time" : " real time (slow motion)");
}

}  // namespace

void RunSeries::add(const Sample& s) {
    t.push_back(s.t);
    ubar.push_back(s.ubar ? *s.ubar : NAN);
    u_avg.push_back(s.u_avg);
    ke_trans.push_back(s.kinetic.translational);
    ke_rot.push_back(s.kinetic.rotational);
    ke_total.push_back(s.kinetic.total());
    pe.push_back(s.potential);
}

RunSeries read_timeseries(const std::string& csv_text, const std::string& source) {
    std::istringstream lines(csv_text);
    std::string header;
    std::getline(lines, header);
    std::vector<std::string> names;
    {
        std::istringstream cells(header);
        for (std::string c; std::getline(cells, c, ',');) names.push_back(c);
    }
    auto column = [&](const char* name) {
        const auto at = std::find(names.begin(), names.end(), name);
        if (at == names.end())
            throw SceneError(source + ": no column '" + name + "' in the header (is it a particlebox timeseries.csv?)");
        return static_cast<std::size_t>(at - names.begin());
    };
    const std::size_t t = column("t"), ubar = column("ubar"), u_avg = column("u_avg"), trans = column("ke_trans"),
                      rot = column("ke_rot"), total = column("ke_total"), pe = column("pe_gravity");
    RunSeries out;
    long row = 1;
    for (std::string line; std::getline(lines, line);) {
        ++row;
        if (line.empty()) continue;
        std::vector<std::string> cells;
        std::istringstream in(line);
        for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
        if (!line.empty() && line.back() == ',') cells.emplace_back();
        auto number = [&](std::size_t k, bool may_be_empty) {
            if (k >= cells.size()) throw SceneError(source + ": line " + std::to_string(row) + " has too few columns");
            if (cells[k].empty() && may_be_empty) return double(NAN);
            char* end = nullptr;
            const double x = std::strtod(cells[k].c_str(), &end);
            if (cells[k].empty() || *end)
                throw SceneError(source + ": line " + std::to_string(row) + ", column " + names[k] + ": '" + cells[k] +
                                 "' is not a number");
            return x;
        };
        out.t.push_back(number(t, false));
        out.ubar.push_back(number(ubar, true));
        out.u_avg.push_back(number(u_avg, false));
        out.ke_trans.push_back(number(trans, false));
        out.ke_rot.push_back(number(rot, false));
        out.ke_total.push_back(number(total, false));
        out.pe.push_back(number(pe, false));
    }
    return out;
}

#ifdef PARTICLEBOX_HAVE_RENDER
struct Exporter::RendererHolder {
    render::OffscreenRenderer renderer;
    render::RunColorScale scale;
    std::vector<std::uint8_t> rgba;
    RendererHolder(int w, int h, const render::RunColorScale& s) : renderer(w, h), scale(s) {}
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
    if (!opt_.frame_every.empty() && (opt_.frames || opt_.vtk)) {
        // what was asked against what the rows allow
        const double interval = scene_.run.output_interval, dt = scene_.integrator.dt;
        const double asked = double(frame_stride_seconds(opt_.frame_every, scene_)), got = double(stride_) * interval;
        if (std::fabs(got - asked) > 0.01 * asked)
            cadence_warning_ = format("--frame-every %s = %.4g s is rounded to %ld output interval(s) = %.4g s "
                                      "(%.0f steps): frames come with the timeseries rows; set run.output_interval "
                                      "smaller for finer frames",
                                      opt_.frame_every.c_str(), asked, stride_, got, std::round(got / dt));
    }
    {
        const std::string o = opt_.overlay;
        const char* names[] = {"auto", "side", "top", "bottom", "off"};
        overlay_place_ = -1;
        for (int i = 0; i < 5; ++i)
            if (o == names[i]) overlay_place_ = i;
        if (overlay_place_ < 0) throw SceneError("--overlay " + o + ": accepted auto, side, top, bottom or off");
#ifdef PARTICLEBOX_HAVE_RENDER  // (without it nothing is drawn: see above)
        const auto mode = render::color_mode_named(opt_.color);
        if (!mode) throw SceneError("--color " + opt_.color + ": accepted flat, speed, spin or group");
        color_mode_ = static_cast<int>(*mode);
#endif
        if (opt_.color_range != "auto") {
            static const std::regex re(R"(^\s*([-+]?[0-9.]+(?:[eE][-+]?\d+)?)\s*:\s*([-+]?[0-9.]+(?:[eE][-+]?\d+)?)\s*$)");
            std::smatch m;
            bool ok = std::regex_match(opt_.color_range, m, re);
            if (ok) {
                // the matched texts must outlive the end pointers strtod sets into them
                const std::string lo = m[1].str(), hi = m[2].str();
                char* end = nullptr;
                range_lo_ = std::strtod(lo.c_str(), &end);
                ok = *end == 0;
                range_hi_ = std::strtod(hi.c_str(), &end);
                ok = ok && *end == 0 && std::isfinite(range_lo_) && std::isfinite(range_hi_) && range_hi_ > range_lo_;
            }
            if (!ok)
                throw SceneError("--color-range " + opt_.color_range +
                                 ": accepted auto or MIN:MAX with MIN < MAX (m/s for speed, rad/s for spin), e.g. 0:0.5");
        }
        if (!(opt_.speed > 0.0 && opt_.speed <= 1e6))
            throw SceneError("--speed " + format("%g", opt_.speed) + ": accepted 0 < X <= 1e6 (simulated seconds per video second)");
        // Haff-type homogeneous cooling (physics.md 8): periodic, no forces, frictionless, one radius
        const auto& p = scene_.particles;
        haff_ = scene_.box.fully_periodic() && scene_.forces.gravity.norm() == 0.0 &&
                scene_.fluid.preset == "none" && scene_.collision.friction == 0.0 && scene_.explicit_particles.empty() &&
                !(p.radius_min > 0 && p.radius_max > 0) && scene_.collision.restitution < 1.0;
        const std::string lg = opt_.plot_log;
        if (lg == "auto") log_x_ = log_y_ = haff_;
        else if (lg == "none") log_x_ = log_y_ = false;
        else if (lg == "x") log_x_ = true;
        else if (lg == "y") log_y_ = true;
        else if (lg == "xy" || lg == "x,y" || lg == "yx") log_x_ = log_y_ = true;
        else throw SceneError("--plot-log " + lg + ": accepted auto, none, x, y or xy");
    }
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
    (void)sim;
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
        if (!resumed_) clear(out_ / "frames", "frame_");
    }
    if (opt_.vtk) {
        fs::create_directories(out_ / "vtk", ec);
        if (!fs::is_directory(out_ / "vtk")) throw std::runtime_error("cannot create " + (out_ / "vtk").string());
        clear(out_ / "vtk", "particles");
        clear(out_ / "vtk", "walls_");
    }
#ifdef PARTICLEBOX_HAVE_RENDER
    if (needs_renderer()) renderer_ = std::make_unique<RendererHolder>(
            width_, height_, render::RunColorScale(static_cast<render::ColorMode>(color_mode_), range_lo_, range_hi_));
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
    if (opt_.plot) series_.add(s);
    last_sample_ = s;
    last_framed_ = false;
    const bool png = sample_index_ % stride_ == 0;
    // the video frames whose time this sample is nearest to (samples are
    // output_interval apart); frames past t_max are left to finish()
    long copies = 0;
    if (sample_index_ == 0) video_t0_ = s.t;
    if (pipe_) {
        const double reach = s.t - video_t0_ + 0.5 * scene_.run.output_interval;
        const double cad = video_cadence();
        while ((video_next_ + copies) * cad <= reach * (1 + 1e-12) &&
               (video_next_ + copies) * cad < scene_.run.t_max - video_t0_ - 0.5 * cad)
            ++copies;
    }
    if (png || copies > 0) take_frame(sim, s, png, copies);
    ++sample_index_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Exporter::render_state(const Simulation& sim, const Sample& s) {
#ifdef PARTICLEBOX_HAVE_RENDER
    const State& state = sim.state();
    auto& r = *renderer_;
    render::DrawOptions draw = r.scale.next(state, s.t);
    render::add_group_legend(scene_, state, draw);
    render::OverlayInfo info =
        render::run_overlay(scene_, state, s.ubar, static_cast<render::OverlayPlace>(overlay_place_));
    if (opt_.video) info.playback = playback_text(opt_.speed);
    // a flowing fluid: its arrows beneath the particles, its kind and St in the panel (physics.md 12)
    render::FlowSamples flow;
    if (sim.forces().has_flow()) {
        const auto st = stokes_number(scene_);
        info.extra.push_back(std::string("flow: ") + to_string(scene_.fluid.flow) +
                             (st ? format("   St = %.3g", *st) : std::string()));
        flow = render::sample_flow(sim.forces().flow(), scene_.box, state.time);
        draw.flow = &flow;
    }
    r.renderer.render_frame_rgba(state, sim.scene(), draw, &info, width_, height_, r.rgba);
#else
    (void)sim;
    (void)s;
#endif
}

void Exporter::write_video_frames(const std::vector<std::uint8_t>& rgba, long copies) {
    const std::size_t bytes = std::size_t(width_) * height_ * 4;
    for (long i = 0; i < copies; ++i) {
        if (std::fwrite(rgba.data(), 1, bytes, pipe_) != bytes)
            throw std::runtime_error("--video: writing to ffmpeg failed (ffmpeg exited early?)");
        ++video_written_;
    }
}

void Exporter::flush_video_pending() {
    if (video_pending_ > 0) write_video_frames(video_rgba_, video_pending_);
    video_pending_ = 0;
}

void Exporter::take_frame(const Simulation& sim, const Sample& s, bool png, long video_copies) {
    const State& state = sim.state();
    if ((png && opt_.frames) || video_copies > 0) render_state(sim, s);
#ifdef PARTICLEBOX_HAVE_RENDER
    if (png && opt_.frames) {
        const std::string index = format("%05ld", frame_count_);
        render::write_png((out_ / "frames" / ("frame_" + index + ".png")).string(), width_, height_, renderer_->rgba);
    }
    if (video_copies > 0) {
        // held back one step, so that finish() can make the last frame the final state
        flush_video_pending();
        video_rgba_ = renderer_->rgba;
        video_pending_ = video_copies;
        video_next_ += video_copies;
    }
#endif
    if (!png) return;
    last_framed_ = true;
    if (opt_.vtk) {
        const std::string name = "particles_" + format("%05ld", frame_count_) + ".vtp";
        write_file_atomic((out_ / "vtk" / name).string(), vtp_text(state, sim.scene().has_groups()));
        vtk_entries_.emplace_back(s.t, name);
        const std::string walls = "walls_" + format("%05ld", frame_count_) + ".vtp";
        write_file_atomic((out_ / "vtk" / walls).string(), walls_vtp_text(sim.scene(), state.time));
        wall_entries_.emplace_back(s.t, walls);
    }
    ++frame_count_;
}

void Exporter::finish(const Simulation& sim, const RunResult& result) {
    const auto t0 = std::chrono::steady_clock::now();
    if (sample_index_ > 0 && !last_framed_) take_frame(sim, last_sample_, true, 0);
    if (pipe_ && sample_index_ > 0) {
        // round(T fps / speed) frames in all (at least one), the last one the final state
        const long total = std::max(1L, std::lround((last_sample_.t - video_t0_) / video_cadence()));
        const long before_last = std::max(0L, total - 1 - video_written_);
        write_video_frames(video_rgba_, std::min(video_pending_, before_last));
        video_pending_ = 0;
        render_state(sim, last_sample_);
#ifdef PARTICLEBOX_HAVE_RENDER
        write_video_frames(renderer_->rgba, std::max(1L, total - video_written_));
#endif
    }
    if (opt_.vtk) write_file_atomic((out_ / "vtk" / "particles.pvd").string(), pvd_text(vtk_entries_, wall_entries_));
    if (opt_.plot) write_plots(result.tau);
    close_video(true);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Exporter::resume_after(const RunSeries& earlier, long frames_so_far) {
    resumed_ = true;
    if (opt_.plot) series_ = earlier;
    sample_index_ = static_cast<long>(earlier.t.size());  // the PNG cadence counts rows from t = 0
    frame_count_ = frames_so_far;
}

void Exporter::plot_finished(const RunSeries& series, std::optional<double> tau) {
    const auto t0 = std::chrono::steady_clock::now();
    series_ = series;
#ifdef PARTICLEBOX_HAVE_RENDER
    if (!renderer_) renderer_ = std::make_unique<RendererHolder>(
            width_, height_, render::RunColorScale(static_cast<render::ColorMode>(color_mode_), range_lo_, range_hi_));
#endif
    write_plots(tau);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Exporter::frame_of_state(const Simulation& sim, const fs::path& png) {
#ifdef PARTICLEBOX_HAVE_RENDER
    if (!renderer_) renderer_ = std::make_unique<RendererHolder>(
            width_, height_, render::RunColorScale(static_cast<render::ColorMode>(color_mode_), range_lo_, range_hi_));
    Sample s = take_sample(sim, TauTracker(scene_.run));
    if (!series_.t.empty()) {
        // the row nearest the state's time
        const auto& t = series_.t;
        const double now = sim.state().time;
        std::size_t row = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), now) - t.begin());
        if (row == t.size() || (row > 0 && now - t[row - 1] < t[row] - now)) --row;
        s.ubar = std::isfinite(series_.ubar[row]) ? std::optional<double>(series_.ubar[row]) : std::nullopt;
    }
    render_state(sim, s);
    render::write_png(png.string(), width_, height_, renderer_->rgba);
#else
    (void)sim;
    (void)png;
#endif
}

void Exporter::write_plots(std::optional<double> tau) {
#ifdef PARTICLEBOX_HAVE_RENDER
    const int pw = 1200, ph = 800;
    const std::vector<double>& t_ = series_.t;
    const std::vector<double>& ubar_ = series_.ubar;
    const std::vector<double>& ke_trans_ = series_.ke_trans;
    const std::vector<double>& ke_rot_ = series_.ke_rot;
    const std::vector<double>& ke_total_ = series_.ke_total;
    const std::vector<double>& pe_ = series_.pe;
    if (haff_ && !series_.u_avg.empty() && t_.front() == 0.0) {
        // tau_H = pi sigma / (2 sqrt 2 (1 - e^2) phi g2 U0), physics.md 8.2, U0 from the row at t = 0
        const double n = static_cast<double>(scene_.particles.count), u0 = series_.u_avg.front();
        const double r = scene_.particles.radius, e = scene_.collision.restitution;
        const double phi = n * M_PI * r * r / (scene_.box.width * scene_.box.height);
        const double g2 = (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi));
        if (u0 > 0 && phi > 0) haff_tau_ = M_PI * 2 * r / (2 * std::sqrt(2.0) * (1 - e * e) * phi * g2 * u0);
    }
    const std::string tau_label = tau ? "\xCF\x84 = " + format("%.4g", *tau) + " s" : "";
    const std::string haff_name = "Haff's law, \xCF\x84_H = " + format("%.3g", haff_tau_) + " s";
    const bool haff_curve = haff_ && std::isfinite(haff_tau_);
    // a Haff curve on log axes: from the first sample after t = 0
    auto haff_series = [&](double power, double scale, std::vector<double>& x, std::vector<double>& y) {
        for (double t : t_) {
            x.push_back(t);
            y.push_back(scale / std::pow(1 + t / haff_tau_, power));
        }
    };
    std::error_code ec;
    const bool ubar_defined = std::any_of(ubar_.begin(), ubar_.end(), [](double u) { return std::isfinite(u); });
    if (!ubar_defined) {
        fs::remove(out_ / "ubar.png", ec);  // an older run's must not pass for this one's
        notes_.push_back("plots: ubar.png not written: Ubar is undefined (U(0) = 0: the run starts at rest)");
    } else {
        render::PlotSpec spec;
        using Reference = RunParams::UbarReference;
        const Reference reference = scene_.run.ubar_reference;
        spec.title = scene_.name + ": mean-speed ratio \xC5\xAA = " +
                     (reference == Reference::Peak    ? "U/U_peak (the largest U so far)"
                      : reference == Reference::Value ? "U/" + render::format_number(scene_.run.ubar_reference_speed) +
                                                            " m/s"
                                                      : std::string("U/U(0)"));
        spec.x.label = "t (s)";
        spec.y.label = "\xC5\xAA";
        spec.x.log = log_x_;
        spec.y.log = log_y_;
        // a little room right of the end, where tau and the threshold meet
        if (!log_x_ && !t_.empty() && t_.back() > 0.0) spec.x.min = 0.0, spec.x.max = 1.06 * t_.back();
        render::PlotCurve c;
        c.name = "\xC5\xAA (this run)";
        c.x = t_;
        c.y = ubar_;
        spec.curves.push_back(std::move(c));
        if (haff_curve) {
            render::PlotCurve h;
            h.name = haff_name;
            haff_series(1.0, 1.0, h.x, h.y);
            h.dashed = true;
            h.color = IM_COL32(90, 90, 90, 255);
            spec.curves.push_back(std::move(h));
        }
        const double thr = scene_.run.tau_threshold;
        spec.ref_lines.push_back({thr, "\xC5\xAA = " + render::format_number(thr), 0});
        if (tau) spec.markers.push_back({*tau, tau_label, 0});
        spec.legend = spec.curves.size() > 1;
        renderer_->renderer.render_plot_png(spec, pw, ph, (out_ / "ubar.png").string());
    }
    {
        render::PlotSpec spec;
        const bool has_pe = std::any_of(pe_.begin(), pe_.end(), [](double e) { return e != 0.0; });
        spec.title = scene_.name + (has_pe ? ": energy" : ": kinetic energy");
        spec.x.label = "t (s)";
        spec.y.label = "energy (J)";
        spec.x.log = log_x_;
        spec.y.log = log_y_;
        auto curve = [&](const char* name, const std::vector<double>& y, ImU32 color, float thickness, bool dashed) {
            render::PlotCurve c;
            c.name = name;
            c.x = t_;
            c.y = y;
            c.color = color;
            c.thickness = thickness;
            c.dashed = dashed;
            spec.curves.push_back(std::move(c));
        };
        // drawn in this order: the totals first and wider, the parts over them
        // (translational dashed: it often coincides with the kinetic total)
        if (has_pe) {
            std::vector<double> mech(t_.size());
            for (std::size_t i = 0; i < t_.size(); ++i) mech[i] = ke_total_[i] + pe_[i];
            curve("total (kinetic + potential)", mech, IM_COL32(40, 40, 40, 255), 3.0f, false);
            curve("potential (0 at the floor)", pe_, IM_COL32(148, 103, 189, 255), 2.0f, false);
        }
        curve("kinetic", ke_total_, IM_COL32(44, 160, 44, 255), 4.0f, false);
        curve("translational", ke_trans_, IM_COL32(31, 119, 180, 255), 2.0f, true);
        curve("rotational", ke_rot_, IM_COL32(255, 127, 14, 255), 2.0f, false);
        if (haff_curve && !ke_trans_.empty()) {
            render::PlotCurve h;
            h.name = haff_name;
            haff_series(2.0, ke_trans_.front(), h.x, h.y);
            h.dashed = true;
            h.color = IM_COL32(90, 90, 90, 255);
            spec.curves.push_back(std::move(h));
        }
        if (tau) spec.markers.push_back({*tau, tau_label, 0});
        spec.legend = true;
        renderer_->renderer.render_plot_png(spec, pw, ph, (out_ / "energy.png").string());
    }
#else
    (void)tau;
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
    const bool ubar_png =
        opt_.plot && std::any_of(series_.ubar.begin(), series_.ubar.end(), [](double u) { return std::isfinite(u); });
    if (opt_.plot)
        lines.push_back("plots: " + (ubar_png ? (out_ / "ubar.png").string() + ", " : std::string()) +
                        (out_ / "energy.png").string() +
                        (log_x_ || log_y_ ? std::string(" (log ") + (log_x_ && log_y_ ? "x and y" : log_x_ ? "x" : "y") +
                                                " axes" + (haff_ ? ", with Haff's law" : "") + ")"
                                          : ""));
    for (const auto& n : notes_) lines.push_back(n);
    if (opt_.video) {
        const double length = double(video_written_) / opt_.fps;
        lines.push_back(format("video: %s (%ld frames at %g fps = %.3f s for %.4g s simulated: %s, %dx%d)",
                               video_path_.string().c_str(), video_written_, opt_.fps, length,
                               last_sample_.t - video_t0_,
                               opt_.speed == 1.0 ? "real time" : format("%gx real time", opt_.speed).c_str(), width_,
                               height_));
        if (scene_.run.output_interval > video_cadence() * (1 + 1e-9))
            lines.push_back(format("video: run.output_interval %g s is longer than a video frame (%.4g s simulated): "
                                   "frames repeat; a smaller run.output_interval or a larger --speed plays smoother",
                                   scene_.run.output_interval, video_cadence()));
    }
    if (opt_.vtk)
        lines.push_back(format("vtk: %s (%ld frames of particles and walls, %s)", (out_ / "vtk" / "particles.pvd").string().c_str(),
                               frame_count_, cadence.c_str()));
    return lines;
}

}  // namespace pb
