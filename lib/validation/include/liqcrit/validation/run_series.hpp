// What validate reads of a simulator run (docs/validation.md): the series over the record
// dimension `time` (mu_a, kinetic energy, p_mean, p_max, the in-run criteria's peaks), sigma_n,
// and, per frame, the tractions across the frame's best plane and surface.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/validation/statistics.hpp"

namespace liqcrit::validation {

// The criteria validate scores: those the simulator evaluates in-run (criterionList() entries
// with a runSeries), in list order.
const std::vector<std::string>& scoredCriteria();

// The contact truth (simulator/src/output/contact_surface.hpp): the contact network's weakest
// surface, scored like a criterion whose episodes are the records where its low since the
// previous record, contact_weakest_normal_low, is <= tolerance (over sigma_n). Its name in
// validate's outputs, after scoredCriteria().
const std::string& contactTruthName();

struct RunSeries;
// What validateRuns scores for these runs: scoredCriteria(), then the contact truth when every
// run carries it (a dry run or a run simulated before it has none).
std::vector<std::string> scoredNames(const std::vector<RunSeries>& runs);

// Per frame, what crosses the frame's best plane and best surface (over sigma_n; simulate writes
// them with a grid fluid: simulator/src/output/surface_traction.hpp). Optional in a run.
const std::vector<std::string>& tractionNames();

struct RunSeries {
  std::string path;
  std::vector<double> t, mu, ke, pMean, pMax;  // ke: NaN where the file has none
  // The upper block's x-momentum (kg/s per m of depth; upper_momentum_x) and the bulk inertial
  // number (inertial_number): NaN where the file has none. lx: the layer's length (m).
  std::vector<double> upperMomentum, inertialNumber;
  double lx = kNaN;
  double sigmaN = 0.0;                         // Pa
  double dt = 0.0;                             // the series interval (s)
  // Per scored criterion, per record; then, when the run carries it, the contact truth, with
  // peak = sigma_n (1 - contact_weakest_normal_low): the pressure that would leave the weakest
  // contact surface's load, so that one verdict rule serves both.
  std::vector<std::vector<char>> liquefied;
  std::vector<std::vector<double>> peak;  // Pa; dry: 0
  bool hasContactTruth() const { return peak.size() > scoredCriteria().size(); }
  bool dry = false;                            // no fluid (no p_mean series): P = 0
  std::vector<double> frameTime;               // s (empty without tractions)
  std::vector<std::vector<double>> tractions;  // per tractionNames() entry, per frame
  // The scale of the in-run criteria (attributes criterion_coarse_grain*; none when absent, as
  // in runs written before them). The map nulls read the frames at the same scale.
  CoarseGrain coarseGrain;
  // Where the criteria come from: the in-run series (known every record: criterionInterval =
  // dt), or, for a run without them, the pressure frames (criteriaFromMaps; each frame's verdict
  // held until the next, criterionInterval = the largest frame interval).
  bool criteriaFromMaps = false;
  double criterionInterval = 0.0;  // s
  std::size_t records() const { return t.size(); }
};

// Reads a run file through io::RunReader. A record is liquefied for a criterion when its peak
// series is finite and sigma_n - peak <= tolerance sigma_n. A run with a fluid but none of the
// in-run peak series has its criteria computed from its pore_pressure frames (criteriaFromMaps);
// without frames either, it is refused. Throws InputError naming the file
// and the variable for anything missing or inconsistent.
// `fromMaps`: compute the scored criteria from the pore_pressure frames at this scale even when
// the run carries in-run series (`validate --criteria-from-maps`), so that two scales, or a scale
// other than the run's, are scored on the same frames; `model` needs the simulator's
// discretisation (io::checkModelDiscretisation). The contact truth stays the in-run series.
RunSeries readRunSeries(const std::string& path, double tolerance,
                        const std::optional<CoarseGrain>& fromMaps = std::nullopt);

}  // namespace liqcrit::validation
