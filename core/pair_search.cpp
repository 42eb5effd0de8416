#include "pair_search.hpp"

#include "parallel.hpp"
#include "sorting.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace pb {

namespace {
// Pair tests from which the neighbour list's per-step tests run in parallel
// (where the step's particle loops do): a test costs ~20 cycles, far more
// than a particle's update.
constexpr std::size_t kParallelMinPairTests = 1024;
// The skin of the neighbour list, relative to the smallest radius: larger
// lists, rarer rebuilds.
constexpr double kSkinPerRadius = 0.3;

inline bool by_pair(const PairContact& a, const PairContact& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
}

// Which images a separation goes through: none (a walled box: a plain
// difference), the periodic ones, or the sheared rows.
enum class Images { None, Periodic, Sheared };
Images images_of(const BoxParams& box, double shear_offset) {
    if (shear_offset != 0.0) return Images::Sheared;
    return box.periodic_x() || box.periodic_y() ? Images::Periodic : Images::None;
}
template <Images kImages>
inline Vec2 separation_through(const Vec2& xi, const Vec2& xj, const BoxParams& box, double shear_offset) {
    if constexpr (kImages == Images::None) return xj - xi;
    else if constexpr (kImages == Images::Periodic) return separation(xi, xj, box);
    else return separation(xi, xj, box, shear_offset);
}
// Calls body.template operator()<kImages>() for the box's kind of images.
template <class Body>
inline void with_images(const BoxParams& box, double shear_offset, Body&& body) {
    switch (images_of(box, shear_offset)) {
        case Images::None: return body(std::integral_constant<Images, Images::None>{});
        case Images::Periodic: return body(std::integral_constant<Images, Images::Periodic>{});
        case Images::Sheared: return body(std::integral_constant<Images, Images::Sheared>{});
    }
}

// The separation of particle j from i, their reach r_i + r_j + margin, and
// whether j is within it: the one distance test of the pair search.
struct Reach {
    Vec2 d;
    double sigma;
    bool within;
};
template <Images kImages>
inline Reach reach_of(const Vec2& xi, double ri, const Vec2& xj, double rj, double margin, const BoxParams& box,
                      double shear_offset) {
    const Vec2 d = separation_through<kImages>(xi, xj, box, shear_offset);
    const double sigma = ri + rj + margin;
    return {d, sigma, d.squaredNorm() < sigma * sigma};
}

template <Images kImages = Images::Sheared>
inline bool test_pair(const State& s, const BoxParams& box, double shear_offset, std::int32_t i, std::int32_t j,
                      PairContact& c, double margin = 0.0) {
    const Reach r = reach_of<kImages>(s.position[i], s.radius[i], s.position[j], s.radius[j], margin, box, shear_offset);
    if (!r.within) return false;
    c.i = i;
    c.j = j;
    c.overlap = r.sigma - margin - normal_of(r.d, c.normal);
    return true;
}

// The smallest, largest and mean radius in one pass (four lanes, so that the
// loop is not one long chain of dependent additions: 10^5 radii took ~0.4
// Mcycles that way, at every rebuild). The mean only guides the choice of the
// skin, which changes when the list is rebuilt and never which pairs it finds:
// its last bits do not matter.
struct RadiusRange {
    double min = HUGE_VAL, max = -HUGE_VAL, mean = 0.0;
};
RadiusRange radius_range(const std::vector<double>& radius) {
    constexpr std::size_t kLanes = 4;
    RadiusRange lane[kLanes];  // (mean: the lane's sum, until the end)
    auto add = [](RadiusRange& l, double r) {
        l.min = std::min(l.min, r);
        l.max = std::max(l.max, r);
        l.mean += r;
    };
    const std::size_t n = radius.size();
    std::size_t k = 0;
    for (; k + kLanes <= n; k += kLanes)
        for (std::size_t l = 0; l < kLanes; ++l) add(lane[l], radius[k + l]);
    for (; k < n; ++k) add(lane[0], radius[k]);
    RadiusRange range;
    for (const RadiusRange& l : lane) {
        range.min = std::min(range.min, l.min);
        range.max = std::max(range.max, l.max);
        range.mean += l.mean;
    }
    range.mean /= double(std::max<std::size_t>(n, 1));
    return range;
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
    shear_offset_ = shear_offset;
    if (method == PairSearch::Auto)
        method = s.size() <= kBruteForceMax ? PairSearch::BruteForce : PairSearch::NeighborList;
    if (method == PairSearch::NeighborList) {
        neighbor_list(s, box, out);  // (it sizes out itself)
        last_method_ = PairSearch::NeighborList;
        return;
    }
    displacement_provided_ = false;
    out.clear();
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
    // Rebuild once a particle may have moved half the skin relative to a
    // common shift D (then no pair can have closed the skin unseen: their gap
    // closed by |d_i - d_j| <= |d_i - D| + |d_j - D|). D is the drift of the
    // particles as a whole over the last list, carried on (a bed settling or
    // carried by its fluid keeps its list), or zero (list_drift).
    bool rebuild = !list_valid_ || built_at_.size() != n;
    // Sheared images move by themselves: a pair across the sheared edge closes
    // by the images' drift since the build plus both particles' displacements,
    // so the particles get half of what the drift has left of the skin.
    const double drift = std::abs(minimum_image(shear_offset_ - built_offset_, box.width));
    rebuild = rebuild || drift >= skin_;
    ++steps_since_build_;
    const bool provided = displacement_provided_ && shear_offset_ == 0.0 && !box.periodic_x() && !box.periodic_y();
    displacement_provided_ = false;
    if (!rebuild) {
        const double limit2 = 0.25 * (skin_ - drift) * (skin_ - drift);
        double max2 = provided_max2_;
        if (!provided) {
            const Vec2 shift = drift_per_step_ * double(steps_since_build_);
            std::vector<double> worker_max(std::max(1, threads_), 0.0);
            with_images(box, shear_offset_, [&](auto images) {
                parallel_ranges(n, threads_, [&](std::size_t begin, std::size_t end, int w) {
                    double worker_max2 = 0.0;
                    for (std::size_t i = begin; i < end; ++i)
                        worker_max2 = std::max(worker_max2, (separation_through<images.value>(
                                                                 built_at_[i], s.position[i], box, shear_offset_) -
                                                             shift)
                                                                .squaredNorm());
                    worker_max[w] = worker_max2;
                });
            });
            max2 = *std::max_element(worker_max.begin(), worker_max.end());
        }
        if (max2 > limit2) rebuild = true;
    }
    if (rebuild) {
        if (list_valid_ && built_at_.size() == n) list_drift(s, box);
        const RadiusRange radii = radius_range(s.radius);
        skin_ = displacement_per_step_ < 0.0 ? kSkinPerRadius * radii.min
                                             : choose_skin(n, radii.min, 2.0 * radii.mean, displacement_per_step_);
        const bool sheared = shear_offset_ != 0.0;
        std::vector<PairContact> found;
        if (!sheared && list_candidates(s, box, skin_, radii.max)) {
            // in (i, j) order already
        } else {
            candidates_.clear();
            if (!(sheared && grid(s, box, skin_, found))) {
                found.clear();
                const auto m = static_cast<std::int32_t>(n);
                PairContact c;
                for (std::int32_t i = 0; i < m; ++i)
                    for (std::int32_t j = i + 1; j < m; ++j)
                        if (test_pair(s, box, shear_offset_, i, j, c, skin_)) found.push_back(c);
            }
            std::sort(found.begin(), found.end(), by_pair);
            candidates_.reserve(found.size());
            for (const PairContact& c : found) candidates_.push_back({c.i, c.j});
        }
        built_at_.resize(n);
        parallel_ranges(n, threads_, [&](std::size_t begin, std::size_t end, int) {
            std::copy(s.position.begin() + std::ptrdiff_t(begin), s.position.begin() + std::ptrdiff_t(end),
                      built_at_.begin() + std::ptrdiff_t(begin));
        });
        built_offset_ = shear_offset_;
        list_valid_ = true;
        steps_since_build_ = 0;
        ++list_builds_;
    }
    // the candidates are in (i, j) order, and so are the workers' ranges of
    // them; in parallel from kParallelMinPairTests where the step's particle
    // loops have woken the workers anyway (a lone region costs more than that)
    per_worker_.resize(std::max(1, threads_));
    with_images(box, shear_offset_, [&](auto images) {
        parallel_ranges(
            candidates_.size(), threads_,
            [&](std::size_t begin, std::size_t end, int w) {
                auto& found = per_worker_[w];
                found.clear();
                PairContact c;
                for (std::size_t k = begin; k < end; ++k)
                    if (test_pair<images.value>(s, box, shear_offset_, candidates_[k].i, candidates_[k].j, c))
                        found.push_back(c);
            },
            n >= kParallelMin ? kParallelMinPairTests : kParallelMin);
    });
    per_worker_.copy_into(out, threads_);
}

void PairFinder::list_drift(const State& s, const BoxParams& box) {
    // The displacements d over the list now ending: their midrange (min and
    // max do not depend on the threads' ranges) is the drift D, kept where it
    // leaves the fastest particle clearly less to move than no shift (the box
    // around the d's says so); the rate the skin is chosen from is the
    // particles' largest |d - D| a step.
    const std::size_t n = s.size();
    const int workers = std::max(1, threads_);
    struct Range {
        Vec2 lo = Vec2::Constant(HUGE_VAL), hi = Vec2::Constant(-HUGE_VAL);
        double max2 = 0.0;  // of |d - shift|^2
    };
    auto measure = [&](const Vec2& shift) {
        std::vector<Range> worker(workers);
        with_images(box, shear_offset_, [&](auto images) {
            parallel_ranges(n, threads_, [&](std::size_t begin, std::size_t end, int w) {
                Range r;
                for (std::size_t i = begin; i < end; ++i) {
                    const Vec2 d = separation_through<images.value>(built_at_[i], s.position[i], box, shear_offset_);
                    r.lo = r.lo.cwiseMin(d);
                    r.hi = r.hi.cwiseMax(d);
                    r.max2 = std::max(r.max2, (d - shift).squaredNorm());
                }
                worker[w] = r;
            });
        });
        for (int w = 1; w < workers; ++w) {
            worker[0].lo = worker[0].lo.cwiseMin(worker[w].lo);
            worker[0].hi = worker[0].hi.cwiseMax(worker[w].hi);
            worker[0].max2 = std::max(worker[0].max2, worker[w].max2);
        }
        return worker[0];
    };
    const double steps = double(std::max<std::int64_t>(steps_since_build_, 1));
    const Range from_zero = measure(Vec2::Zero());
    drift_per_step_ = Vec2::Zero();
    displacement_per_step_ = std::sqrt(from_zero.max2) / steps;
    if (!(from_zero.lo.x() <= from_zero.hi.x())) return;
    const Vec2 mid = 0.5 * (from_zero.lo + from_zero.hi);
    if (!((0.5 * (from_zero.hi - from_zero.lo)).norm() < 0.75 * std::sqrt(from_zero.max2))) return;
    drift_per_step_ = mid / steps;
    displacement_per_step_ = std::sqrt(measure(mid).max2) / steps;
}

double PairFinder::choose_skin(std::size_t n, double r_min, double d, double displacement_per_step) const {
    // Work per particle and step, in units of one pair test: the candidates
    // c(skin), tested every step, plus a rebuild (about 6 c tests on the grid
    // and a fixed ~20 for sorting and copying) every (skin/2)/displacement
    // steps. c grows as (d + skin)^2, d the mean diameter, from the count of
    // the last list (which knows how densely the particles are packed where
    // they are: a bed in a mostly empty silo is dense).
    const double c_now = std::max(0.5, double(candidates_.size()) / double(n));
    static const double kSkins[] = {0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0};
    double best = kSkinPerRadius * r_min, best_cost = HUGE_VAL;
    for (double k : kSkins) {
        const double skin = k * r_min;
        const double grow = (d + skin) / (d + skin_);
        const double c = c_now * grow * grow;
        const double interval = std::max(1.0, 0.5 * skin / std::max(displacement_per_step, 1e-300));
        const double cost = c + (20.0 + 6.0 * c) / interval;
        if (cost < best_cost) {
            best_cost = cost;
            best = skin;
        }
    }
    return best;
}

bool PairFinder::sort_into_cells(const State& s, const BoxParams& box, double margin, double r_max) {
    const auto n = static_cast<std::int32_t>(s.size());
    // no pair interacts farther apart than 2 r_max + margin
    const GridDimensions dims = grid_dimensions(box.width, box.height, 2.0 * r_max + margin, s.size());
    const long ncx = dims.nx, ncy = dims.ny;
    // a periodic axis needs 3 cells, else a neighbour cell repeats (4 along x
    // under sheared images: the shifted row is met in 4 cells)
    if ((box.periodic_x() && ncx < (shear_offset_ != 0.0 ? 4 : 3)) || (box.periodic_y() && ncy < 3)) return false;
    grid_nx_ = ncx;
    grid_ny_ = ncy;
    const double inv_cw = ncx / box.width, inv_ch = ncy / box.height;
    const long cells = ncx * ncy;
    cell_of_.resize(n);
    // (each worker reads the positions of its own range, which its drift wrote)
    parallel_ranges(std::size_t(n), threads_, [&](std::size_t begin, std::size_t end, int) {
        for (std::size_t i = begin; i < end; ++i) {
            const long cx = cell_index(s.position[i].x() * inv_cw, ncx);
            const long cy = cell_index(s.position[i].y() * inv_ch, ncy);
            cell_of_[i] = static_cast<std::int32_t>(cy * ncx + cx);
        }
    });
    cell_start_.assign(cells + 1, 0);
    for (std::int32_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (long c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(n);
    std::vector<std::int32_t>& fill = scratch_cells_;
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::int32_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = i;
    return true;
}

bool PairFinder::list_candidates(const State& s, const BoxParams& box, double margin, double r_max) {
    if (s.size() == 0) return true;
    if (!sort_into_cells(s, box, margin, r_max)) return false;
    const long ncx = grid_nx_, ncy = grid_ny_;
    const bool periodic_x = box.periodic_x(), periodic_y = box.periodic_y();
    worker_candidates_.resize(std::max(1, threads_));
    with_images(box, 0.0, [&](auto images) {
        parallel_ranges(s.size(), threads_, [&](std::size_t begin, std::size_t end, int w) {
            auto& found = worker_candidates_[w];
            found.clear();
            // found[0, count) are the candidates; the particles of a run are
            // written past them and kept (count moved on) if they qualify, with
            // no branch on the outcome: a branch on a few particles' distances
            // is as good as random, and the rebuild's cost was mostly those.
            std::size_t count = 0;
            for (std::size_t ii = begin; ii < end; ++ii) {
                const auto i = static_cast<std::int32_t>(ii);
                const long cy = cell_of_[i] / ncx, cx = cell_of_[i] - cy * ncx;
                const std::size_t first = count;
                const Vec2 xi = s.position[i];
                const double ri = s.radius[i];
                auto scan = [&](long row, long from, long to) {  // the particles of cells from..to of a row
                    const std::int32_t b0 = cell_start_[row + from], e = cell_start_[row + to + 1];
                    if (found.size() < count + std::size_t(e - b0)) found.resize(2 * (count + std::size_t(e - b0)) + 64);
                    Candidate* out = found.data();
                    for (std::int32_t b = b0; b < e; ++b) {
                        const std::int32_t j = sorted_[b];
                        const bool within =
                            reach_of<images.value>(xi, ri, s.position[j], s.radius[j], margin, box, 0.0).within;
                        out[count] = {i, j};
                        count += std::size_t((j > i) & within);
                    }
                };
                // Each neighbouring row's three cells are one run of the
                // sorted particles (one loop, not three whose few particles
                // make their ends unpredictable); a periodic column wrapped
                // round the edge is a run of its own. Rows and columns are
                // wrapped by a compare, not a remainder (a division is
                // dozens of cycles).
                const long from = std::max(cx - 1, 0L), to = std::min(cx + 1, ncx - 1);
                for (long dy = -1; dy <= 1; ++dy) {
                    long ny = cy + dy;
                    if (periodic_y) ny = ny < 0 ? ny + ncy : (ny >= ncy ? ny - ncy : ny);
                    else if (ny < 0 || ny >= ncy) continue;
                    const long row = ny * ncx;
                    scan(row, from, to);
                    if (periodic_x && cx == 0) scan(row, ncx - 1, ncx - 1);
                    if (periodic_x && cx == ncx - 1) scan(row, 0, 0);
                }
                // this particle's partners in j order (the cells gave them in cell order)
                insertion_sort_within(found.data() + first, found.data() + count,
                                      [](const Candidate& a, const Candidate& b) { return a.j < b.j; });
            }
            found.resize(count);
        });
    });
    worker_candidates_.copy_into(candidates_, threads_);
    return true;
}

void PairFinder::brute_force(const State& s, const BoxParams& box, std::vector<PairContact>& out) {
    const auto n = static_cast<std::int32_t>(s.size());
    PairContact c;
    for (std::int32_t i = 0; i < n; ++i)
        for (std::int32_t j = i + 1; j < n; ++j)
            if (test_pair(s, box, shear_offset_, i, j, c)) out.push_back(c);
}

bool PairFinder::grid(const State& s, const BoxParams& box, double margin, std::vector<PairContact>& out) {
    if (s.size() == 0) return true;
    if (!sort_into_cells(s, box, margin, radius_range(s.radius).max)) return false;
    const bool periodic_x = box.periodic_x(), periodic_y = box.periodic_y();
    const long ncx = grid_nx_, ncy = grid_ny_;
    const bool sheared = shear_offset_ != 0.0;
    const double inv_cw = ncx / box.width;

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
