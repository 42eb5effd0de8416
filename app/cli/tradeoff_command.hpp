// particlebox tradeoff: accuracy against cost over a ladder of integrator
// settings (docs/accuracy.md). The options live in commands.hpp; this header
// exposes the pieces the command is built from, for tests and for reuse.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace pb::tradeoff {

// Mean and standard error (sd / sqrt(n)) of the finite values; n counts them.
struct MeanSe {
    double mean = 0.0;
    double se = 0.0;  // NaN with fewer than two values
    std::size_t n = 0;
};
MeanSe mean_se(const std::vector<double>& values);

// Richardson extrapolation to dt -> 0 from a coarse and a fine value, for an
// error of order p: fine + (fine - coarse) / (ratio^p - 1), ratio = dt_c / dt_f.
double richardson(double coarse, double fine, double ratio, double order = 1.0);

// Indices of the Pareto front of (cost, error): sorted by cost, each strictly
// more accurate than everything cheaper. Non-finite entries are skipped.
std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error);

// The default ladder: 4e-3 s down by factors of 4, `rungs` of them.
std::vector<double> default_dt_ladder(int rungs);

}  // namespace pb::tradeoff
