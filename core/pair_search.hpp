// Finding the overlapping pairs: brute force for a handful of particles, a
// uniform grid (cell list, counting sort into flat arrays) beyond that. Both
// give the same pairs in the same (i, j) order, so the contact resolution that
// follows does not depend on which one ran.
#pragma once

#include "scene.hpp"
#include "state.hpp"

#include <cstdint>
#include <vector>

namespace pb {

struct PairContact {
    std::int32_t i = 0, j = 0;  // particle indices, i < j
    Vec2 normal = Vec2::Zero(); // unit, from i to j (minimum image in a periodic box)
    double overlap = 0.0;       // r_i + r_j - distance, m (> 0)
};

enum class PairSearch { Auto, BruteForce, Grid };

class PairFinder {
public:
    // Below this many particles Auto uses brute force.
    static constexpr std::size_t kBruteForceMax = 48;

    // All pairs with distance < r_i + r_j, sorted by (i, j).
    void find(const State& s, const BoxParams& box, std::vector<PairContact>& out,
              PairSearch method = PairSearch::Auto);
    PairSearch last_method() const { return last_method_; }

private:
    void brute_force(const State& s, const BoxParams& box, std::vector<PairContact>& out);
    bool grid(const State& s, const BoxParams& box, std::vector<PairContact>& out);

    PairSearch last_method_ = PairSearch::Auto;
    std::vector<std::int32_t> cell_of_;     // (N) cell index of each particle
    std::vector<std::int32_t> cell_start_;  // (cells + 1) offsets into sorted_
    std::vector<std::int32_t> sorted_;      // (N) particle indices grouped by cell
    std::vector<PairContact> scratch_;      // pairs of one particle, before sorting by j
    std::vector<std::int32_t> scratch_cells_;  // (cells) fill cursor of the counting sort
};

// Separation x_j - x_i, through the nearest periodic image when the box is periodic.
inline Vec2 separation(const Vec2& xi, const Vec2& xj, const BoxParams& box) {
    Vec2 d = xj - xi;
    if (box.boundary == Boundary::Periodic) {
        if (d.x() > 0.5 * box.width) d.x() -= box.width;
        else if (d.x() < -0.5 * box.width) d.x() += box.width;
        if (d.y() > 0.5 * box.height) d.y() -= box.height;
        else if (d.y() < -0.5 * box.height) d.y() += box.height;
    }
    return d;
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
