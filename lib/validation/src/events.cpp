#include "liqcrit/validation/events.hpp"

#include "liqcrit/loading.hpp"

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
  std::vector<Interval> all = intervalsOf(below);
  // Intervals that begin before the layer is first loaded are its loading from rest.
  const std::size_t loaded = loadedFrom(mu);
  std::vector<Interval> out;
  for (const Interval& e : all)
    if (e.begin >= loaded) out.push_back(e);
  return out;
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
