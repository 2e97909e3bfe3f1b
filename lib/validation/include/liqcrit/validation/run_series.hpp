// What validate reads of a simulator run (docs/validation.md): the series over the record
// dimension `time` (mu_a, kinetic energy, p_mean, p_max, the in-run criteria's peaks), sigma_n,
// and, per frame, the tractions across the frame's best plane and surface.
#pragma once

#include <string>
#include <vector>

#include "liqcrit/coarse_grain.hpp"

namespace liqcrit::validation {

// The criteria validate scores: those the simulator evaluates in-run (criterionList() entries
// with a runSeries), in list order.
const std::vector<std::string>& scoredCriteria();

// Per frame, what crosses the frame's best plane and best surface (over sigma_n; simulate writes
// them with a grid fluid: simulator/src/output/surface_traction.hpp). Optional in a run.
const std::vector<std::string>& tractionNames();

struct RunSeries {
  std::string path;
  std::vector<double> t, mu, ke, pMean, pMax;  // ke: NaN where the file has none
  double sigmaN = 0.0;                         // Pa
  double dt = 0.0;                             // the series interval (s)
  std::vector<std::vector<char>> liquefied;    // per scored criterion, per record
  std::vector<std::vector<double>> peak;       // per scored criterion, per record (Pa; dry: 0)
  bool dry = false;                            // no fluid (no p_mean series): P = 0
  std::vector<double> frameTime;               // s (empty without tractions)
  std::vector<std::vector<double>> tractions;  // per tractionNames() entry, per frame
  // The scale of the in-run criteria (attributes criterion_coarse_grain*; none when absent, as
  // in runs written before them). The map nulls read the frames at the same scale.
  CoarseGrain coarseGrain;
  std::size_t records() const { return t.size(); }
};

// Reads a run file through io::RunReader. A record is liquefied for a criterion when its peak
// series is finite and sigma_n - peak <= tolerance sigma_n. Throws InputError naming the file
// and the variable for anything missing or inconsistent.
RunSeries readRunSeries(const std::string& path, double tolerance);

}  // namespace liqcrit::validation
