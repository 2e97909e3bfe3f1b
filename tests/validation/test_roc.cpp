// The equal-alarm-rate comparison (roc.hpp): the curve helpers against hand values, a hand-made
// run whose curves are worked out by hand, and the curves of random runs against a direct
// implementation of the definitions (docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "liqcrit/rng.hpp"
#include "liqcrit/validation/events.hpp"
#include "liqcrit/validation/roc.hpp"
#include "liqcrit/validation/validation.hpp"

namespace liqcrit::validation {
namespace {

TEST(Roc, LevelsCoverTheGrid) {
  const std::vector<double> l = rocLevels(RocOptions{});
  ASSERT_EQ(l.size(), 41u);
  EXPECT_DOUBLE_EQ(l.front(), 0.80);
  EXPECT_NEAR(l.back(), 1.00, 1e-12);
}

TEST(Roc, RecallAtBaseRateInterpolatesFromTheAnchor) {
  const std::vector<double> b = {0.4, 0.1, 0.2, 0.2}, r = {1.0, 0.5, 0.6, 0.7};
  EXPECT_DOUBLE_EQ(recallAtBaseRate(b, r, 0.05), 0.25);  // between (0, 0) and (0.1, 0.5)
  EXPECT_DOUBLE_EQ(recallAtBaseRate(b, r, 0.2), 0.7);    // the largest recall at 0.2
  EXPECT_DOUBLE_EQ(recallAtBaseRate(b, r, 0.3), 0.85);   // between (0.2, 0.7) and (0.4, 1)
  EXPECT_DOUBLE_EQ(recallAtBaseRate(b, r, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(recallAtBaseRate(b, r, 0.5)));  // beyond the curve
  EXPECT_TRUE(std::isnan(recallAtBaseRate(b, r, NAN)));
}

TEST(Roc, PartialAreaByTrapezoids) {
  const std::vector<double> b = {0.1, 0.3}, r = {0.5, 1.0};
  // (0, 0) - (0.1, 0.5): 0.025; (0.1, 0.5) - (0.2, 0.75): 0.0625.
  EXPECT_NEAR(partialArea(b, r, 0.2), 0.0875, 1e-15);
  EXPECT_NEAR(partialArea(b, r, 0.3), 0.025 + 0.15, 1e-15);
  EXPECT_TRUE(std::isnan(partialArea(b, r, 0.31)));
}

// 100 records of 1 ms, sigma_n = 1, window 2 records, blocks of 50. Events at 20 and 60. Plane
// peaks 0.9025 at 18 (explains 20), 0.8525 at 59 (explains 60), 0.9525 at 80 (false alarm);
// surface 0.9725 at 19 and 58 (both explained at tolerance 0.04). Elsewhere 0.5.
RunSeries handRun() {
  RunSeries r;
  const std::size_t n = 100;
  r.path = "hand";
  r.dt = 1e-3;
  r.sigmaN = 1.0;
  for (std::size_t k = 0; k < n; ++k) r.t.push_back(double(k + 1) * 1e-3);
  r.mu.assign(n, 0.3);
  r.mu[20] = r.mu[60] = 0.0;
  r.ke.assign(n, 1.0);
  for (const std::string& c : scoredCriteria()) {
    std::vector<double> p(n, 0.5);
    if (c == "planar") p[18] = 0.9025, p[59] = 0.8525, p[80] = 0.9525;
    if (c == "surface") p[19] = 0.9725, p[58] = 0.9725;
    std::vector<char> l(n);
    for (std::size_t k = 0; k < n; ++k) l[k] = 1 - p[k] <= 0.04;
    r.peak.push_back(p);
    r.liquefied.push_back(l);
  }
  return r;
}

ValidationOptions handOptions() {
  ValidationOptions o;
  o.window = 2e-3;
  o.block = 0.05;
  o.boot = 200;
  return o;
}

TEST(Roc, HandMadeRun) {
  const std::vector<RunSeries> runs = {handRun()};
  const std::vector<std::vector<Interval>> events = {eventsOf(runs[0].mu, 0.01)};
  RocOptions ro;
  ro.maxBaseRate = 0.09;
  Rng rng(1);
  const RocResult roc = rocOf(runs, events, handOptions(), ro, rng);
  const RocCurve* plane = nullptr;
  for (const RocCurve& c : roc.curves)
    if (c.name == "planar") plane = &c;
  ASSERT_NE(plane, nullptr);
  for (std::size_t k = 0; k < roc.levels.size(); ++k) {
    const double l = roc.levels[k];
    const double b = l < 0.8525 ? 0.09 : l < 0.9025 ? 0.06 : l < 0.9525 ? 0.03 : 0.0;
    const double r = l < 0.8525 ? 1.0 : l < 0.9025 ? 0.5 : 0.0;
    EXPECT_NEAR(plane->baseRate[k], b, 1e-12) << l;
    EXPECT_DOUBLE_EQ(plane->recall[k], r) << l;
  }
  EXPECT_NEAR(plane->partialArea, 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(roc.surfaceRecall, 1.0);
  EXPECT_NEAR(roc.surfaceBaseRate, 0.06, 1e-12);
  EXPECT_DOUBLE_EQ(roc.planeRecallAtSurfaceBaseRate, 0.5);
  EXPECT_DOUBLE_EQ(roc.difference.value, 0.5);
  EXPECT_LE(roc.difference.lo, roc.difference.value);
  EXPECT_GE(roc.difference.hi, roc.difference.value);
  // The surface's curve stops at base rate 0.06: no partial area to 0.09.
  EXPECT_TRUE(std::isnan(roc.curves.back().partialArea));
}

// The definitions again, directly, record by record: at level L a record alarms when sigma_n -
// peak <= (1 - L) sigma_n; an event is explained when an alarm record lies in [onset - window,
// onset] (an episode with begin <= onset < end + window); a record is covered when an alarm
// record lies within the window before it or at it.
void directCurve(const std::vector<RunSeries>& runs, std::size_t c, double level,
                 std::size_t window, double& recall, double& baseRate) {
  double events = 0, explained = 0, covered = 0, records = 0;
  for (const RunSeries& r : runs) {
    const std::size_t n = r.records();
    std::vector<char> on(n), cover(n, 0);
    for (std::size_t k = 0; k < n; ++k) on[k] = r.sigmaN - r.peak[c][k] <= (1 - level) * r.sigmaN;
    for (std::size_t k = 0; k < n; ++k)
      if (on[k])
        for (std::size_t j = k; j < std::min(n, k + 1 + window); ++j) cover[j] = 1;
    for (std::size_t k = 0; k < n; ++k) covered += cover[k], records += 1;
    for (std::size_t k = 0; k < n; ++k) {
      if (!(r.mu[k] < 0.01) || (k > 0 && r.mu[k - 1] < 0.01)) continue;  // onsets only
      events += 1;
      // An episode with begin <= k and end + window > k: an alarm record in [k - window, k].
      bool hit = false;
      for (std::size_t j = k >= window ? k - window : 0; j <= k; ++j) hit = hit || on[j];
      explained += hit;
    }
  }
  recall = events > 0 ? explained / events : NAN;
  baseRate = covered / records;
}

TEST(Roc, CurvesOfRandomRunsMatchTheDefinitions) {
  Rng rng(42, 5);
  std::vector<RunSeries> runs;
  for (int run = 0; run < 3; ++run) {
    RunSeries r = handRun();
    for (std::size_t k = 0; k < r.records(); ++k) r.mu[k] = rng.uniform() < 0.05 ? 0.0 : 0.3;
    for (std::size_t c = 0; c < r.peak.size(); ++c) {
      double x = 0.85;
      for (double& p : r.peak[c]) p = x = std::clamp(x + 0.03 * rng.normal(), 0.7, 1.05);
    }
    runs.push_back(r);
  }
  std::vector<std::vector<Interval>> events;
  for (const RunSeries& r : runs) events.push_back(eventsOf(r.mu, 0.01));
  Rng boot(1);
  const RocResult roc = rocOf(runs, events, handOptions(), RocOptions{}, boot);
  for (std::size_t c = 0; c < roc.curves.size(); ++c)
    for (std::size_t k = 0; k < roc.levels.size(); ++k) {
      double recall = 0, base = 0;
      directCurve(runs, c, roc.levels[k], 2, recall, base);
      EXPECT_DOUBLE_EQ(roc.curves[c].recall[k], recall) << c << " " << roc.levels[k];
      EXPECT_NEAR(roc.curves[c].baseRate[k], base, 1e-12) << c << " " << roc.levels[k];
    }
}

// Two runs: the surface explains both events of the first (hand run) and neither of the
// second (its surface peaks moved away from the events). Recall 0.5; resampling whole runs gives
// 0 ([B, B]) to 1 ([A, A]), while blocks within runs are not resampled across them.
TEST(RunBootstrap, ResamplesWholeRuns) {
  RunSeries a = handRun(), b = handRun();
  b.path = "moved";
  const std::size_t surface = b.liquefied.size() - 1;
  b.liquefied[surface].assign(b.records(), 0);
  b.liquefied[surface][40] = 1;
  ValidationOptions o = handOptions();
  o.null = "none";
  o.boot = 1000;
  o.runBootstrap = true;
  const ValidationResult r = validateRuns({a, b}, o);
  const CriterionResult& s = r.criteria.back();
  EXPECT_DOUBLE_EQ(s.recall.value, 0.5);
  EXPECT_DOUBLE_EQ(s.runRecall.value, 0.5);
  EXPECT_DOUBLE_EQ(s.runRecall.lo, 0.0);
  EXPECT_DOUBLE_EQ(s.runRecall.hi, 1.0);
  // The block bootstrap is unchanged by the option (its own stream).
  o.runBootstrap = false;
  const ValidationResult plain = validateRuns({a, b}, o);
  EXPECT_EQ(plain.criteria.back().recall.lo, s.recall.lo);
  EXPECT_EQ(plain.criteria.back().recall.hi, s.recall.hi);
  EXPECT_TRUE(std::isnan(plain.criteria.back().runRecall.value));
}

}  // namespace
}  // namespace liqcrit::validation
