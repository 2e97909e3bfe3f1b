// The equal-alarm-rate comparison (roc.hpp).
#include "liqcrit/validation/roc.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "liqcrit/validation/scores.hpp"
#include "liqcrit/validation/validation.hpp"

namespace liqcrit::validation {

namespace {

// The curve's points with the (0, 0) anchor, by base rate then recall; non-finite points dropped.
std::vector<std::pair<double, double>> sortedCurve(const std::vector<double>& b,
                                                   const std::vector<double>& r) {
  std::vector<std::pair<double, double>> p = {{0.0, 0.0}};
  for (std::size_t k = 0; k < b.size(); ++k)
    if (std::isfinite(b[k]) && std::isfinite(r[k])) p.emplace_back(b[k], r[k]);
  std::sort(p.begin(), p.end());
  return p;
}

// Per unit (run, block) counts of one indicator over every run, in run order.
template <class On>
std::vector<Counts> unitsOf(const std::vector<RunSeries>& rs,
                            const std::vector<std::vector<Interval>>& events,
                            const ValidationOptions& o, On on) {
  std::vector<Counts> units;
  for (std::size_t r = 0; r < rs.size(); ++r) {
    const std::vector<Counts> b =
        scoreRun(rs[r].dt, events[r], on(rs[r]), recordsOf(o.window, rs[r].dt),
                 blockRecordsOf(o.block, rs[r].dt));
    units.insert(units.end(), b.begin(), b.end());
  }
  return units;
}

Scores sumOf(const std::vector<Counts>& units, const std::vector<std::size_t>* pick) {
  Counts sum;
  const std::size_t n = pick ? pick->size() : units.size();
  for (std::size_t k = 0; k < n; ++k) sum.add(units[pick ? (*pick)[k] : k]);
  return scoresOf(sum);
}

// The matched difference for one set of picks (nullptr: every unit once).
double matchedDifference(const std::vector<std::vector<Counts>>& plane,
                         const std::vector<Counts>& surfaceAtTolerance,
                         const std::vector<std::size_t>* pick) {
  std::vector<double> b, r;
  for (const std::vector<Counts>& level : plane) {
    const Scores s = sumOf(level, pick);
    b.push_back(s.baseRate), r.push_back(s.recall);
  }
  const Scores s = sumOf(surfaceAtTolerance, pick);
  return s.recall - recallAtBaseRate(b, r, s.baseRate);
}

}  // namespace

std::vector<double> rocLevels(const RocOptions& o) {
  const long n = std::lround((o.levelHigh - o.levelLow) / o.levelStep);
  std::vector<double> v;
  for (long k = 0; k <= n; ++k) v.push_back(o.levelLow + static_cast<double>(k) * o.levelStep);
  return v;
}

double recallAtBaseRate(const std::vector<double>& baseRate, const std::vector<double>& recall,
                        double b) {
  if (!std::isfinite(b)) return kNaN;
  const std::vector<std::pair<double, double>> p = sortedCurve(baseRate, recall);
  if (b > p.back().first) return kNaN;
  double best = kNaN;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k].first == b) best = std::isnan(best) ? p[k].second : std::max(best, p[k].second);
    if (p[k].first > b && std::isnan(best)) {  // between p[k - 1] (< b) and p[k]
      const double w = (b - p[k - 1].first) / (p[k].first - p[k - 1].first);
      return p[k - 1].second + w * (p[k].second - p[k - 1].second);
    }
  }
  return best;
}

double partialArea(const std::vector<double>& baseRate, const std::vector<double>& recall,
                   double upTo) {
  const std::vector<std::pair<double, double>> p = sortedCurve(baseRate, recall);
  if (p.back().first < upTo) return kNaN;
  double area = 0;
  for (std::size_t k = 1; k < p.size() && p[k - 1].first < upTo; ++k) {
    const auto [x0, y0] = p[k - 1];
    const auto [x2, y2] = p[k];
    const double x1 = std::min(x2, upTo);
    const double y1 = x1 == x2 ? y2 : y0 + (x1 - x0) / (x2 - x0) * (y2 - y0);
    area += 0.5 * (x1 - x0) * (y0 + y1);
  }
  return area;
}

RocResult rocOf(const std::vector<RunSeries>& rs, const std::vector<std::vector<Interval>>& events,
                const ValidationOptions& o, const RocOptions& roc, Rng& rng) {
  RocResult out;
  out.levels = rocLevels(roc);
  const std::vector<std::string> names = scoredNames(rs);
  std::vector<std::vector<std::vector<Counts>>> units(names.size());  // [criterion][level]
  for (std::size_t c = 0; c < names.size(); ++c) {
    RocCurve curve;
    curve.name = names[c];
    for (double level : out.levels) {
      units[c].push_back(unitsOf(rs, events, o, [&](const RunSeries& r) {
        std::vector<char> on(r.records());
        for (std::size_t k = 0; k < on.size(); ++k)
          on[k] =
              std::isfinite(r.peak[c][k]) && verdict(r.peak[c][k], r.sigmaN, 1.0 - level).liquefied;
        return on;
      }));
      const Scores s = sumOf(units[c].back(), nullptr);
      curve.recall.push_back(s.recall), curve.baseRate.push_back(s.baseRate);
    }
    curve.partialArea = partialArea(curve.baseRate, curve.recall, roc.maxBaseRate);
    out.curves.push_back(std::move(curve));
  }
  const auto at = [&](const char* n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const std::size_t plane = at("planar"), surface = at("surface");
  if (plane == names.size() || surface == names.size()) return out;
  const std::vector<Counts> op =
      unitsOf(rs, events, o, [&](const RunSeries& r) { return r.liquefied[surface]; });
  const Scores s = sumOf(op, nullptr);
  out.surfaceRecall = s.recall, out.surfaceBaseRate = s.baseRate;
  out.planeRecallAtSurfaceBaseRate =
      recallAtBaseRate(out.curves[plane].baseRate, out.curves[plane].recall, s.baseRate);
  std::vector<double> reps;
  std::vector<std::size_t> pick(op.size());
  for (int b = 0; b < o.boot; ++b) {
    for (std::size_t& p : pick) p = rng.below(op.size());
    reps.push_back(matchedDifference(units[plane], op, &pick));
  }
  out.difference = bandOf(matchedDifference(units[plane], op, nullptr), reps);
  if (std::isnan(out.difference.value)) out.difference = Band{};  // no match: no interval
  return out;
}

}  // namespace liqcrit::validation
