// Finding the overlapping pairs: brute force for a handful of particles; beyond
// that a neighbour list (every pair closer than r_i + r_j + skin, found on a
// uniform grid) that is rebuilt only once some particle has moved half the
// skin since it was built, so a step costs a pass over the list instead of a
// pass over the grid. The skin follows the particles' speed: thin for a bed
// at rest (few candidates), thicker for a fast gas (rare rebuilds). A per-step
// grid is kept as a method of its own for comparison. All give the same pairs
// in the same (i, j) order, so the contact resolution that follows does not
// depend on which one ran.
#pragma once

#include "boundary.hpp"
#include "parallel.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace pb {

struct PairContact {
    std::int32_t i = 0, j = 0;  // particle indices, i < j
    Vec2 normal = Vec2::Zero(); // unit, from i to j (minimum image in a periodic box)
    double overlap = 0.0;       // r_i + r_j - distance, m (> 0)
};

enum class PairSearch { Auto, BruteForce, Grid, NeighborList };
const char* to_string(PairSearch method);

class PairFinder {
public:
    // Below this many particles Auto uses brute force.
    static constexpr std::size_t kBruteForceMax = 12;

    // All pairs with distance < r_i + r_j, sorted by (i, j). shear_offset:
    // how far the row of images above is displaced along x (Lees-Edwards
    // images, m; 0 otherwise).
    void find(const State& s, const BoxParams& box, std::vector<PairContact>& out,
              PairSearch method = PairSearch::Auto, double shear_offset = 0.0);
    PairSearch last_method() const { return last_method_; }
    // The particles were reordered, added, removed or resized: rebuild the list.
    void invalidate() { list_valid_ = false; }
    void set_threads(int threads) { threads_ = threads; }
    std::int64_t list_builds() const { return list_builds_; }
    std::size_t memory_bytes() const;
    // Fusing the list's check into the caller's last sweep over the particles
    // (the drift): the positions the list was built at, while a list for n
    // particles is held in a box without images (nullptr otherwise); the
    // caller then hands the largest squared displacement |x_i - built_i - D|^2 of
    // the positions the next find() sees to provide_displacement(), and that
    // find() skips its own sweep. The same figure as its own, so the same
    // rebuild decisions.
    const Vec2* list_origin(std::size_t n, const BoxParams& box) const {
        return list_valid_ && built_at_.size() == n && !box.periodic_x() && !box.periodic_y() ? built_at_.data()
                                                                                            : nullptr;
    }
    // the common shift D the caller's check subtracts: x_i - built_i - D (with list_origin)
    Vec2 list_shift() const { return drift_per_step_ * double(steps_since_build_ + 1); }
    void provide_displacement(double max2) {
        provided_max2_ = max2;
        displacement_provided_ = true;
    }

private:
    void brute_force(const State& s, const BoxParams& box, std::vector<PairContact>& out);
    // (the methods below see the sheared images through shear_offset_)
    // All pairs closer than r_i + r_j + margin, in cell order (not sorted); false
    // if the box is too small for a grid (then brute force serves).
    bool grid(const State& s, const BoxParams& box, double margin, std::vector<PairContact>& out);
    // The counting sort of the particles into the cells of the grid (cell_of_,
    // cell_start_, sorted_); false if the box is too small for a grid.
    // r_max: the largest radius (the cells are sized for it).
    bool sort_into_cells(const State& s, const BoxParams& box, double margin, double r_max);
    // The neighbour list's candidates (pairs closer than r_i + r_j + margin)
    // in (i, j) order, found in parallel: each worker takes a range of i and
    // scans the nine cells around each for j > i, so the workers' lists joined
    // in worker order are already sorted, whatever their number. False as
    // sort_into_cells. (Not for sheared images: grid() serves those.)
    bool list_candidates(const State& s, const BoxParams& box, double margin, double r_max);
    void neighbor_list(const State& s, const BoxParams& box, std::vector<PairContact>& out);
    // The skin for the next list: the one of a few that minimises the
    // estimated work per step (candidates tested every step, plus the
    // rebuild's share), from the fastest particle's displacement per step
    // since the last build.
    // (n particles, the smallest radius r_min and the mean diameter d)
    double choose_skin(std::size_t n, double r_min, double d, double displacement_per_step) const;

    PairSearch last_method_ = PairSearch::Auto;
    std::vector<std::int32_t> cell_of_;     // (N) cell index of each particle
    std::vector<std::int32_t> cell_start_;  // (cells + 1) offsets into sorted_
    std::vector<std::int32_t> sorted_;      // (N) particle indices grouped by cell
    std::vector<std::int32_t> scratch_cells_;  // (cells) fill cursor of the counting sort

    int threads_ = 1;
    double shear_offset_ = 0.0;  // m, Lees-Edwards images (0: none or not displaced)
    PerWorker<PairContact> per_worker_;  // contacts found by each worker, in worker order

    // the neighbour list
    bool list_valid_ = false;
    double skin_ = 0.0;                       // m
    struct Candidate {
        std::int32_t i, j;
    };
    std::vector<Candidate> candidates_;       // pairs closer than r_i + r_j + skin at the build, (i, j) order
    PerWorker<Candidate> worker_candidates_;  // found by each worker at a build
    long grid_nx_ = 1, grid_ny_ = 1;          // the grid of the last sort_into_cells
    std::int64_t steps_since_build_ = 0;
    double displacement_per_step_ = -1.0;     // m, the fastest particle's over the last list (< 0: not yet known)
    std::vector<Vec2> built_at_;              // (N x 2) m, positions at the build
    double built_offset_ = 0.0;               // m, the sheared images' offset at the build
    std::int64_t list_builds_ = 0;
    bool displacement_provided_ = false;      // provide_displacement() since the last find()
    double provided_max2_ = 0.0;              // m^2
    Vec2 drift_per_step_ = Vec2::Zero();      // m, the shift D of the check grows by this a step (list_drift)
    // At a rebuild: the drift and the displacement rate of the list ending.
    void list_drift(const State& s, const BoxParams& box);
};

// Cells of a uniform grid over a box: cells at least min_cell wide, and not
// many more of them than 4 per particle (a dilute or oddly shaped box grows its
// cells instead), the counts capped so that no extreme box overflows them.
struct GridDimensions {
    long nx = 1, ny = 1;
};
GridDimensions grid_dimensions(double width, double height, double min_cell, std::size_t particles);

// The cell of a coordinate already scaled to cells (x / cell width), in
// [0, cells - 1] whatever the value -- NaN and infinity included.
inline long cell_index(double scaled, long cells) {
    if (!(scaled > 0.0)) return 0;
    if (scaled >= double(cells - 1)) return cells - 1;
    return static_cast<long>(scaled);
}

// Separation x_j - x_i, through the nearest periodic image when the box is
// periodic; through the sheared rows when the images above are displaced by
// shear_offset (Lees-Edwards).
inline Vec2 separation(const Vec2& xi, const Vec2& xj, const BoxParams& box, double shear_offset = 0.0) {
    if (shear_offset != 0.0) return minimum_image_sheared(xj - xi, box.width, box.height, shear_offset);
    return minimum_image(xj - xi, box.width, box.height, box.periodic_x(), box.periodic_y());
}

// Unit normal and distance for a separation d; coincident centres get +x
// rather than a NaN.
inline double normal_of(const Vec2& d, Vec2& n) {
    const double dist = d.norm();
    if (dist > 0.0) n = d / dist;
    else n = Vec2(1.0, 0.0);
    return dist;
}

}  // namespace pb
