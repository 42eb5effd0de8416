#include "generator.hpp"

#include "boundary.hpp"

#include "pair_search.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace {

constexpr double kTwoPi = 6.283185307179586;
// Neighbours keep this much gap (relative), so no pair starts touching.
constexpr double kPlacementGap = 1e-6;

struct GridShape {
    long max_cols = 0, max_rows = 0;
    double margin = 0.0;  // centre distance kept from the walls, m
};

GridShape grid_shape(const BoxParams& box, double r) {
    GridShape g;
    const double pitch = 2.0 * r * (1.0 + kPlacementGap);
    // counts are capped (a box 1e308 m wide would overflow a long): no scene
    // has more than 2^31 particles, so 2^31 rows or columns are as good as more
    const double cap = 2147483648.0;
    auto count = [&](double span) { return static_cast<long>(std::min(std::floor(span / pitch), cap)); };
    // a periodic axis fills its whole length; a walled one keeps one diameter
    // from the walls (the report's grid)
    const bool px = box.periodic_x(), py = box.periodic_y();
    if (px && py) {
        g.max_cols = count(box.width);
        g.max_rows = count(box.height);
        return g;
    }
    g.margin = 2.0 * r;
    const double aw = box.width - 2.0 * g.margin;
    const double ah = box.height - 2.0 * g.margin;
    if (!((px || aw >= 0.0) && (py || ah >= 0.0))) return g;
    g.max_cols = px ? count(box.width) : count(aw) + 1;
    g.max_rows = py ? count(box.height) : count(ah) + 1;
    return g;
}

// The range of centres along one axis of the box (length L) for a disk of
// radius r in [lo, hi]: inside, or anywhere when the axis is periodic and
// the region spans it whole. Empty (lo > hi) when the disk does not fit.
struct Span {
    double lo, hi;
};
Span centre_span(double lo, double hi, double L, bool periodic, double r) {
    lo = std::max(lo, 0.0);
    hi = std::min(hi, L);
    if (periodic && lo == 0.0 && hi == L) return {0.0, L};
    return {lo + r, hi - r};
}

}  // namespace

Region whole_box(const BoxParams& box) { return {Vec2(0.0, 0.0), Vec2(box.width, box.height)}; }

// ---- occupancy ----------------------------------------------------------------

Occupancy::Occupancy(const BoxParams& box, double max_radius, std::size_t expected_count)
    : box_(box), max_radius_(max_radius) {
    // cells of at least a diameter, and not many more cells than particles
    // (a huge box must not mean a huge array)
    const GridDimensions dims = grid_dimensions(box.width, box.height, 2.0 * max_radius, expected_count);
    nx_ = dims.nx;
    ny_ = dims.ny;
    head_.assign(static_cast<std::size_t>(nx_ * ny_), -1);
    next_.reserve(expected_count);
    centres_.reserve(expected_count);
    radii_.reserve(expected_count);
}

long Occupancy::cell_of(const Vec2& x) const {
    const long cx = cell_index(x.x() / box_.width * nx_, nx_);
    const long cy = cell_index(x.y() / box_.height * ny_, ny_);
    return cy * nx_ + cx;
}

void Occupancy::add(const Vec2& centre, double radius) {
    const long cell = cell_of(centre);
    next_.push_back(head_[cell]);
    head_[cell] = static_cast<std::int32_t>(centres_.size());
    centres_.push_back(centre);
    radii_.push_back(radius);
    // a larger disk than the cells were made for: queries scan everything
    max_radius_ = std::max(max_radius_, radius);
}

void Occupancy::add_all(const State& state) {
    for (std::size_t i = 0; i < state.size(); ++i) add(state.position[i], state.radius[i]);
}

void Occupancy::avoid_obstacles(const Scene& scene, double t) {
    obstacles_.reset();
    polygons_.clear();
    if (scene.walls.empty()) return;
    auto boundary = std::make_shared<BoundaryModel>(scene, t);
    if (!boundary->has_obstacles()) return;
    // a closed polygon's segments are consecutive elements of one obstacle
    const auto& walls = boundary->walls();
    for (std::size_t k = boundary->first_obstacle(); k < walls.size();) {
        std::size_t end = k;
        while (end < walls.size() && walls[end].obstacle == walls[k].obstacle) ++end;
        if (scene.walls[static_cast<std::size_t>(walls[k].obstacle)].kind == WallShape::Polygon)
            polygons_.emplace_back(k, end - k);
        k = end;
    }
    obstacles_ = std::move(boundary);
}

bool Occupancy::obstacle_overlap(const Vec2& centre, double radius) const {
    if (!obstacles_) return false;
    // the steppers' contact query, at rest (no step behind it): any segment
    // the enlarged disk touches
    bool touches = false;
    obstacles_->for_each_obstacle_contact(centre, centre, radius * (1.0 + kPlacementGap),
                                          [&](std::size_t, const WallGap&) { touches = true; });
    if (touches) return true;
    // inside a closed polygon without touching it: the crossing number of a
    // ray towards +x (the polygons are simple, scene validation)
    const auto& walls = obstacles_->walls();
    for (const auto& [first, count] : polygons_) {
        bool inside = false;
        for (std::size_t k = first; k < first + count; ++k) {
            const Vec2& a = walls[k].a;
            const Vec2& b = walls[k].b;
            if ((a.y() > centre.y()) == (b.y() > centre.y())) continue;
            const double x_cross = a.x() + (centre.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
            if (centre.x() < x_cross) inside = !inside;
        }
        if (inside) return true;
    }
    return false;
}

bool Occupancy::overlaps(const Vec2& centre, double radius) const {
    if (obstacle_overlap(centre, radius)) return true;
    const double W = box_.width, H = box_.height;
    const bool periodic_x = box_.periodic_x(), periodic_y = box_.periodic_y();
    auto touches = [&](std::int32_t j) {
        Vec2 d = centres_[j] - centre;
        d = minimum_image(d, W, H, periodic_x, periodic_y);
        const double sigma = radius + radii_[j];
        return d.squaredNorm() < sigma * sigma * (1.0 + kPlacementGap);
    };
    // the 3 x 3 neighbour cells hold every disk within reach only while no
    // radius exceeds the one the cells were sized for
    const double cell_width = std::min(W / nx_, H / ny_);
    if (radius + max_radius_ > cell_width) {
        for (std::int32_t j = 0; j < static_cast<std::int32_t>(centres_.size()); ++j)
            if (touches(j)) return true;
        return false;
    }
    const long cell = cell_of(centre);
    const long cx = cell % nx_, cy = cell / nx_;
    for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
            long ix = cx + dx, iy = cy + dy;
            if (periodic_x) ix = (ix + nx_) % nx_;
            else if (ix < 0 || ix >= nx_) continue;
            if (periodic_y) iy = (iy + ny_) % ny_;
            else if (iy < 0 || iy >= ny_) continue;
            for (std::int32_t j = head_[iy * nx_ + ix]; j >= 0; j = next_[j])
                if (touches(j)) return true;
        }
    return false;
}

// ---- the generator -----------------------------------------------------------------

ParticleGenerator::ParticleGenerator(const Scene& scene) : ParticleGenerator(scene, scene.particles.seed) {}

ParticleGenerator::ParticleGenerator(const Scene& scene, std::uint64_t seed)
    : ParticleGenerator(scene, Rng(seed)) {}

ParticleGenerator::ParticleGenerator(const Scene& scene, const Rng& rng)
    : ParticleGenerator(scene.box, scene.particles, rng) {}

ParticleGenerator::ParticleGenerator(const BoxParams& box, const ParticleParams& particles, const Rng& rng)
    : box_(box), particles_(particles), rng_(rng) {}

double ParticleGenerator::draw_radius(const ParticleParams& pp) {
    switch (pp.distribution()) {
        case SizeDistribution::Single: return pp.radius;
        case SizeDistribution::Uniform: return rng_.uniform(pp.radius_min, pp.radius_max);
        case SizeDistribution::Discrete: {
            const std::vector<double> n = pp.number_fractions();
            const double u = rng_.uniform();
            double cumulative = 0.0;
            std::size_t last = 0;
            for (std::size_t k = 0; k < n.size(); ++k) {
                if (!(n[k] > 0.0)) continue;
                last = k;
                cumulative += n[k];
                if (u < cumulative) return pp.radii[k];
            }
            return pp.radii[last];  // rounding left u just above the sum
        }
        case SizeDistribution::Lognormal: {
            // validation keeps at least 1e-3 of the distribution inside the truncation
            const double lo = pp.lognormal_min(), hi = pp.lognormal_max();
            for (;;) {
                const double r = pp.radius_median * dmath::exp(pp.radius_sigma * rng_.normal());
                if (lo <= r && r <= hi) return r;
            }
        }
    }
    return pp.radius;
}

std::vector<double> ParticleGenerator::draw_radii(std::size_t n) {
    std::vector<double> out;
    out.reserve(n);
    if (particles_.distribution() != SizeDistribution::Discrete) {
        for (std::size_t i = 0; i < n; ++i) out.push_back(draw_radius());
        return out;
    }
    const std::vector<std::size_t> counts = discrete_counts(n, particles_.number_fractions());
    for (std::size_t k = 0; k < counts.size(); ++k) out.insert(out.end(), counts[k], particles_.radii[k]);
    // Fisher-Yates with the generator's own stream
    for (std::size_t i = out.size(); i > 1; --i) {
        const auto j = std::min(static_cast<std::size_t>(rng_.uniform() * double(i)), i - 1);
        std::swap(out[i - 1], out[j]);
    }
    return out;
}

std::vector<std::size_t> discrete_counts(std::size_t n, const std::vector<double>& fractions) {
    std::vector<std::size_t> counts(fractions.size(), 0);
    std::vector<std::pair<double, std::size_t>> remainders;  // (-remainder, k): largest first, then by k
    std::size_t assigned = 0;
    for (std::size_t k = 0; k < fractions.size(); ++k) {
        const double share = double(n) * std::max(fractions[k], 0.0);
        counts[k] = static_cast<std::size_t>(std::floor(share));
        assigned += counts[k];
        remainders.emplace_back(-(share - std::floor(share)), k);
    }
    std::sort(remainders.begin(), remainders.end());
    // fractions summing to 1 within rounding leave fewer left over than radii;
    // a sum just above 1 may have assigned one too many
    for (std::size_t i = 0; assigned < n && !remainders.empty(); i = (i + 1) % remainders.size()) {
        ++counts[remainders[i].second];
        ++assigned;
    }
    for (std::size_t i = remainders.size(); assigned > n && i-- > 0;) {
        const std::size_t k = remainders[i].second;
        if (counts[k] > 0) {
            --counts[k];
            --assigned;
        }
        if (i == 0 && assigned > n) i = remainders.size();
    }
    return counts;
}

std::optional<Vec2> ParticleGenerator::place_in_region(const Region& region, double radius, Occupancy& occupied,
                                                       long max_tries) {
    const Span sx = centre_span(region.lo.x(), region.hi.x(), box_.width, box_.periodic_x(), radius);
    const Span sy = centre_span(region.lo.y(), region.hi.y(), box_.height, box_.periodic_y(), radius);
    if (!(sx.lo <= sx.hi && sy.lo <= sy.hi)) return std::nullopt;
    for (long attempt = 0; attempt < max_tries; ++attempt) {
        // y is drawn before x: the order in which the first versions' compiler
        // evaluated Vec2(draw, draw), kept so that initial states stay the same
        const double y = rng_.uniform(sy.lo, sy.hi);
        const double x = rng_.uniform(sx.lo, sx.hi);
        const Vec2 centre(x, y);
        if (occupied.overlaps(centre, radius)) continue;
        occupied.add(centre, radius);
        return centre;
    }
    return std::nullopt;
}

ParticleGenerator::Placed ParticleGenerator::place_particles(const Region& region, std::size_t count,
                                                             Occupancy& occupied, long max_tries) {
    Placed out;
    while (out.centres.size() < count) {
        const double r = draw_radius();
        const std::optional<Vec2> centre = place_in_region(region, r, occupied, max_tries);
        if (!centre) break;
        out.centres.push_back(*centre);
        out.radii.push_back(r);
    }
    return out;
}

std::vector<Motion> ParticleGenerator::draw_motions(const std::vector<double>& masses) {
    const auto& pp = particles_;
    const std::size_t n = masses.size();
    std::vector<Motion> out(n);
    if (n == 0) return out;
    if (pp.velocity_distribution == VelocityDistribution::Uniform) {
        // the report's start: speed uniform in [0, max], direction uniform
        for (auto& m : out) {
            const double speed = rng_.uniform(0.0, pp.max_speed);
            const double theta = rng_.uniform(0.0, kTwoPi);
            m.velocity = speed * Vec2(dmath::cos(theta), dmath::sin(theta));
            m.omega = rng_.uniform(-pp.max_omega, pp.max_omega);
        }
        return out;
    }
    // Maxwellian components, zero total momentum, scaled to the asked mean speed
    for (auto& m : out) {
        const double vx = rng_.normal();
        const double vy = rng_.normal();
        m.velocity = Vec2(vx, vy);
        m.omega = rng_.uniform(-pp.max_omega, pp.max_omega);
    }
    if (n >= 2) {
        Vec2 momentum = Vec2::Zero();
        double total_mass = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            momentum += masses[i] * out[i].velocity;
            total_mass += masses[i];
        }
        const Vec2 drift = momentum / total_mass;
        for (auto& m : out) m.velocity -= drift;
    }
    double mean_speed = 0.0;
    for (const auto& m : out) mean_speed += m.velocity.norm();
    mean_speed /= double(n);
    const double scale = mean_speed > 0.0 ? pp.max_speed / mean_speed : 0.0;
    for (auto& m : out) m.velocity *= scale;
    return out;
}

// ---- the grid layout ----------------------------------------------------------------

long grid_capacity(const BoxParams& box, double radius) {
    const GridShape g = grid_shape(box, radius);
    return g.max_cols * g.max_rows;
}

namespace {
// The centre of site k of count along a periodic axis of length L: (k + 1/2)
// L / count, as always; where (k + 1/2) L overflows (a 1e308 m box, found by
// the fuzzer) the fraction is taken first.
double periodic_site(long k, long count, double L) {
    const double scaled = (double(k) + 0.5) * L;
    return std::isfinite(scaled) ? scaled / double(count) : L * ((double(k) + 0.5) / double(count));
}
}  // namespace

std::vector<Vec2> grid_positions(const BoxParams& box, long n, double radius) {
    const GridShape g = grid_shape(box, radius);
    const double W = box.width, H = box.height;
    // clamped as a double first: n W / H can overflow (found by the fuzzer)
    const double ideal_cols = std::ceil(std::sqrt(double(n) * (W / H)));
    long cols = static_cast<long>(std::clamp(ideal_cols, 1.0, double(std::max(1L, g.max_cols))));
    long rows = (n + cols - 1) / cols;
    if (rows > g.max_rows) {
        rows = g.max_rows;
        cols = (n + rows - 1) / rows;
    }
    std::vector<Vec2> out;
    out.reserve(n);
    for (long k = 0; k < n; ++k) {
        const long col = k % cols, row = k / cols;
        double x, y;
        const double aw = W - 2.0 * g.margin, ah = H - 2.0 * g.margin;
        // the fraction first: aw * col overflows in a 1e308 m box (fuzzer)
        if (box.periodic_x()) x = periodic_site(col, cols, W);
        else x = cols > 1 ? g.margin + aw * (col / double(cols - 1)) : 0.5 * W;
        if (box.periodic_y()) y = periodic_site(row, rows, H);
        else y = rows > 1 ? g.margin + ah * (row / double(rows - 1)) : 0.5 * H;
        out.emplace_back(x, y);
    }
    return out;
}

}  // namespace pb
