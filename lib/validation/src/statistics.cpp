#include "liqcrit/validation/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace liqcrit::validation {

namespace {
void dropNonFinite(std::vector<double>& v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
}
}  // namespace

double quantileOf(std::vector<double> v, double q) {
  dropNonFinite(v);
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Band bandOf(double value, const std::vector<double>& replicates) {
  return Band{value, quantileOf(replicates, 0.025), quantileOf(replicates, 0.975)};
}

Quartiles quartilesOf(std::vector<double> v) {
  dropNonFinite(v);
  Quartiles q;
  q.n = static_cast<double>(v.size());
  if (!v.empty())
    q.q25 = quantileOf(v, 0.25), q.median = quantileOf(v, 0.5), q.q75 = quantileOf(v, 0.75);
  return q;
}

}  // namespace liqcrit::validation
