// Scoring one criterion's episodes against a run's events (docs/validation.md):
//   explained   an event whose onset t has an episode overlapping [t - window, t]; its lead
//               time is t - the start of the latest such episode; explained with a lead when
//               that episode starts at least one record before the onset
//   true alarm  an episode with an event onset in [start, end + window]
//   covered     records within [start, end + window) of some episode (the base rate's numerator)
// recall = explained / events, precision = true alarms / episodes, false alarms per second,
// base rate = covered time / time, lift = recall / base rate.
#pragma once

#include <cstddef>
#include <vector>

#include "liqcrit/validation/events.hpp"
#include "liqcrit/validation/statistics.hpp"

namespace liqcrit::validation {

// Counts of one (run, block) unit; the bootstrap sums resampled units.
struct Counts {
  double events = 0, explained = 0, episodes = 0, trueEpisodes = 0, seconds = 0, covered = 0;
  double explainedWithLead = 0;
  void add(const Counts& o) {
    events += o.events, explained += o.explained, episodes += o.episodes;
    explainedWithLead += o.explainedWithLead;
    trueEpisodes += o.trueEpisodes, seconds += o.seconds, covered += o.covered;
  }
};

struct Scores {
  double recall = kNaN, precision = kNaN, falseAlarmsPerSecond = kNaN, baseRate = kNaN, lift = kNaN;
  double recallWithLead = kNaN;  // events explained with a lead of at least one record / events
};
Scores scoresOf(const Counts& c);

// The number of records of dt seconds in `seconds` (rounded; 0 when the ratio is not positive,
// capped far above any run's length); blockRecordsOf is at least one record.
std::size_t recordsOf(double seconds, double dt);
std::size_t blockRecordsOf(double block, double dt);

// Scores the indicator `on` (one value per record, records dt seconds apart) against `events`,
// in blocks of `blockRecords` records: events count in the block of their onset, episodes in
// the block of their start. Optional outputs per event: explained, and the lead time (s; NaN
// when not explained).
std::vector<Counts> scoreRun(double dt, const std::vector<Interval>& events,
                             const std::vector<char>& on, std::size_t windowRecords,
                             std::size_t blockRecords, std::vector<char>* explainedOut = nullptr,
                             std::vector<double>* leadOut = nullptr);

}  // namespace liqcrit::validation
