// Small statistics shared by the scores: quantiles (linear interpolation, non-finite values
// dropped), a value with its 95% interval, quartiles.
#pragma once

#include <limits>
#include <vector>

namespace liqcrit::validation {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The q-quantile of the finite values of v (NaN when there are none): the value at position
// q (n - 1) of the sorted values, interpolated linearly.
double quantileOf(std::vector<double> v, double q);

// A value and its 95% interval (lo, hi: the 2.5% and 97.5% quantiles of its replicates).
struct Band {
  double value = kNaN, lo = kNaN, hi = kNaN;
};
Band bandOf(double value, const std::vector<double>& replicates);

struct Quartiles {
  double n = 0, q25 = kNaN, median = kNaN, q75 = kNaN;  // n: the finite values
};
Quartiles quartilesOf(std::vector<double> v);

}  // namespace liqcrit::validation
