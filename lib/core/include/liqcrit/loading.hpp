// Where a sheared layer's friction series starts to count: a friction drop (an event, mu_a below
// a threshold) presupposes a loaded layer. A run starts its shear from rest, so mu_a rises from
// about 0 over the first strain of about 0.01 (a few records at 0.76 m/s, 20 ms at the
// quasi-static scene's 0.038 m/s), and records below the threshold there are the loading, not a
// drop. The layer counts as loaded from the first record where mu_a reaches half its median over
// the run (docs/validation.md "Definitions").
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace liqcrit {

// The first record with mu[k] >= 0.5 * median(mu) (the median over the finite records); 0 when
// no record is finite or the median is not above 0 (a layer that never carries a load: nothing
// to skip).
inline std::size_t loadedFrom(const std::vector<double>& mu) {
  std::vector<double> finite;
  finite.reserve(mu.size());
  for (double m : mu)
    if (std::isfinite(m)) finite.push_back(m);
  if (finite.empty()) return 0;
  const std::size_t h = finite.size() / 2;
  std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(h), finite.end());
  double median = finite[h];
  if (finite.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(finite.begin(),
                                               finite.begin() + static_cast<std::ptrdiff_t>(h)));
  }
  if (!(median > 0.0)) return 0;
  const double level = 0.5 * median;
  for (std::size_t k = 0; k < mu.size(); ++k)
    if (mu[k] >= level) return k;
  return 0;
}

}  // namespace liqcrit
