// The figures of the studies (render/), from the studies library's results.
#pragma once

#include "studies/sweep_run.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pb {

// DIR/ubar.png and DIR/tau.png; returns the names written (none without a
// renderer; a renderer that cannot start is reported on stderr).
std::vector<std::string> write_sweep_figures(const studies::Sweep& sweep, const studies::SweepTables& tables,
                                             const std::vector<studies::MeanCurve>& curves,
                                             const std::filesystem::path& dir);

}  // namespace pb
