// Seeded random fields for tests: the project's own generator (liqcrit/rng.hpp), fixed seeds.
#pragma once

#include <cstdint>
#include <vector>

#include "liqcrit/field.hpp"
#include "liqcrit/rng.hpp"

namespace liqcrit::test {

// Uniform values in [lo, hi); a fraction `missing` of cells set to NaN.
inline std::vector<double> randomValues(std::uint64_t seed, std::size_t n, double lo, double hi,
                                        double missing = 0.0) {
  Rng rng(seed);
  std::vector<double> v(n);
  for (auto& x : v) {
    x = lo + (hi - lo) * rng.uniform();
    if (missing > 0.0 && rng.uniform() < missing) x = kMissing;
  }
  return v;
}

}  // namespace liqcrit::test
