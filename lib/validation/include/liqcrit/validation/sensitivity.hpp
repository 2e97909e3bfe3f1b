// validate --sensitivity: the headline scores (events, recall, base rate and lift of the plane
// and the surface) with one option changed at a time around the given ones: the window (0.5,
// 1, 2, 5 ms), the mu_a threshold (0.005, 0.01, 0.02, 0.05), the tolerance (0, 0.02, 0.04, 0.1;
// the liquefied series recomputed from the peaks) and the declustering (0, 2, 5, 10 ms).
// Point values only (no intervals, no nulls).
#pragma once

#include <string>
#include <vector>

#include "liqcrit/validation/run_series.hpp"
#include "liqcrit/validation/statistics.hpp"

namespace liqcrit::validation {

struct ValidationOptions;

struct SensitivityRow {
  std::string parameter;  // "window", "mu_threshold", "tolerance", "decluster"
  double value = 0;       // s, 1, 1, s
  double events = 0;
  struct Headline {
    double recall = kNaN, baseRate = kNaN, lift = kNaN;
  } plane, surface;
};

std::vector<SensitivityRow> sensitivityOf(const std::vector<RunSeries>& runs,
                                          const ValidationOptions& options);

}  // namespace liqcrit::validation
