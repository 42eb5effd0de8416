// What `particlebox run` writes besides the data files: frames (PNG), the
// plots, a video through ffmpeg and a VTK particle series (design.md, the
// `run` table). Everything is driven from run_simulation's sample callback,
// so core stays free of rendering.
//
// Cadence: samples arrive every scene.run.output_interval, so the frame
// interval is rounded to a whole number M >= 1 of output intervals
// (default 1/30 s -> with output_interval 0.01 s every 0.03 s; --frame-every K
// steps -> K*dt rounded to the nearest multiple). Frames, video frames and
// .vtp files share that cadence; the first is at t = 0 and the final state
// always gets one, so the last frame shows the state of final_state.csv.
#pragma once

#include "core/metrics.hpp"
#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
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
    bool vtk = false;

    bool any() const { return frames || plot || video || vtk; }
};

// Parses "WxH" with 16 <= W, H <= 8192; throws SceneError otherwise.
std::pair<int, int> parse_frame_size(const std::string& text);

// The frame interval in output intervals (>= 1); throws SceneError on bad text.
long frame_stride(const std::string& frame_every, const Scene& scene);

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

    // Lines describing the written outputs, for the run's report.
    std::vector<std::string> written() const;

    double seconds() const { return seconds_; }  // wall time spent exporting

private:
    ExportOptions opt_;
    Scene scene_;
    std::filesystem::path out_;
    int width_ = 1280, height_ = 720;
    long stride_ = 1;
    std::string ffmpeg_;
    std::filesystem::path video_path_, video_tmp_;
    std::FILE* pipe_ = nullptr;
    double speed_max_ = 0.0;

    long sample_index_ = 0;
    bool last_framed_ = false;
    Sample last_sample_;
    long frame_count_ = 0;
    std::vector<std::pair<double, std::string>> vtk_entries_;
    std::vector<double> t_, ubar_, ke_trans_, ke_rot_, ke_total_;
    double seconds_ = 0.0;

    struct RendererHolder;
    std::unique_ptr<RendererHolder> renderer_;

    bool needs_renderer() const { return opt_.frames || opt_.plot || opt_.video; }
    void take_frame(const Simulation& sim, const Sample& s);
    void write_plots(const RunResult& result);
    void close_video(bool keep);
};

}  // namespace pb
