// Events and episodes: maximal runs of consecutive records where an indicator holds.
//   events    records with mu_a < the threshold (a friction drop); the onset is the first
//   episodes  records where a criterion is liquefied
#pragma once

#include <cstddef>
#include <vector>

namespace liqcrit::validation {

struct Interval {
  std::size_t begin = 0, end = 0;  // records [begin, end)
};

// The maximal intervals where `on` is non-zero, in order.
std::vector<Interval> intervalsOf(const std::vector<char>& on);

// The intervals of records with mu < threshold.
std::vector<Interval> eventsOf(const std::vector<double>& mu, double threshold);

}  // namespace liqcrit::validation
