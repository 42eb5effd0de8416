// The --plot figures of [measure] (physics.md 11.2), drawn from the files of a
// finished run directory: pressure.png (the virial pressure and each wall's),
// kT.png, speed.png (speed_histogram.csv against the 2D Maxwell-Boltzmann
// density) and groups.png (each population's mean height).
#pragma once

#include "core/scene.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pb {

// Returns the paths written (none for a scene without [measure] keys, or
// without the renderer).
std::vector<std::string> write_measure_figures(const Scene& scene, const std::filesystem::path& dir);

}  // namespace pb
