// ParaView-readable particle series without a VTK dependency: one XML
// PolyData file (.vtp, ASCII) per frame and a .pvd collection listing them
// with their times (README, `run --vtk`).
#pragma once

#include "core/scene.hpp"
#include "core/state.hpp"

#include <string>
#include <utility>
#include <vector>

namespace pb {

// The .vtp text of a state: Points (x y 0) in id order, PointData arrays
// radius, mass, velocity (3 components), omega, angle, id, and with_groups
// (scenes with [[group]]) group.
std::string vtp_text(const State& s, bool with_groups = false);

// A particle .vtp of vtp_text read back (plot DIR --frames; final_state.csv
// is read into the same columns): each array by
// name, in the file's order (id order). mass is empty in files written before
// it was added (the caller takes it from the density then), group when the
// scene has no groups. Throws SceneError naming `source` on a malformed file.
struct VtpParticles {
    std::vector<double> x, y, vx, vy, radius, mass, omega, angle;
    std::vector<double> id, group;
};
VtpParticles read_vtp_particles(const std::string& text, const std::string& source);

// The (time, file) entries of part 0 (the particles) of a .pvd of pvd_text.
std::vector<std::pair<double, std::string>> read_pvd_particles(const std::string& text, const std::string& source);

// The .pvd text: one DataSet per (time, file name relative to the .pvd).
std::string pvd_text(const std::vector<std::pair<double, std::string>>& entries);

// The .vtp text of a scene's walls at time t, as lines (moving ones where
// core/scene.hpp's motion law puts them): the box sides of kind wall, each
// [[wall]] as a segment or a chain (a polygon closed by its first point) and
// each outlet. CellData: kind (0 box side, 1 obstacle, 2 outlet) and
// thickness (m, the capsule radius).
std::string walls_vtp_text(const Scene& scene, double t);

// The .pvd text of the particle series (part 0) and the walls series
// (part 1): ParaView reads both, in step, from the one collection.
std::string pvd_text(const std::vector<std::pair<double, std::string>>& particles,
                     const std::vector<std::pair<double, std::string>>& walls);

}  // namespace pb
