#include "pair_search.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace {
// The skin of the neighbour list, relative to the smallest radius: larger
// lists, rarer rebuilds.
constexpr double kSkinPerRadius = 0.3;

inline bool by_pair(const PairContact& a, const PairContact& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
}

inline bool test_pair(const State& s, const BoxParams& box, double shear_offset, std::int32_t i, std::int32_t j,
                      PairContact& c, double margin = 0.0) {
    const Vec2 d = separation(s.position[i], s.position[j], box, shear_offset);
    const double sigma = s.radius[i] + s.radius[j] + margin;
    const double dist2 = d.squaredNorm();
    if (!(dist2 < sigma * sigma)) return false;
    c.i = i;
    c.j = j;
    c.overlap = sigma - margin - normal_of(d, c.normal);
    return true;
}
}  // namespace

GridDimensions grid_dimensions(double width, double height, double min_cell, std::size_t particles) {
    const double max_cells = 4.0 * double(particles) + 1024.0;
    const double cell = std::max(min_cell, std::sqrt(width * height / max_cells));
    GridDimensions g;
    g.nx = static_cast<long>(std::clamp(std::floor(width / cell), 1.0, max_cells));
    g.ny = static_cast<long>(std::clamp(std::floor(height / cell), 1.0, std::max(1.0, std::floor(max_cells / g.nx))));
    return g;
}

const char* to_string(PairSearch method) {
    switch (method) {
        case PairSearch::BruteForce: return "brute-force";
        case PairSearch::Grid: return "grid";
        case PairSearch::NeighborList: return "neighbor-list";
        case PairSearch::Auto: break;
    }
    return "auto";
}

void PairFinder::find(const State& s, const BoxParams& box, std::vector<PairContact>& out,
                      PairSearch method, double shear_offset) {
    out.clear();
    shear_offset_ = shear_offset;
    if (method == PairSearch::Auto)
        method = s.size() <= kBruteForceMax ? PairSearch::BruteForce : PairSearch::NeighborList;
    if (method == PairSearch::NeighborList) {
        neighbor_list(s, box, out);
        last_method_ = PairSearch::NeighborList;
        return;
    }
    if (method == PairSearch::Grid && grid(s, box, 0.0, out)) {
        std::sort(out.begin(), out.end(), by_pair);
        last_method_ = PairSearch::Grid;
        return;
    }
    out.clear();
    brute_force(s, box, out);
    last_method_ = PairSearch::BruteForce;
}

template <class T>
static std::size_t bytes_of(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

std::size_t PairFinder::memory_bytes() const {
    return bytes_of(cell_of_) + bytes_of(cell_start_) + bytes_of(sorted_) + bytes_of(scratch_cells_) +
           bytes_of(candidates_) + bytes_of(built_at_);
}

void PairFinder::neighbor_list(const State& s, const BoxParams& box, std::vector<PairContact>& out) {
    const std::size_t n = s.size();
    // rebuild once a particle may have moved half the skin (then no pair can
    // have closed the skin unseen)
    bool rebuild = !list_valid_ || built_at_.size() != n;
    // Sheared images move by themselves: a pair across the sheared edge closes
    // by the images' drift since the build plus both particles' displacements,
    // so the particles get half of what the drift has left of the skin.
    const double drift = std::abs(minimum_image(shear_offset_ - built_offset_, box.width));
    rebuild = rebuild || drift >= skin_;
    if (!rebuild) {
        const double limit2 = 0.25 * (skin_ - drift) * (skin_ - drift);
        per_worker_.resize(std::max(1, threads_));
        std::vector<char> moved(per_worker_.size(), 0);
        parallel_ranges(n, threads_, [&](std::size_t begin, std::size_t end, int w) {
            for (std::size_t i = begin; i < end; ++i)
                if (separation(built_at_[i], s.position[i], box, shear_offset_).squaredNorm() > limit2) {
                    moved[w] = 1;
                    break;
                }
        });
        rebuild = std::find(moved.begin(), moved.end(), 1) != moved.end();
    }
    if (rebuild) {
        skin_ = kSkinPerRadius * *std::min_element(s.radius.begin(), s.radius.end());
        candidates_.clear();
        if (!grid(s, box, skin_, candidates_)) {
            candidates_.clear();
            const auto m = static_cast<std::int32_t>(n);
            PairContact c;
            for (std::int32_t i = 0; i < m; ++i)
                for (std::int32_t j = i + 1; j < m; ++j)
                    if (test_pair(s, box, shear_offset_, i, j, c, skin_)) candidates_.push_back(c);
        }
        std::sort(candidates_.begin(), candidates_.end(), by_pair);
        built_at_ = s.position;
        built_offset_ = shear_offset_;
        list_valid_ = true;
        ++list_builds_;
    }
    // the candidates are in (i, j) order, and so are the workers' ranges of them
    per_worker_.resize(std::max(1, threads_));
    parallel_ranges(candidates_.size(), threads_, [&](std::size_t begin, std::size_t end, int w) {
        auto& found = per_worker_[w];
        found.clear();
        PairContact c;
        for (std::size_t k = begin; k < end; ++k)
            if (test_pair(s, box, shear_offset_, candidates_[k].i, candidates_[k].j, c)) found.push_back(c);
    });
    for (const auto& found : per_worker_) out.insert(out.end(), found.begin(), found.end());
    for (auto& found : per_worker_) found.clear();
}

void PairFinder::brute_force(const State& s, const BoxParams& box, std::vector<PairContact>& out) {
    const auto n = static_cast<std::int32_t>(s.size());
    PairContact c;
    for (std::int32_t i = 0; i < n; ++i)
        for (std::int32_t j = i + 1; j < n; ++j)
            if (test_pair(s, box, shear_offset_, i, j, c)) out.push_back(c);
}

bool PairFinder::grid(const State& s, const BoxParams& box, double margin, std::vector<PairContact>& out) {
    const auto n = static_cast<std::int32_t>(s.size());
    if (n == 0) return true;
    const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
    // no pair interacts farther apart than 2 r_max + margin
    const GridDimensions dims = grid_dimensions(box.width, box.height, 2.0 * r_max + margin, s.size());
    const bool periodic_x = box.periodic_x(), periodic_y = box.periodic_y();
    const long ncx = dims.nx, ncy = dims.ny;
    // a periodic axis needs 3 cells, else a neighbour cell repeats (4 along x
    // under sheared images: the shifted row is met in 4 cells)
    const bool sheared = shear_offset_ != 0.0;
    if ((periodic_x && ncx < (sheared ? 4 : 3)) || (periodic_y && ncy < 3)) return false;
    const double inv_cw = ncx / box.width, inv_ch = ncy / box.height;

    // counting sort of the particles into cells
    const long cells = ncx * ncy;
    cell_of_.resize(n);
    cell_start_.assign(cells + 1, 0);
    for (std::int32_t i = 0; i < n; ++i) {
        const long cx = cell_index(s.position[i].x() * inv_cw, ncx);
        const long cy = cell_index(s.position[i].y() * inv_ch, ncy);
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

    // Half stencil: each particle against the rest of its own cell and the
    // four cells east, north-east, north and north-west, so each pair is met
    // once. The caller puts them in (i, j) order.
    static const long stencil[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
    PairContact c;
    auto against_cell = [&](std::int32_t begin, std::int32_t end, long other) {
        const std::int32_t obegin = cell_start_[other], oend = cell_start_[other + 1];
        for (std::int32_t a = begin; a < end; ++a) {
            const std::int32_t i = sorted_[a];
            for (std::int32_t b = obegin; b < oend; ++b) {
                const std::int32_t j = sorted_[b];
                if (test_pair(s, box, shear_offset_, std::min(i, j), std::max(i, j), c, margin)) out.push_back(c);
            }
        }
    };
    // Sheared images: the top row's northern neighbours are the floor row
    // displaced by the offset, s cells: a top cell cx meets floor cells
    // floor(cx - s) - 1 .. floor(cx - s) + 2.
    const double shift_cells = shear_offset_ * inv_cw;
    for (long cy = 0; cy < ncy; ++cy) {
        const bool across_sheared_edge = sheared && cy == ncy - 1;
        for (long cx = 0; cx < ncx; ++cx) {
            const long cell = cy * ncx + cx;
            const std::int32_t begin = cell_start_[cell], end = cell_start_[cell + 1];
            if (begin == end) continue;
            for (std::int32_t a = begin; a < end; ++a) {
                const std::int32_t i = sorted_[a];
                for (std::int32_t b = a + 1; b < end; ++b) {
                    const std::int32_t j = sorted_[b];
                    if (test_pair(s, box, shear_offset_, std::min(i, j), std::max(i, j), c, margin)) out.push_back(c);
                }
            }
            for (const auto& offset : stencil) {
                if (across_sheared_edge && offset[1] == 1) continue;
                long nx = cx + offset[0], ny = cy + offset[1];
                if (periodic_x) nx = (nx + ncx) % ncx;
                else if (nx < 0 || nx >= ncx) continue;
                if (periodic_y) ny = (ny + ncy) % ncy;
                else if (ny >= ncy) continue;
                against_cell(begin, end, ny * ncx + nx);
            }
            if (across_sheared_edge) {
                const long first = static_cast<long>(std::floor(double(cx) - shift_cells)) - 1;
                for (long k = 0; k < 4; ++k) against_cell(begin, end, ((first + k) % ncx + ncx) % ncx);
            }
        }
    }
    return true;
}

}  // namespace pb
