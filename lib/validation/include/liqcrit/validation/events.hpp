// Events and episodes: maximal runs of consecutive records where an indicator holds.
//   events    records with mu_a < the threshold (a friction drop) once the layer is loaded;
//             the onset is the first;
//             optionally declustered (events closer than a time merged)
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

// The intervals of records with mu < threshold that begin once the layer is loaded (at or after
// loadedFrom(mu), liqcrit/loading.hpp: the first record at half the run's median mu or more).
std::vector<Interval> eventsOf(const std::vector<double>& mu, double threshold);

// Declustering (validate --decluster T, minSeparation = round(T / dt) records): an event whose
// onset is fewer than minSeparation records after the previous event's onset joins that
// event's cluster (chained: each event is compared with the one before it). A cluster becomes
// one event from its first onset to its last end. minSeparation 0 or 1 merges nothing.
std::vector<Interval> declustered(const std::vector<Interval>& events, std::size_t minSeparation);

}  // namespace liqcrit::validation
