// The statistics of the studies, in one place: summaries of a set of values,
// mean curves over runs of different lengths, linear interpolation in a
// sampled series, Richardson extrapolation and the Pareto front.
#pragma once

#include <cstddef>
#include <vector>

namespace pb::studies {

// Over the finite values only; n counts them. mean, min, max are NaN when n = 0;
// sd (sample, n - 1) and se = sd / sqrt(n) are NaN when n < 2.
struct Summary {
    std::size_t n = 0;
    double mean, sd, se, min, max;
};
Summary summarize(const std::vector<double>& values);

// A sampled series y(t), t increasing.
struct Series {
    std::vector<double> t, y;
};

// The mean and sample sd over several series at the times of the longest,
// point by point (a series counts at index i if it has that index at the same
// time), for as long as at least half of the series (rounded up) are still
// there: runs end at different times (stop_at_ubar, t_max). lo/hi = mean -+ sd
// (sd 0 with a single series).
struct MeanCurve {
    std::vector<double> t, mean, lo, hi;
};
// With hold_last, a series that has ended counts at its last value from then
// on, to the end of the longest: runs that stopped at run.stop_at_ubar stay at
// the threshold they stopped at, so the mean does not jump where one stops
// (after the first stop it is an upper bound of the true mean).
MeanCurve mean_curve(const std::vector<Series>& series, bool hold_last = false);

// Linear interpolation in a sampled series; NaN outside it.
double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at);

// Richardson extrapolation to h -> 0 from a coarse and a fine value, for an
// error of order p: fine + (fine - coarse) / (ratio^p - 1), ratio = h_c / h_f.
double richardson(double coarse, double fine, double ratio, double order = 1.0);

// Indices of the Pareto front of (cost, error): sorted by cost, each strictly
// more accurate than everything cheaper. Non-finite entries are skipped.
std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error);

}  // namespace pb::studies
