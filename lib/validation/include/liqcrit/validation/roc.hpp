// Equal-alarm-rate comparison (docs/validation.md "ROC"): each scored criterion's threshold
// swept as a fraction of sigma_n. At level L a record alarms when its peak series is finite and
// sigma_n - peak <= (1 - L) sigma_n (L = 1 - tolerance is the liquefied indicator); the episodes
// of that indicator are scored as usual (scores.hpp), giving recall against base rate. Then:
//   - the plane's recall at the surface's base rate (the surface at its operating point, the
//     validate tolerance), interpolated linearly on the plane's curve;
//   - the difference surface - plane at that matched base rate, with a 95% block-bootstrap
//     interval (the same blocks resampled for both curves);
//   - the partial area under each curve from base rate 0 to maxBaseRate.
// Every curve is anchored at (0, 0) (an alarm that never fires). A base rate beyond a curve's
// largest gives NaN (the grid does not reach it), and so does a partial area whose curve stops
// short of maxBaseRate.
#pragma once

#include <string>
#include <vector>

#include "liqcrit/rng.hpp"
#include "liqcrit/validation/events.hpp"
#include "liqcrit/validation/run_series.hpp"
#include "liqcrit/validation/statistics.hpp"

namespace liqcrit::validation {

struct ValidationOptions;

struct RocOptions {
  double levelLow = 0.80, levelHigh = 1.00, levelStep = 0.005;  // of sigma_n
  double maxBaseRate = 0.1;                                     // of the partial area
};
std::vector<double> rocLevels(const RocOptions& o);  // levelLow, levelLow + step, ..., levelHigh

// Recall at base rate b on the curve (b_i, r_i) (any order) anchored at (0, 0): linear between
// the neighbouring points (the largest recall among points at b itself); NaN above the largest
// base rate or for a non-finite b.
double recallAtBaseRate(const std::vector<double>& baseRate, const std::vector<double>& recall,
                        double b);
// The area under the same curve from base rate 0 to `upTo` (trapezoids); NaN when the curve's
// largest base rate is below `upTo`.
double partialArea(const std::vector<double>& baseRate, const std::vector<double>& recall,
                   double upTo);

struct RocCurve {
  std::string name;
  std::vector<double> recall, baseRate;  // per level
  double partialArea = kNaN;
};

struct RocResult {
  std::vector<double> levels;
  std::vector<RocCurve> curves;                         // per scored criterion
  double surfaceRecall = kNaN, surfaceBaseRate = kNaN;  // at the validate tolerance
  double planeRecallAtSurfaceBaseRate = kNaN;
  Band difference;  // surface recall - the plane's at the same base rate
  bool computed() const { return !levels.empty(); }
};

// Over every run (events per run as eventsOf gives them), blocks of options.block,
// options.boot replicates drawn from `rng`.
RocResult rocOf(const std::vector<RunSeries>& runs,
                const std::vector<std::vector<Interval>>& events, const ValidationOptions& options,
                const RocOptions& roc, Rng& rng);

}  // namespace liqcrit::validation
