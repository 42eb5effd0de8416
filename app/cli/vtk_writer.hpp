// ParaView-readable particle series without a VTK dependency: one XML
// PolyData file (.vtp, ASCII) per frame and a .pvd collection listing them
// with their times (README, `run --vtk`).
#pragma once

#include "core/state.hpp"

#include <string>
#include <utility>
#include <vector>

namespace pb {

// The .vtp text of a state: Points (x y 0) in id order, PointData arrays
// radius, velocity (3 components), omega, angle, id.
std::string vtp_text(const State& s);

// The .pvd text: one DataSet per (time, file name relative to the .pvd).
std::string pvd_text(const std::vector<std::pair<double, std::string>>& entries);

}  // namespace pb
