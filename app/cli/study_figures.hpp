// The figures of the studies (render/), from the studies library's results.
#pragma once

#include "studies/sweep_run.hpp"
#include "studies/tradeoff.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pb {

// DIR/ubar.png and DIR/tau.png; returns the names written (none without a
// renderer; a renderer that cannot start is reported on stderr).
std::vector<std::string> write_sweep_figures(const studies::Sweep& sweep, const studies::SweepTables& tables,
                                             const std::vector<studies::MeanCurve>& curves,
                                             const std::filesystem::path& dir);

// tradeoff.png: error against CPU cost per (method, iterations) through its dt
// ladder, the Pareto front, 1 % and 5 % lines and the reference's own standard
// error (ref_se, relative). Appends the path written, or why not, to notes.
void write_tradeoff_figure(const studies::TradeoffStudy& study, double ref_se, const std::string& title,
                           const std::filesystem::path& path, std::vector<std::string>& notes);

}  // namespace pb
