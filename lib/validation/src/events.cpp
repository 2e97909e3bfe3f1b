#include "liqcrit/validation/events.hpp"

namespace liqcrit::validation {

std::vector<Interval> intervalsOf(const std::vector<char>& on) {
  std::vector<Interval> out;
  for (std::size_t k = 0; k < on.size();) {
    if (!on[k]) {
      ++k;
      continue;
    }
    Interval iv{k, k};
    while (iv.end < on.size() && on[iv.end]) ++iv.end;
    out.push_back(iv);
    k = iv.end;
  }
  return out;
}

std::vector<Interval> eventsOf(const std::vector<double>& mu, double threshold) {
  std::vector<char> below(mu.size());
  for (std::size_t k = 0; k < below.size(); ++k) below[k] = mu[k] < threshold;
  return intervalsOf(below);
}

std::vector<Interval> declustered(const std::vector<Interval>& events, std::size_t minSeparation) {
  std::vector<Interval> out;
  for (std::size_t k = 0; k < events.size(); ++k) {
    if (k > 0 && !out.empty() && events[k].begin - events[k - 1].begin < minSeparation)
      out.back().end = events[k].end;
    else
      out.push_back(events[k]);
  }
  return out;
}

}  // namespace liqcrit::validation
