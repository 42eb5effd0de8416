#include "pair_search.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace {
inline bool test_pair(const State& s, const BoxParams& box, std::int32_t i, std::int32_t j,
                      PairContact& c) {
    const Vec2 d = separation(s.position[i], s.position[j], box);
    const double sigma = s.radius[i] + s.radius[j];
    const double dist2 = d.squaredNorm();
    if (!(dist2 < sigma * sigma)) return false;
    c.i = i;
    c.j = j;
    c.overlap = sigma - normal_of(d, c.normal);
    return true;
}
}  // namespace

void PairFinder::find(const State& s, const BoxParams& box, std::vector<PairContact>& out,
                      PairSearch method) {
    out.clear();
    if (method == PairSearch::Auto)
        method = s.size() <= kBruteForceMax ? PairSearch::BruteForce : PairSearch::Grid;
    if (method == PairSearch::Grid && grid(s, box, out)) {
        last_method_ = PairSearch::Grid;
        return;
    }
    out.clear();
    brute_force(s, box, out);
    last_method_ = PairSearch::BruteForce;
}

void PairFinder::brute_force(const State& s, const BoxParams& box, std::vector<PairContact>& out) {
    const auto n = static_cast<std::int32_t>(s.size());
    PairContact c;
    for (std::int32_t i = 0; i < n; ++i)
        for (std::int32_t j = i + 1; j < n; ++j)
            if (test_pair(s, box, i, j, c)) out.push_back(c);
}

bool PairFinder::grid(const State& s, const BoxParams& box, std::vector<PairContact>& out) {
    const auto n = static_cast<std::int32_t>(s.size());
    if (n == 0) return true;
    const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
    // no pair interacts farther apart than 2 r_max; in a very dilute box the
    // cells grow so that there are not many more cells than particles
    const double max_cells = 16.0 * n + 1024.0;
    const double reach = std::max(2.0 * r_max, std::sqrt(box.width * box.height / max_cells));
    const bool periodic = box.boundary == Boundary::Periodic;
    const long ncx = std::max(1L, static_cast<long>(box.width / reach));
    const long ncy = std::max(1L, static_cast<long>(box.height / reach));
    // a periodic grid needs 3 cells a side, else a neighbour cell repeats
    if (periodic && (ncx < 3 || ncy < 3)) return false;
    const double inv_cw = ncx / box.width, inv_ch = ncy / box.height;

    // counting sort of the particles into cells
    const long cells = ncx * ncy;
    cell_of_.resize(n);
    cell_start_.assign(cells + 1, 0);
    for (std::int32_t i = 0; i < n; ++i) {
        const long cx = std::clamp(static_cast<long>(s.position[i].x() * inv_cw), 0L, ncx - 1);
        const long cy = std::clamp(static_cast<long>(s.position[i].y() * inv_ch), 0L, ncy - 1);
        cell_of_[i] = static_cast<std::int32_t>(cy * ncx + cx);
        ++cell_start_[cell_of_[i] + 1];
    }
    for (long c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(n);
    {
        std::vector<std::int32_t>& fill = scratch_cells_;
        fill.assign(cell_start_.begin(), cell_start_.end() - 1);
        for (std::int32_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = i;
    }

    // for each i, the j > i in the 3 x 3 cells around it, then sorted by j
    PairContact c;
    for (std::int32_t i = 0; i < n; ++i) {
        const long cx = cell_of_[i] % ncx, cy = cell_of_[i] / ncx;
        scratch_.clear();
        for (long dy = -1; dy <= 1; ++dy) {
            long ny = cy + dy;
            if (periodic) ny = (ny + ncy) % ncy;
            else if (ny < 0 || ny >= ncy) continue;
            for (long dx = -1; dx <= 1; ++dx) {
                long nx = cx + dx;
                if (periodic) nx = (nx + ncx) % ncx;
                else if (nx < 0 || nx >= ncx) continue;
                const long cell = ny * ncx + nx;
                for (std::int32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
                    const std::int32_t j = sorted_[k];
                    if (j > i && test_pair(s, box, i, j, c)) scratch_.push_back(c);
                }
            }
        }
        if (scratch_.size() > 1)
            std::sort(scratch_.begin(), scratch_.end(),
                      [](const PairContact& a, const PairContact& b) { return a.j < b.j; });
        out.insert(out.end(), scratch_.begin(), scratch_.end());
    }
    return true;
}

}  // namespace pb
