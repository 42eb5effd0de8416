// The files of [measure] fields and speed_histogram (physics.md 11.2) in a run
// directory: fields/fields_NNNNN.vti (ParaView image data, one per frame),
// fields/fields.pvd (the series in time), fields/fields.csv (every frame's
// cells as rows) and speed_histogram.csv. The numbers come from core
// (core/measure_fields.hpp).
#pragma once

#include "core/measure_fields.hpp"
#include "core/scene.hpp"
#include "studies/output_files.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace pb::studies {

// One frame as VTK XML image data (cell data on nx x ny cells).
std::string fields_vti_text(const FieldFrame& frame);
// The header of fields.csv, and one frame's rows (frame index k).
extern const char* const kFieldsCsvHeader;
std::string fields_csv_rows(const FieldFrame& frame, int k);
// speed_histogram.csv
std::string speed_histogram_csv(const SpeedHistogram& h);

// Writes the frames of a run into dir/fields: each .vti as its frame ends,
// the .pvd rewritten (atomically) after each, fields.csv appended and
// committed by finish().
class FieldWriter {
public:
    FieldWriter(const Scene& scene, const std::filesystem::path& dir);
    // A sample of the run (every output interval): adds it, and writes a frame
    // when field_interval has passed since the frame began.
    void add(const State& s, const ImpulseTally& impulses, double span);
    // The last, partial frame at the end of a run (if it has samples).
    void finish(double t_end);
    int frames() const { return frames_; }

private:
    void write_frame(double t_end);
    std::filesystem::path dir_;
    FieldAccumulator accumulator_;
    double interval_;
    double frame_start_ = 0.0;
    bool started_ = false;
    int frames_ = 0;
    std::unique_ptr<AtomicFile> csv_;
    std::vector<std::pair<double, std::string>> series_;
};

}  // namespace pb::studies
