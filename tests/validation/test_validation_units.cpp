// The units of liqcrit::validation: intervals and events, quantiles and bands, the scores of one
// run against hand values and against a brute-force implementation of the definitions, the
// bootstrap's determinism, and the run reader (sigma_n_units, dry runs, refusals).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "io_test_util.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/loading.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/validation/events.hpp"
#include "liqcrit/validation/report.hpp"
#include "liqcrit/validation/run_series.hpp"
#include "liqcrit/validation/scores.hpp"
#include "liqcrit/validation/sensitivity.hpp"
#include "liqcrit/validation/statistics.hpp"
#include "liqcrit/validation/validation.hpp"
#include "tolerances.hpp"

namespace liqcrit::validation {
namespace {

TEST(Intervals, MaximalRunsInOrder) {
  const std::vector<Interval> iv = intervalsOf({0, 1, 1, 0, 1, 0, 0, 1});
  ASSERT_EQ(iv.size(), 3u);
  EXPECT_EQ(iv[0].begin, 1u);
  EXPECT_EQ(iv[0].end, 3u);
  EXPECT_EQ(iv[1].begin, 4u);
  EXPECT_EQ(iv[1].end, 5u);
  EXPECT_EQ(iv[2].begin, 7u);
  EXPECT_EQ(iv[2].end, 8u);
  EXPECT_TRUE(intervalsOf({}).empty());
  EXPECT_TRUE(intervalsOf({0, 0}).empty());
}

TEST(Events, BelowTheThresholdOnly) {
  // 0.01 itself is not below 0.01; a negative mu_a is.
  const std::vector<Interval> ev = eventsOf({0.3, 0.005, 0.01, -0.2, -0.1, 0.3}, 0.01);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].begin, 1u);
  EXPECT_EQ(ev[0].end, 2u);
  EXPECT_EQ(ev[1].begin, 3u);
  EXPECT_EQ(ev[1].end, 5u);
}

// A run starts its shear from rest: the records below the threshold before the layer first
// reaches half its median mu_a are its loading, not a drop; a drop after that counts, and so does
// a run that never carries a load.
TEST(Events, TheLoadingFromRestIsNotADrop) {
  const std::vector<double> mu = {0.0, 0.005, 0.02, 0.004, 0.2, 0.3, 0.3, 0.0, 0.3, 0.3, 0.3};
  EXPECT_EQ(loadedFrom(mu), 4u);  // median 0.3: the first record at 0.15 or more
  const std::vector<Interval> ev = eventsOf(mu, 0.01);
  ASSERT_EQ(ev.size(), 1u);  // [0, 2) and [3, 4) are the loading
  EXPECT_EQ(ev[0].begin, 7u);
  EXPECT_EQ(ev[0].end, 8u);
  // Even count: the median is the mean of the two middle values (0.07 and 0.08 here; the lower
  // or the upper middle value alone would give 1 and 2).
  EXPECT_EQ(loadedFrom({0.0, 0.03, 0.11, 0.3}), 2u);
  EXPECT_EQ(loadedFrom({0.0, 0.05, 0.11, 0.3}), 1u);
  // A layer that never carries a load (median <= 0), or no finite record: nothing is skipped.
  EXPECT_EQ(loadedFrom({0.0, -0.01, 0.0}), 0u);
  EXPECT_EQ(eventsOf({0.0, -0.01, 0.0}, 0.01).size(), 1u);
  EXPECT_EQ(loadedFrom({NAN, NAN}), 0u);
  EXPECT_EQ(loadedFrom({NAN, 0.0, 0.3, NAN}), 2u);  // median of {0, 0.3}: 0.15
}

TEST(Statistics, QuantilesInterpolateAndDropNonFinite) {
  EXPECT_DOUBLE_EQ(quantileOf({3, 1, 2, NAN, INFINITY}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantileOf({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantileOf({1, 2, 3, 4}, 0.25), 1.75);
  EXPECT_TRUE(std::isnan(quantileOf({NAN}, 0.5)));
  const Quartiles q = quartilesOf({4, 1, 3, 2, 5, NAN});
  EXPECT_EQ(q.n, 5.0);
  EXPECT_DOUBLE_EQ(q.q25, 2.0);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.q75, 4.0);
  const Band b = bandOf(0.5, {0.0, 1.0});
  EXPECT_DOUBLE_EQ(b.value, 0.5);
  EXPECT_DOUBLE_EQ(b.lo, 0.025);
  EXPECT_DOUBLE_EQ(b.hi, 0.975);
}

// 40 records of 0.1 s, window 3 records. Events at [10, 12) and [30, 31). Episodes at [6, 8)
// (ends 2 records before the first onset: explains it with a lead of 0.4 s) and [20, 22) (no
// onset in [20, 25): a false alarm). Covered: [6, 11) and [20, 25), 10 records = 1 s.
TEST(Scores, HandValues) {
  std::vector<char> on(40, 0);
  on[6] = on[7] = on[20] = on[21] = 1;
  std::vector<double> mu(40, 0.3);
  mu[10] = mu[11] = mu[30] = 0.0;
  const std::vector<Interval> events = eventsOf(mu, 0.01);
  std::vector<char> explained(events.size());
  std::vector<double> lead(events.size());
  const std::vector<Counts> blocks = scoreRun(0.1, events, on, 3, 40, &explained, &lead);
  ASSERT_EQ(blocks.size(), 1u);
  const Counts& c = blocks[0];
  EXPECT_EQ(c.events, 2.0);
  EXPECT_EQ(c.explained, 1.0);
  EXPECT_EQ(c.episodes, 2.0);
  EXPECT_EQ(c.trueEpisodes, 1.0);
  EXPECT_NEAR(c.seconds, 4.0, test::kExactRel * 4.0);
  EXPECT_NEAR(c.covered, 1.0, test::kExactRel);
  EXPECT_EQ(explained[0], 1);
  EXPECT_EQ(explained[1], 0);
  EXPECT_NEAR(lead[0], 0.4, test::kExactRel);
  EXPECT_TRUE(std::isnan(lead[1]));
  const Scores s = scoresOf(c);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_NEAR(s.falseAlarmsPerSecond, 0.25, test::kExactRel);
  EXPECT_NEAR(s.baseRate, 0.25, test::kExactRel);
  EXPECT_NEAR(s.lift, 2.0, test::kExactRel);
  // In blocks of 10 records: the events fall in blocks 1 and 3, the episodes in 0 and 2.
  const std::vector<Counts> b10 = scoreRun(0.1, events, on, 3, 10);
  ASSERT_EQ(b10.size(), 4u);
  EXPECT_EQ(b10[0].episodes, 1.0);
  EXPECT_EQ(b10[1].events, 1.0);
  EXPECT_EQ(b10[1].explained, 1.0);
  EXPECT_EQ(b10[2].episodes, 1.0);
  EXPECT_EQ(b10[3].events, 1.0);
}

// The definitions written again record by record (docs/validation.md), on seeded random runs.
TEST(Scores, RecallWithALeadOfAtLeastOneRecord) {
  // Event at 10: the episode [6, 8) starts 4 records before (lead). Event at 20: the episode
  // [20, 22) starts at the onset itself (explained, lead 0, no lead). Event at 30: unexplained.
  std::vector<char> on(40, 0);
  on[6] = on[7] = on[20] = on[21] = 1;
  std::vector<double> mu(40, 0.3);
  mu[10] = mu[20] = mu[30] = 0.0;
  const std::vector<Interval> events = eventsOf(mu, 0.01);
  std::vector<char> explained(events.size());
  std::vector<double> lead(events.size());
  const std::vector<Counts> b = scoreRun(0.1, events, on, 3, 40, &explained, &lead);
  EXPECT_EQ(b[0].explained, 2.0);
  EXPECT_EQ(b[0].explainedWithLead, 1.0);
  EXPECT_EQ(lead[1], 0.0);
  const Scores s = scoresOf(b[0]);
  EXPECT_DOUBLE_EQ(s.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recallWithLead, 1.0 / 3.0);
}

TEST(Events, DeclusteringMergesCloseOnsetsInChains) {
  // Onsets at 0, 3, 7, 20, 24 with a separation of 5 records: 0-3 and 3-7 chain (each fewer
  // than 5 after the one before), 20-24 merge; 7 -> 20 does not.
  const std::vector<Interval> ev = {{0, 1}, {3, 5}, {7, 8}, {20, 22}, {24, 25}};
  const std::vector<Interval> d = declustered(ev, 5);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].begin, 0u);
  EXPECT_EQ(d[0].end, 8u);
  EXPECT_EQ(d[1].begin, 20u);
  EXPECT_EQ(d[1].end, 25u);
  // Exactly the separation apart: kept apart; 0 and 1 merge nothing.
  EXPECT_EQ(declustered({{0, 1}, {5, 6}}, 5).size(), 2u);
  for (std::size_t sep : {0u, 1u}) {
    const std::vector<Interval> same = declustered(ev, sep);
    ASSERT_EQ(same.size(), ev.size());
    for (std::size_t k = 0; k < ev.size(); ++k) EXPECT_EQ(same[k].begin, ev[k].begin);
  }
  EXPECT_TRUE(declustered({}, 5).empty());
}

TEST(Scores, AgainstBruteForce) {
  Rng rng(7, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 20 + rng.below(200), w = rng.below(8);
    std::vector<char> on(n), drop(n);
    for (std::size_t k = 0; k < n; ++k) on[k] = rng.uniform() < 0.15, drop[k] = rng.uniform() < 0.1;
    std::vector<double> mu(n);
    for (std::size_t k = 0; k < n; ++k) mu[k] = drop[k] ? 0.0 : 0.3;
    const std::vector<Interval> events = eventsOf(mu, 0.01);
    Counts sum;
    for (const Counts& c : scoreRun(1.0, events, on, w, 1 + rng.below(50))) sum.add(c);
    double explained = 0, trueEpisodes = 0, episodes = 0, covered = 0, withLead = 0;
    // An onset is a drop entered from a loaded record (mu = 0.3, above half the median): a run
    // of drops at the start is the loading, unless the run never carries a load at all.
    const bool everLoaded = std::find(drop.begin(), drop.end(), 0) != drop.end();
    auto isOnset = [&](std::size_t k) { return drop[k] && (k == 0 ? !everLoaded : !drop[k - 1]); };
    for (std::size_t k = 0; k < n; ++k) {
      const bool onset = isOnset(k);
      const bool start = on[k] && (k == 0 || !on[k - 1]);
      // An episode overlaps [onset - w, onset] exactly when one of its records lies there.
      if (onset) {
        bool hit = false;
        for (std::size_t j = (k >= w ? k - w : 0); j <= k; ++j) hit = hit || on[j];
        explained += hit;
        // With a lead: the latest such episode starts before the onset, i.e. no episode starts
        // at the onset itself.
        withLead += hit && !start;
      }
      if (start) {
        episodes += 1;
        std::size_t end = k;
        while (end < n && on[end]) ++end;
        bool hit = false;
        for (std::size_t j = k; j < std::min(n, end + w); ++j)
          if (isOnset(j)) hit = true;
        trueEpisodes += hit;
      }
      // Covered: within [start, end + w) of an episode, i.e. an episode record in [k - w, k].
      bool cov = false;
      for (std::size_t j = (k >= w ? k - w : 0); j <= k; ++j) cov = cov || on[j];
      covered += cov;
    }
    ASSERT_EQ(sum.events, static_cast<double>(events.size())) << trial;
    ASSERT_EQ(sum.explained, explained) << trial;
    ASSERT_EQ(sum.explainedWithLead, withLead) << trial;
    ASSERT_EQ(sum.episodes, episodes) << trial;
    ASSERT_EQ(sum.trueEpisodes, trueEpisodes) << trial;
    ASSERT_EQ(sum.covered, covered) << trial;
    ASSERT_EQ(sum.seconds, static_cast<double>(n)) << trial;
  }
}

// The scoring of the hand-made runs below: a 3-record window, 20-record blocks, 20 replicates,
// no null.
ValidationOptions quickOptions() {
  ValidationOptions o;
  o.window = 3e-3;
  o.block = 0.02;
  o.boot = 20;
  o.null = "none";
  return o;
}

// A run file: `n` records of 1e-3 s, mu_a dropping at records 20-21 and 60, the surface peak
// liquefied at 15-18, sigma_n given as a number in `units`.
std::string writeRun(const test::TempDir& dir, const std::string& units, bool fluid,
                     std::size_t n = 100, double step = 1e-3) {
  const std::string path = dir.file("run_" + units + (fluid ? "" : "_dry") + ".nc");
  io::RunWriter w(path, "run");
  w.addDimension("time", 0);
  auto add = [&](const std::string& name) {
    io::VariableSpec v;
    v.name = name;
    v.dims = {"time"};
    w.addVariable(v);
  };
  // The series are in Pa; sigma_n = 2.4 MPa is written in `units`.
  const double sigma = 2.4e6;
  w.setAttribute("sigma_n", units == "MPa" ? sigma * 1e-6 : sigma);
  if (!units.empty()) w.setAttribute("sigma_n_units", units);
  std::vector<std::string> names = {"time", "mu_a"};
  if (fluid)
    for (const char* s :
         {"p_mean", "p_max", "p_mean_peak", "p_max_peak", "planar_best_peak", "surface_best_peak"})
      names.push_back(s);
  for (const std::string& s : names) add(s);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k + 1) * step;
    const double mu = (k == 20 || k == 21 || k == 60) ? 0.0 : 0.3;
    const double surf = (k >= 15 && k < 19) ? sigma : 0.5 * sigma;
    for (const std::string& s : names) {
      double v = 0.5 * sigma;
      if (s == "time") v = t;
      if (s == "mu_a") v = mu;
      if (s == "surface_best_peak") v = surf;
      w.writeRecord(s, k, std::vector<double>{v});
    }
  }
  w.close();
  return path;
}

TEST(RunSeries, SigmaNUnitsAreApplied) {
  test::TempDir dir;
  const RunSeries pa = readRunSeries(writeRun(dir, "Pa", true), 0.04);
  const RunSeries mpa = readRunSeries(writeRun(dir, "MPa", true), 0.04);
  EXPECT_DOUBLE_EQ(pa.sigmaN, 2.4e6);
  EXPECT_DOUBLE_EQ(mpa.sigmaN, 2.4e6);
  EXPECT_EQ(pa.liquefied, mpa.liquefied);
  ASSERT_EQ(pa.liquefied.size(), scoredCriteria().size());
  EXPECT_FALSE(pa.dry);
  EXPECT_NEAR(pa.dt, 1e-3, test::kExactRel * 1e-3);
  // The surface (the last scored criterion) is liquefied at records 15-18 only.
  const std::vector<char>& surf = pa.liquefied.back();
  for (std::size_t k = 0; k < surf.size(); ++k) EXPECT_EQ(surf[k], k >= 15 && k < 19) << k;
  // Without kinetic energy, it is missing (NaN), not zero.
  EXPECT_TRUE(std::isnan(pa.ke[0]));
}

TEST(RunSeries, DryRunHasNoCriterionMet) {
  test::TempDir dir;
  const RunSeries r = readRunSeries(writeRun(dir, "Pa", false), 0.04);
  EXPECT_TRUE(r.dry);
  for (const auto& l : r.liquefied)
    for (char c : l) EXPECT_EQ(c, 0);
}

TEST(RunSeries, RefusesShortRunsAndMissingFiles) {
  test::TempDir dir;
  EXPECT_THROW(readRunSeries(writeRun(dir, "Pa", true, 5), 0.04), InputError);
  // A time that stands still or runs backwards would make dt zero or negative.
  for (const double step : {0.0, -1e-3}) try {
      readRunSeries(writeRun(dir, "Pa", true, 100, step), 0.04);
      FAIL() << step;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("time is not finite and strictly increasing"),
                std::string::npos)
          << e.what();
    }
  try {
    readRunSeries(dir.file("none.nc"), 0.04);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.nc: cannot open"), std::string::npos) << e.what();
  }
}

// A run of another code: 100 records of 1e-3 s (mu_a drops at records 20-21 and 60) and ten
// 4 x 6 pressure frames every 10 ms, but no in-run criterion series. Frame 2 (t = 20-30 ms) has a
// row at sigma_n, every other cell 0.3 sigma_n. `pMean`: with a p_mean series; `maps`: with frames.
// `inRun`: with in-run peak series too, every record at 0 (never liquefied).
std::string writeMapRun(const test::TempDir& dir, bool pMean, bool maps, bool inRun = false) {
  const std::string path = dir.file(std::string("maps_") + (pMean ? "p" : "") + (maps ? "m" : "") +
                                    (inRun ? "i" : "") + ".nc");
  const double sigma = 2.4e6;
  const std::size_t nz = 4, nx = 6, frames = 10;
  io::RunWriter w(path, "run");
  w.addDimension("time", 0);
  w.setAttribute("sigma_n", sigma);
  auto add = [&](const std::string& name, std::vector<std::string> dims) {
    io::VariableSpec v;
    v.name = name;
    v.dims = std::move(dims);
    w.addVariable(v);
  };
  std::vector<std::string> names = {"time", "mu_a"};
  if (pMean) names.push_back("p_mean");
  std::vector<std::string> peaks;
  if (inRun)
    for (const std::string& c : scoredCriteria())
      peaks.push_back(criterionEntry(c).runSeries + "_peak");
  names.insert(names.end(), peaks.begin(), peaks.end());
  for (const std::string& n : names) add(n, {"time"});
  if (maps) {
    w.addDimension("frame", 0);
    w.addDimension("z", nz);
    w.addDimension("x", nx);
    add("z", {"z"});
    add("x", {"x"});
    add("frame_time", {"frame"});
    add("pore_pressure", {"frame", "z", "x"});
    std::vector<double> zs(nz), xs(nx);
    for (std::size_t k = 0; k < nz; ++k) zs[k] = 1e-3 + 2e-3 * static_cast<double>(k);
    for (std::size_t i = 0; i < nx; ++i) xs[i] = 1e-3 + 2e-3 * static_cast<double>(i);
    w.write("z", zs);
    w.write("x", xs);
    for (std::size_t f = 0; f < frames; ++f) {
      std::vector<double> map(nz * nx, 0.3 * sigma);
      if (f == 2)
        for (std::size_t i = 0; i < nx; ++i) map[1 * nx + i] = sigma;
      w.writeRecord("pore_pressure", f, map);
      w.writeRecord("frame_time", f, std::vector<double>{static_cast<double>(f) * 0.01});
    }
  }
  for (std::size_t k = 0; k < 100; ++k) {
    const double t = static_cast<double>(k + 1) * 1e-3;
    w.writeRecord("time", k, std::vector<double>{t});
    w.writeRecord("mu_a", k, std::vector<double>{(k == 20 || k == 21 || k == 60) ? 0.0 : 0.3});
    if (pMean) w.writeRecord("p_mean", k, std::vector<double>{0.3 * sigma});
    for (const std::string& n : peaks) w.writeRecord(n, k, std::vector<double>{0.0});
  }
  w.close();
  return path;
}

// Without in-run series the criteria come from the frames, each frame's verdict held until the
// next: the plane and the surface are liquefied exactly while frame 2 is the latest (records
// 19-28: t = 20-29 ms); the layer mean never. The time resolution (10 ms) is stated; p_max,
// which the file lacks, is missing, not 0.
TEST(RunSeries, CriteriaFromTheMapsOfARunWithoutInRunSeries) {
  test::TempDir dir;
  const RunSeries r = readRunSeries(writeMapRun(dir, false, true), 0.04);
  EXPECT_FALSE(r.dry);
  EXPECT_TRUE(r.criteriaFromMaps);
  EXPECT_NEAR(r.criterionInterval, 0.01, test::kExactRel * 0.01);
  ASSERT_EQ(r.liquefied.size(), scoredCriteria().size());
  for (std::size_t c = 0; c < scoredCriteria().size(); ++c) {
    const std::string& name = scoredCriteria()[c];
    const bool separating = name == "planar" || name == "surface";
    const bool cell = criterionEntry(name).runSeries == "p_max";
    for (std::size_t k = 0; k < r.records(); ++k)
      EXPECT_EQ(r.liquefied[c][k] != 0, (separating || cell) && k >= 19 && k <= 28)
          << name << " record " << k;
  }
  ValidationOptions o = quickOptions();
  const ValidationResult v = validateRuns({r}, o);
  EXPECT_EQ(v.runsCriteriaFromMaps, 1u);
  EXPECT_NEAR(v.criterionInterval, 0.01, test::kExactRel * 0.01);
  EXPECT_TRUE(std::isnan(v.maxAboveShare.value));
  ASSERT_FALSE(v.warnings.empty());
  EXPECT_NE(v.warnings.back().find("from the pressure frames, known every 0.01 s"),
            std::string::npos)
      << v.warnings.back();
  std::ostringstream js;
  writeJson(js, v, o);
  EXPECT_NE(js.str().find("\"runs_criteria_from_maps\": 1"), std::string::npos) << js.str();
  // With the in-run series, the resolution is the record interval.
  const ValidationResult inRun = validateRuns({readRunSeries(writeRun(dir, "Pa", true), 0.04)}, o);
  EXPECT_EQ(inRun.runsCriteriaFromMaps, 0u);
  EXPECT_NEAR(inRun.criterionInterval, 1e-3, test::kExactRel * 1e-3);
}

// --criteria-from-maps: a run whose in-run series never liquefy has its criteria recomputed from
// its frames, which do (records 19-28, as without in-run series); at a 4 mm tent in z (1-2-1 on
// the 2 mm rows) the one row at sigma_n reads 0.65 sigma_n and nothing liquefies, and the scale
// is the one stated. `model` is refused on a map without the simulator's discretisation.
TEST(RunSeries, CriteriaFromMapsReplaceTheInRunSeriesAtTheScaleAsked) {
  test::TempDir dir;
  const std::string path = writeMapRun(dir, true, true, true);
  auto liquefiedRecords = [](const RunSeries& r) {
    std::size_t n = 0;
    for (const std::vector<char>& l : r.liquefied)
      for (char v : l) n += v != 0;
    return n;
  };
  const RunSeries inRun = readRunSeries(path, 0.04);
  EXPECT_FALSE(inRun.criteriaFromMaps);
  EXPECT_EQ(liquefiedRecords(inRun), 0u);
  const RunSeries cell = readRunSeries(path, 0.04, CoarseGrain::none());
  EXPECT_TRUE(cell.criteriaFromMaps);
  EXPECT_TRUE(cell.coarseGrain.isNone());
  const RunSeries noSeries = readRunSeries(writeMapRun(dir, true, true, false), 0.04);
  ASSERT_EQ(cell.liquefied.size(), noSeries.liquefied.size());
  for (std::size_t c = 0; c < cell.liquefied.size(); ++c)
    EXPECT_EQ(cell.liquefied[c], noSeries.liquefied[c]) << scoredCriteria()[c];
  EXPECT_GT(liquefiedRecords(cell), 0u);
  const RunSeries tent = readRunSeries(path, 0.04, CoarseGrain::tent(4e-3));
  EXPECT_TRUE(tent.criteriaFromMaps);
  EXPECT_EQ(tent.coarseGrain.kind, CoarseGrain::Kind::kLength);
  EXPECT_EQ(liquefiedRecords(tent), 0u);
  for (std::size_t c = 0; c < tent.peak.size(); ++c)
    EXPECT_LE(tent.peak[c][20], 0.66 * 2.4e6) << scoredCriteria()[c];
  ValidationOptions o = quickOptions();
  o.criteriaFromMaps = CoarseGrain::tent(4e-3);
  const ValidationResult v = validateRuns({tent}, o);
  EXPECT_EQ(v.runsCriteriaFromMaps, 1u);
  ASSERT_FALSE(v.warnings.empty());
  EXPECT_NE(v.warnings.back().find("--criteria-from-maps 0.004"), std::string::npos)
      << v.warnings.back();
  try {
    readRunSeries(path, 0.04, CoarseGrain::model());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--criteria-from-maps model"), std::string::npos)
        << e.what();
  }
}

// A run with a fluid (p_mean) but neither in-run criteria nor frames is refused in one line.
TEST(RunSeries, RefusesARunWithNeitherCriterionSeriesNorMaps) {
  test::TempDir dir;
  try {
    readRunSeries(writeMapRun(dir, true, false), 0.04);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no in-run criterion series"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("no pore_pressure frames"), std::string::npos);
  }
}

// One run, scored: the surface explains the first drop (episode 15-18, window 3 records);
// nothing explains the second; the same seed gives the same intervals.
TEST(Validation, ScoresARunAndIsDeterministic) {
  test::TempDir dir;
  const std::vector<RunSeries> runs = {readRunSeries(writeRun(dir, "Pa", true), 0.04)};
  ValidationOptions o;
  o.window = 3e-3;
  o.block = 0.02;
  o.boot = 200;
  o.nullDraws = 50;
  const ValidationResult a = validateRuns(runs, o), b = validateRuns(runs, o);
  ASSERT_EQ(a.events.size(), 2u);
  const CriterionResult& surface = a.criteria.back();
  EXPECT_EQ(surface.name, "surface");
  EXPECT_DOUBLE_EQ(surface.recall.value, 0.5);
  EXPECT_DOUBLE_EQ(surface.precision.value, 1.0);
  EXPECT_NEAR(surface.medianLead, 5e-3, test::kExactRel);
  EXPECT_EQ(a.events[0].explained.back(), 1);
  EXPECT_EQ(a.events[1].explained.back(), 0);
  EXPECT_EQ(surface.recall.lo, b.criteria.back().recall.lo);
  EXPECT_EQ(surface.nullRecall.value, b.criteria.back().nullRecall.value);
  EXPECT_LE(surface.recall.lo, surface.recall.value);
  EXPECT_GE(surface.recall.hi, surface.recall.value);
}

TEST(ValidationOptions, EveryProblemInOneLine) {
  ValidationOptions o;
  o.muThreshold = 2;
  o.boot = 1;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--mu-threshold: must be in (0, 1); --boot: expected 10 to 1000000");
  }
  o = ValidationOptions{};
  o.null = "time-shift,rows";
  EXPECT_THROW(o.validate(), InputError);
  o.null = "shuffle-rows,time-shift";
  EXPECT_NO_THROW(o.validate());
  EXPECT_TRUE(o.timeShift());
  EXPECT_TRUE(o.shuffleRows());
  EXPECT_FALSE(o.phase());
  o.null = "phase";
  EXPECT_NO_THROW(o.validate());
  EXPECT_TRUE(o.phase());
  EXPECT_FALSE(o.shuffleRows());
  EXPECT_FALSE(o.iaaft());
  o.null = "iaaft,phase";
  EXPECT_TRUE(o.iaaft() && o.phase());
  o.phaseDraws = 0;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--phase-draws: expected 1 to 10000");
  }
}

// A quantity the runs lack is missing, never 0: without kinetic energy no event is known to be
// inertial or not (the count and each flag missing), and the outputs say so.
TEST(Validation, MissingKineticEnergyIsMissingNotZero) {
  test::TempDir dir;
  RunSeries r = readRunSeries(writeRun(dir, "Pa", true), 0.04);  // no kinetic_energy
  ASSERT_TRUE(std::isnan(r.ke[0]));
  ValidationOptions o = quickOptions();
  const ValidationResult v = validateRuns({r}, o);
  ASSERT_EQ(v.events.size(), 2u);
  EXPECT_EQ(v.eventsWithKe, 0u);
  EXPECT_EQ(v.inertialEvents, 0u);
  for (const EventInfo& e : v.events) EXPECT_FALSE(e.inertialKnown());
  std::ostringstream js;
  writeJson(js, v, o);
  EXPECT_NE(js.str().find("\"inertial_events\": null"), std::string::npos) << js.str();
  EXPECT_NE(js.str().find("\"inertial\": null"), std::string::npos);
  for (const Column& c : eventColumns(v)) {
    if (c.name != "event_inertial") continue;
    for (double x : c.values) EXPECT_TRUE(std::isnan(x));
  }
  // With kinetic energy (a burst before the second drop), the count is a number again.
  r.ke.assign(r.records(), 1.0);
  r.ke[59] = 50.0;
  const ValidationResult w = validateRuns({r}, o);
  EXPECT_EQ(w.eventsWithKe, 2u);
  EXPECT_EQ(w.inertialEvents, 1u);
  std::ostringstream js2;
  writeJson(js2, w, o);
  EXPECT_NE(js2.str().find("\"inertial_events\": 1"), std::string::npos) << js2.str();
}

// The upper block's momentum: flat through the first drop (record 20), ramping over records
// 58-63 through the second (60), at a rate of 0.5 sigma_n L. The first event is quasi-static and
// explained by the surface, the second inertial and unexplained: the recall splits 1 | 0.
TEST(Validation, InertiaFromTheUpperBlocksMomentum) {
  test::TempDir dir;
  RunSeries r = readRunSeries(writeRun(dir, "Pa", true), 0.04);
  r.lx = 0.024;
  const double step = 0.5 * r.sigmaN * r.lx * 1e-3;  // per record of 1 ms
  r.upperMomentum.assign(r.records(), 0.0);
  for (std::size_t k = 58; k < r.records(); ++k)
    r.upperMomentum[k] = static_cast<double>(std::min<std::size_t>(k, 63) - 57) * step;
  ValidationOptions o = quickOptions();
  const ValidationResult v = validateRuns({r}, o);
  ASSERT_EQ(v.events.size(), 2u);
  EXPECT_NEAR(v.events[0].blockInertia, 0.0, test::kExactRel);
  EXPECT_NEAR(v.events[1].blockInertia, 0.5, test::kExactRel * 0.5);
  EXPECT_FALSE(v.events[0].inertial);
  EXPECT_TRUE(v.events[1].inertial);
  EXPECT_EQ(v.inertialEvents, 1u);
  EXPECT_EQ(v.eventsWithMomentum, 2u);
  const CriterionResult& s = v.criteria.back();
  ASSERT_EQ(s.name, "surface");
  EXPECT_DOUBLE_EQ(s.recallQuasiStatic, 1.0);
  EXPECT_DOUBLE_EQ(s.recallInertial, 0.0);
  // Over every record the block is at rest but for the 9 records around the ramp.
  EXPECT_EQ(v.blockInertiaAllRecords.n, static_cast<double>(r.records()));
  EXPECT_DOUBLE_EQ(v.blockInertiaAllRecords.median, 0.0);
  // A threshold above the ramp's rate calls both quasi-static.
  o.inertiaThreshold = 0.6;
  EXPECT_EQ(validateRuns({r}, o).inertialEvents, 0u);
  std::ostringstream js;
  writeJson(js, v, o);
  EXPECT_NE(js.str().find("\"recall_inertial\": 0"), std::string::npos) << js.str();
}

// --sensitivity: 16 rows, one option changed at a time; a row equals the plain scoring at that
// option (the tolerance row: the run re-read at that tolerance, the reader's own path).
TEST(Validation, SensitivityRowsEqualTheScoringAtThatOption) {
  test::TempDir dir;
  const std::string path = writeRun(dir, "Pa", true);
  ValidationOptions o = quickOptions();
  o.sensitivity = true;
  const ValidationResult v = validateRuns({readRunSeries(path, 0.04)}, o);
  ASSERT_EQ(v.sensitivity.size(), 16u);
  for (const SensitivityRow& row : v.sensitivity) {
    ValidationOptions p = o;
    p.sensitivity = false;
    double tolerance = o.tolerance;
    if (row.parameter == "window") p.window = row.value;
    if (row.parameter == "mu_threshold") p.muThreshold = row.value;
    if (row.parameter == "tolerance") tolerance = p.tolerance = row.value;
    if (row.parameter == "decluster") p.decluster = row.value;
    const ValidationResult w = validateRuns({readRunSeries(path, tolerance)}, p);
    EXPECT_EQ(row.events, static_cast<double>(w.events.size())) << row.parameter << row.value;
    const CriterionResult& s = w.criteria.back();
    ASSERT_EQ(s.name, "surface");
    EXPECT_EQ(std::isnan(row.surface.recall), std::isnan(s.recall.value));
    if (!std::isnan(s.recall.value)) {
      EXPECT_DOUBLE_EQ(row.surface.recall, s.recall.value);
    }
    EXPECT_DOUBLE_EQ(row.surface.baseRate, s.baseRate) << row.parameter << row.value;
  }
  // The surface episode (records 15-18) ends two records before the first drop (20): a window of
  // 0.5 ms (rounded to one 1 ms record) misses it, 5 ms catches it; the drop at 60 stays
  // unexplained.
  EXPECT_DOUBLE_EQ(v.sensitivity[0].surface.recall, 0.0);
  EXPECT_DOUBLE_EQ(v.sensitivity[3].surface.recall, 0.5);
}

}  // namespace
}  // namespace liqcrit::validation
