// What `particlebox run` writes besides the data files: frames (PNG), the
// plots, a video through ffmpeg and a VTK particle series (README "Command line", the
// `run` table). Everything is driven from run_simulation's sample callback,
// so core stays free of rendering.
//
// Cadence: samples arrive every scene.run.output_interval, so the PNG frame
// and .vtp interval is rounded to a whole number M >= 1 of output intervals
// (default 1/30 s -> with output_interval 0.01 s every 0.03 s; --frame-every K
// steps -> K*dt rounded to the nearest multiple); the first is at t = 0 and
// the final state always gets one, so the last frame shows final_state.csv.
//
// The video plays at an exact, stated speed: video frame k shows the sample
// nearest to simulated time k * speed / fps (default speed 1: real time), so
// a run of T simulated seconds gives round(T * fps / speed) frames, a video
// T / speed long to within one frame; its last frame is the final state.
// When output_interval is coarser than speed / fps, samples repeat.
//
// Colour: speed (default), spin or flat. The automatic scale follows the run
// (render::RunColorScale, render/run_frame.hpp); --color-range MIN:MAX fixes it.
#pragma once

#include "core/metrics.hpp"
#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pb {

struct ExportOptions {
    bool frames = false;
    std::string frame_every;   // "" (1/30 s), "K" steps, "0.05s" or "0.05" seconds
    std::string size;          // "WxH", "" : 1280x720
    bool plot = false;
    bool video = false;
    std::string video_file;    // "" : video.mp4; relative to the out dir unless absolute
    double fps = 30.0;
    double speed = 1.0;        // video playback: simulated seconds per second of video
    bool vtk = false;
    std::string overlay = "auto";      // auto | side | top | bottom | off
    std::string color = "speed";       // flat | speed | spin
    std::string color_range = "auto";  // auto | MIN:MAX (m/s for speed, rad/s for spin)
    std::string plot_log = "auto";     // auto | none | x | y | xy: log axes of ubar.png and energy.png

    bool any() const { return frames || plot || video || vtk; }
};

// The curves of the run's plots, one entry per timeseries row.
struct RunSeries {
    std::vector<double> t, ubar, u_avg, ke_trans, ke_rot, ke_total, pe;
    void add(const Sample& s);
};
// The series of a timeseries.csv (its text; `source` names it in messages);
// throws SceneError when a column is missing or a row is malformed.
RunSeries read_timeseries(const std::string& csv_text, const std::string& source);

// Parses "WxH" with 16 <= W, H <= 8192; throws SceneError otherwise.
std::pair<int, int> parse_frame_size(const std::string& text);

// The frame interval in output intervals (>= 1); throws SceneError on bad text.
long frame_stride(const std::string& frame_every, const Scene& scene);
// The interval asked for, in simulated seconds (K steps: K dt).
double frame_stride_seconds(const std::string& frame_every, const Scene& scene);

// The absolute path of an executable found on PATH, or "" if none.
std::string find_on_path(const std::string& name);

class Exporter {
public:
    // Validates everything (size, cadence, ffmpeg on PATH) before anything is
    // written: throws SceneError for bad input.
    Exporter(const ExportOptions& options, const Scene& scene, const std::filesystem::path& out_dir);
    ~Exporter();  // without finish(): the temporary video is removed
    Exporter(const Exporter&) = delete;
    Exporter& operator=(const Exporter&) = delete;

    // Creates the renderer, clears old frames/vtk files, starts ffmpeg.
    // Call after the output directory exists, before the run.
    void start(const Simulation& sim);
    // Each sample of run_simulation (the state is sim.state()).
    void on_sample(const Simulation& sim, const Sample& s);
    // After the run: the final frame if not yet taken, the plots, the .pvd,
    // the video closed and renamed into place.
    void finish(const Simulation& sim, const RunResult& result);

    // A resumed run: the rows written before the checkpoint (for the plots
    // and the frame cadence) and the frames already in frames/ (numbering
    // goes on after them; nothing is cleared).
    void resume_after(const RunSeries& earlier, long frames_so_far);
    // particlebox plot: the plots of a finished run from its files, and with
    // --frames a frame of each state read back (the simulation holds it; Ubar
    // from the row of plot_finished's series nearest its time).
    void plot_finished(const RunSeries& series, std::optional<double> tau);
    void frame_of_state(const Simulation& sim, const std::filesystem::path& png);

    // Lines describing the written outputs, for the run's report.
    std::vector<std::string> written() const;

    double seconds() const { return seconds_; }  // wall time spent exporting
    // Non-empty when --frame-every had to be rounded to a whole number of
    // output intervals far from what was asked (e.g. 1 step -> 100 steps).
    const std::string& cadence_warning() const { return cadence_warning_; }

private:
    ExportOptions opt_;
    Scene scene_;
    std::filesystem::path out_;
    int width_ = 1280, height_ = 720;
    long stride_ = 1;
    std::string ffmpeg_;
    std::filesystem::path video_path_, video_tmp_;
    std::FILE* pipe_ = nullptr;

    int overlay_place_ = 0, color_mode_ = 1;  // render::OverlayPlace, render::ColorMode
    double range_lo_ = NAN, range_hi_ = NAN;  // a fixed --color-range
    bool log_x_ = false, log_y_ = false;
    bool haff_ = false;                       // a Haff-type cooling scene (periodic, no forces, f = 0)
    double haff_tau_ = NAN;                   // its tau_H from U0 (physics.md 8.2), s

    double video_t0_ = 0.0;                   // simulated time of video frame 0
    long video_next_ = 0;                     // index of the next video frame
    long video_written_ = 0;                  // frames handed to ffmpeg
    long video_pending_ = 0;                  // copies of video_rgba_ still to hand over
    std::vector<std::uint8_t> video_rgba_;

    long sample_index_ = 0;
    bool last_framed_ = false;
    Sample last_sample_;
    long frame_count_ = 0;
    std::vector<std::pair<double, std::string>> vtk_entries_;
    std::vector<std::pair<double, std::string>> wall_entries_;  // vtk/walls_NNNNN.vtp
    RunSeries series_;
    bool resumed_ = false;
    std::vector<std::string> notes_;  // e.g. why ubar.png was not written
    std::string cadence_warning_;
    double seconds_ = 0.0;

    struct RendererHolder;
    std::unique_ptr<RendererHolder> renderer_;

    bool needs_renderer() const { return opt_.frames || opt_.plot || opt_.video; }
    void take_frame(const Simulation& sim, const Sample& s, bool png, long video_copies);
    void render_state(const Simulation& sim, const Sample& s);
    void write_video_frames(const std::vector<std::uint8_t>& rgba, long copies);
    void flush_video_pending();
    double video_cadence() const { return opt_.speed / opt_.fps; }
    void write_plots(std::optional<double> tau);
    void close_video(bool keep);
};

}  // namespace pb
