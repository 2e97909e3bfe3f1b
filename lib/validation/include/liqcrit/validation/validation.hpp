// Validation of the in-run criteria against the friction drops of simulator runs
// (docs/validation.md): events, per-criterion scores with block-bootstrap intervals, the
// time-shift and row-shuffle nulls, the layer's statements and the tractions at the events.
// `liqcrit validate` is this function plus its outputs (report.hpp, figure.hpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/surrogates/surrogates.hpp"
#include "liqcrit/validation/roc.hpp"
#include "liqcrit/validation/run_series.hpp"
#include "liqcrit/validation/sensitivity.hpp"
#include "liqcrit/validation/statistics.hpp"

namespace liqcrit::validation {

struct ValidationOptions {
  double muThreshold = 0.01;  // an event: mu_a below this
  double window = 1e-3;       // s: an episode explains an event it overlaps within this window
  double block = 0.05;        // s: bootstrap block (and the time-shift null's smallest shift)
  double tolerance = kDefaultTolerance;  // liquefied: sigma_n - best <= tolerance sigma_n
  double inertialRatio = 10.0;  // runs without upper_momentum_x: inertial when KE > this x median
  // An event is inertial when |blockInertia| (EventInfo) reaches this: the upper block's
  // momentum rate around the onset, over sigma_n L (docs/validation.md "Inertia").
  double inertiaThreshold = 0.1;
  int boot = 1000;                  // bootstrap replicates
  int nullDraws = 200;              // draws of the time-shift null
  int shuffleDraws = 20;            // row-shuffled maps per frame
  int phaseDraws = 19;              // phase surrogates per frame (p = rank / 20 reaches 0.05)
  std::string null = "time-shift";  // comma list: time-shift, shuffle-rows, phase, none
  std::uint64_t seed = 1;           // of the bootstrap and the nulls
  double decluster = 0;       // s: merge events whose onsets are closer (events.hpp declustered)
  bool leads = false;         // the lead-time outputs (recall with a lead, quartiles, per event)
  bool roc = false;           // the equal-alarm-rate comparison (roc.hpp)
  bool runBootstrap = false;  // intervals from resampling whole runs too (cluster bootstrap)
  bool sensitivity = false;   // the headline scores at other options (sensitivity.hpp)
  RocOptions rocOptions;
  // --criteria-from-maps: every run's criteria computed from its pressure frames at this scale
  // (readRunSeries' fromMaps), in place of its in-run series; unset: the in-run series.
  std::optional<CoarseGrain> criteriaFromMaps;

  // Throws one InputError naming the option(s) when a value is out of range.
  void validate() const;
  bool timeShift() const;    // `null` lists time-shift
  bool shuffleRows() const;  // `null` lists shuffle-rows
  bool phase() const;        // `null` lists phase
  bool iaaft() const;        // `null` lists iaaft
};

struct EventInfo {
  std::size_t run = 0;
  double onset = 0, duration = 0, keRatio = kNaN;
  // (P(t_on + w) - P(t_on - w)) / (2 w) / (sigma_n L): the upper block's momentum rate across
  // the onset (w: the window) over the load, the term the quasi-static balance drops (NaN without
  // upper_momentum_x); and the bulk inertial number at the onset record (NaN without it).
  double blockInertia = kNaN, inertialNumber = kNaN;
  // |blockInertia| >= inertiaThreshold where known, else keRatio > inertialRatio; meaningful
  // only when inertialKnown().
  bool inertial = false;
  // False without either series (or with a zero KE median): the outputs say missing.
  bool inertialKnown() const { return std::isfinite(blockInertia) || std::isfinite(keRatio); }
  std::vector<char> explained;  // per scored criterion
  std::vector<double> lead;     // per scored criterion (NaN: not explained)
  // At the last frame at or before the onset (not the prepared packing, frame 0): its time and
  // the tractionNames() values (NaN: none).
  double tractionTime = kNaN;
  std::vector<double> tractions;
};

struct CriterionResult {
  std::string name;
  double episodes = 0;
  Band recall, precision, falseAlarms, lift;
  double baseRate = kNaN, medianLead = kNaN;
  Band recallWithLead;  // explained with a lead of at least one record / events
  Quartiles lead;       // of the explained events' lead times (s)
  // options.runBootstrap: the same scores' intervals from resampling whole runs (value: the
  // point estimate, as for the block bootstrap).
  Band runRecall, runPrecision, runLift;
  Band nullRecall, nullLift;  // value: the null's mean; lo, hi: its 2.5 and 97.5 percentiles
  double skill = kNaN;        // recall - null mean recall
  // Recall over the inertial and over the quasi-static events (inertialKnown ones; NaN: none).
  double recallInertial = kNaN, recallQuasiStatic = kNaN;
};

// A map null (shuffle-rows, phase) over every pressure frame but the first (the prepared
// packing): the means over frames of the best surface's excess over the best plane (/ sigma_n)
// and of the liquefied shares, for the real and the surrogate maps. The phase null also gives
// each frame a rank p-value (surrogates.hpp ExcessTest): the share of frames with p <= 0.05
// (1/20 expected without structure) and the mean p (NaN for shuffle-rows).
struct SurrogateNullResult {
  double frames = 0;
  int shufflesPerFrame = 0;  // surrogates per frame
  double realExcess = 0, nullExcess = 0, realLiquefied = 0, nullLiquefied = 0, planeLiquefied = 0;
  double shareP05 = kNaN, meanP = kNaN;
  double collapsed = 0;  // iaaft: surrogates that were a circular shift of their map (counted)
};
using RowShuffleResult = SurrogateNullResult;

struct ValidationResult {
  std::vector<std::string> runs;
  std::size_t dryRuns = 0;  // runs without a fluid (P = 0: the dry control)
  // What the reader of the scores should know, one line each (few events, runs shorter than
  // the bootstrap block); the command prints them on stderr.
  std::vector<std::string> warnings;
  // The scale the scored in-run criteria read the maps at (RunSeries::coarseGrain), one for
  // every run with a fluid (validateRuns refuses a mix).
  CoarseGrain coarseGrain;
  // The time resolution of the scored criteria: the largest RunSeries::criterionInterval over
  // the runs with a fluid (s; 0 without one), and how many of them had their criteria computed
  // from their maps (no in-run series).
  double criterionInterval = 0;
  std::size_t runsCriteriaFromMaps = 0;
  bool leads = false;                   // options.leads: the outputs carry the lead times
  bool runBootstrap = false;            // options.runBootstrap: and the run-bootstrap bands
  double seconds = 0;                   // of shear, over all runs
  Band eventsPerSecond, maxAboveShare;  // the share of time with max P >= sigma_n
  double largestMeanOverSigmaN = kNaN, shareMeanAbove = kNaN;
  std::vector<CriterionResult> criteria;  // per scoredCriteria()
  std::vector<EventInfo> events;
  std::size_t inertialEvents = 0;
  std::size_t eventsWithKe = 0;        // events whose inertia is known (inertialKnown)
  std::size_t eventsWithMomentum = 0;  // of which by the block's momentum (blockInertia)
  // |blockInertia| at the events and at every record (the same rate around each record).
  Quartiles blockInertiaAtEvents, blockInertiaAllRecords;
  Quartiles inertialNumberAtEvents, inertialNumberAllRecords;
  RowShuffleResult rowShuffle;              // frames = 0: not computed
  SurrogateNullResult phaseNull;            // frames = 0: not computed
  SurrogateNullResult iaaftNull;            // frames = 0: not computed
  RocResult roc;                            // levels empty: not computed
  std::vector<SensitivityRow> sensitivity;  // empty: not computed
  // Per tractionNames() entry: quartiles at the events and over every frame (frame 0 excluded).
  std::vector<Quartiles> tractionAtEvents, tractionAllFrames;
  bool haveTractions() const { return !tractionAllFrames.empty() && tractionAllFrames[0].n > 0; }
};

// The runs with a fluid and the runs without (the controls), each in the given order, with
// their positions in `runs`. validate scores the two groups apart, so that every score has one
// denominator.
struct RunGroups {
  std::vector<RunSeries> fluid, dry;
  std::vector<std::size_t> fluidIndex, dryIndex;
};
RunGroups splitControls(std::vector<RunSeries> runs);

// Scores `runs` (read with readRunSeries at options.tolerance). Deterministic for a seed.
ValidationResult validateRuns(const std::vector<RunSeries>& runs, const ValidationOptions& options);

// The row-shuffle null over the pore_pressure frames of `runs` (dry runs have none).
RowShuffleResult rowShuffleNull(const std::vector<RunSeries>& runs,
                                const ValidationOptions& options);
// The phase null (multivariate phase surrogates, options.phaseDraws a frame) over the same frames.
SurrogateNullResult phaseNull(const std::vector<RunSeries>& runs, const ValidationOptions& options);
// The same with another surrogate method (phase or iaaft; docs/validation.md).
SurrogateNullResult surrogateNull(const std::vector<RunSeries>& runs,
                                  const ValidationOptions& options, surrogates::Method method);

}  // namespace liqcrit::validation
