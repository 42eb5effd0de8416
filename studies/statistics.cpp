#include "studies/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pb::studies {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

Summary summarize(const std::vector<double>& values) {
    Summary s{0, kNaN, kNaN, kNaN, kNaN, kNaN};
    double sum = 0.0;
    for (double v : values) {
        if (!std::isfinite(v)) continue;
        sum += v;
        s.min = s.n == 0 ? v : std::min(s.min, v);
        s.max = s.n == 0 ? v : std::max(s.max, v);
        ++s.n;
    }
    if (s.n == 0) return s;
    s.mean = sum / double(s.n);
    if (s.n < 2) return s;
    double ss = 0.0;
    for (double v : values)
        if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / double(s.n - 1));
    s.se = s.sd / std::sqrt(double(s.n));
    return s;
}

MeanCurve mean_curve(const std::vector<Series>& series, bool hold_last) {
    MeanCurve c;
    std::vector<const Series*> present;
    for (const auto& s : series)
        if (!s.t.empty()) present.push_back(&s);
    if (present.empty()) return c;
    const Series* longest = present.front();
    for (const Series* s : present)
        if (s->t.size() > longest->t.size()) longest = s;
    const std::vector<double>& grid = longest->t;
    const std::size_t need = (present.size() + 1) / 2;
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const double tol = 1e-6 * (1.0 + std::abs(grid[i]));
        std::vector<double> v;
        for (const Series* s : present) {
            if (i < s->t.size() && std::abs(s->t[i] - grid[i]) <= tol) v.push_back(s->y[i]);
            // (a run's last row may fall between grid times: where it stopped)
            else if (hold_last && i + 1 >= s->t.size() && s->t.back() < grid[i]) v.push_back(s->y.back());
        }
        if (v.size() < need) break;
        const Summary st = summarize(v);
        const double sd = v.size() >= 2 ? st.sd : 0.0;
        c.t.push_back(grid[i]);
        c.mean.push_back(st.mean);
        c.lo.push_back(st.mean - sd);
        c.hi.push_back(st.mean + sd);
    }
    return c;
}

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at) {
    if (t.empty() || !(at >= t.front() - 1e-12) || !(at <= t.back() + 1e-12)) return kNaN;
    const auto it = std::lower_bound(t.begin(), t.end(), at);
    if (it == t.begin()) return y.front();
    if (it == t.end()) return y.back();
    const std::size_t k = std::size_t(it - t.begin());
    const double t0 = t[k - 1], t1 = t[k];
    const double w = t1 > t0 ? (at - t0) / (t1 - t0) : 1.0;
    return y[k - 1] + w * (y[k] - y[k - 1]);
}

double richardson(double coarse, double fine, double ratio, double order) {
    return fine + (fine - coarse) / (std::pow(ratio, order) - 1.0);
}

std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < cost.size() && i < error.size(); ++i)
        if (std::isfinite(cost[i]) && std::isfinite(error[i])) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
        return cost[a] != cost[b] ? cost[a] < cost[b] : error[a] < error[b];
    });
    std::vector<std::size_t> front;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i : idx)
        if (error[i] < best) {
            best = error[i];
            front.push_back(i);
        }
    return front;
}

}  // namespace pb::studies
