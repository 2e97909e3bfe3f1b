#include "liqcrit/validation/scores.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liqcrit::validation {

Scores scoresOf(const Counts& c) {
  Scores s;
  if (c.events > 0) s.recall = c.explained / c.events;
  if (c.events > 0) s.recallWithLead = c.explainedWithLead / c.events;
  if (c.episodes > 0) s.precision = c.trueEpisodes / c.episodes;
  if (c.seconds > 0) {
    s.falseAlarmsPerSecond = (c.episodes - c.trueEpisodes) / c.seconds;
    s.baseRate = c.covered / c.seconds;
  }
  if (s.baseRate > 0) s.lift = s.recall / s.baseRate;
  return s;
}

std::size_t recordsOf(double seconds, double dt) {
  const double r = seconds / dt;
  if (!(r > 0)) return 0;
  constexpr double kMaxRecords = 1e15;  // no run holds this many records
  return static_cast<std::size_t>(std::llround(std::min(r, kMaxRecords)));
}
std::size_t blockRecordsOf(double block, double dt) {
  return std::max<std::size_t>(1, recordsOf(block, dt));
}

std::vector<Counts> scoreRun(double dt, const std::vector<Interval>& events,
                             const std::vector<char>& on, std::size_t windowRecords,
                             std::size_t blockRecords, std::vector<char>* explainedOut,
                             std::vector<double>* leadOut) {
  const std::size_t n = on.size();
  if (blockRecords == 0) throw std::invalid_argument("scoreRun: blockRecords must be positive");
  for (const Interval& ev : events)
    if (ev.begin >= n)
      throw std::invalid_argument("scoreRun: an event starts after the last record");
  const std::size_t nb = (n + blockRecords - 1) / blockRecords;
  std::vector<Counts> blocks(nb);
  for (std::size_t b = 0; b < nb; ++b)
    blocks[b].seconds =
        static_cast<double>(std::min(n, (b + 1) * blockRecords) - b * blockRecords) * dt;
  const std::vector<Interval> episodes = intervalsOf(on);
  // Covered: records within [start, end + window) of an episode.
  std::vector<char> cover(n, 0);
  for (const Interval& e : episodes)
    for (std::size_t k = e.begin; k < std::min(n, e.end + windowRecords); ++k) cover[k] = 1;
  for (std::size_t k = 0; k < n; ++k)
    if (cover[k]) blocks[k / blockRecords].covered += dt;
  for (const Interval& e : episodes) {
    Counts& b = blocks[e.begin / blockRecords];
    b.episodes += 1;
    const std::size_t last = e.end + windowRecords;
    const bool hit = std::any_of(events.begin(), events.end(), [&](const Interval& ev) {
      return ev.begin >= e.begin && ev.begin < last;
    });
    b.trueEpisodes += hit ? 1 : 0;
  }
  for (std::size_t v = 0; v < events.size(); ++v) {
    const std::size_t onset = events[v].begin;
    Counts& b = blocks[onset / blockRecords];
    b.events += 1;
    // The latest episode that starts at or before the onset and ends within the window before it.
    double lead = kNaN;
    std::size_t leadRecords = 0;
    for (const Interval& e : episodes)
      if (e.begin <= onset && e.end + windowRecords > onset) {
        lead = static_cast<double>(onset - e.begin) * dt;
        leadRecords = onset - e.begin;
      }
    const bool explained = !std::isnan(lead);
    b.explained += explained ? 1 : 0;
    b.explainedWithLead += explained && leadRecords >= 1 ? 1 : 0;
    if (explainedOut) (*explainedOut)[v] = explained;
    if (leadOut) (*leadOut)[v] = lead;
  }
  return blocks;
}

}  // namespace liqcrit::validation
