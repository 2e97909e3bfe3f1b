// Named, relative tolerances shared by the tests. Every comparison of floating-point results
// states which of these it uses and why.
#pragma once

#include <algorithm>
#include <cmath>

namespace liqcrit::test {

// Two exact algorithms summing the same cells in a different order.
inline constexpr double kExactRel = 1e-12;
// A value that went through float32 storage.
inline constexpr double kFloat32Rel = 1e-6;

inline bool relClose(double a, double b, double rel) {
  const double scale = std::max({std::abs(a), std::abs(b), 1e-300});
  return std::abs(a - b) <= rel * scale;
}

}  // namespace liqcrit::test
