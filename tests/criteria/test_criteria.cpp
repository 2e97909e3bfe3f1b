// The criteria layer (liqcrit/criterion.hpp, liqcrit/criteria_core.hpp, liqcrit/criteria.hpp):
// the verdict at its boundary; the percolation level against the breadth-first search and a
// brute-force oracle; every record against the algorithm behind it on seeded random maps; the
// decision mode against the exact mode; the hierarchy of the criteria; the selection of criteria;
// and the record layout (one field per FieldSpec, with the sizes its shape implies).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "liqcrit/criteria.hpp"
#include "liqcrit/criteria_core.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/percolation.hpp"
#include "liqcrit/planar.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surface.hpp"
#include "liqcrit/surface3d.hpp"
#include "random.hpp"
#include "tolerances.hpp"

namespace liqcrit {
namespace {

using test::kExactRel;
using test::relClose;

constexpr double kInf = std::numeric_limits<double>::infinity();

// --- helpers ----------------------------------------------------------------------------------

struct Map {
  Grid grid;
  std::vector<double> values;
  std::string label;
  FieldView view() const { return FieldView{&grid, values.data()}; }
};

struct MapSpec {
  std::size_t nzMax = 9, nyMax = 0, nxMax = 11;  // nyMax = 0: a 2D map
  double missing = 0.0;                          // fraction of NaN cells
  bool integerValues = false;                    // few levels: many exact ties
  double lo = 0.0, hi = 1.0;                     // value range, Pa
};

// A seeded random map of 1..nzMax x 1..nyMax x 1..nxMax cells, random periodicity.
Map randomMap(std::uint64_t seed, const MapSpec& s) {
  Rng rng(seed, 17);
  Map m;
  const std::size_t nz = 1 + rng.below(s.nzMax), nx = 1 + rng.below(s.nxMax);
  const bool px = rng.below(2) == 0;
  if (s.nyMax == 0) {
    m.grid = Grid::uniform2D(nz, nx, 0.5, 1.0, px);
  } else {
    const std::size_t ny = 1 + rng.below(s.nyMax);
    m.grid = Grid::uniform3D(nz, ny, nx, 0.5, 2.0, 1.0, px, rng.below(2) == 0);
  }
  m.values = test::randomValues(seed * 7919 + 3, m.grid.cells(), 0.0, 1.0, s.missing);
  for (double& v : m.values) {
    if (isMissing(v)) continue;
    if (s.integerValues) v = std::floor(v * 4.0) / 4.0;
    v = s.lo + (s.hi - s.lo) * v;
  }
  m.label = "seed " + std::to_string(seed) + " nz " + std::to_string(m.grid.nz()) +
            (m.grid.rank() == 3 ? " ny " + std::to_string(m.grid.ny()) : std::string()) + " nx " +
            std::to_string(m.grid.nx()) + (m.grid.x.periodic ? " px" : " wx") +
            (m.grid.rank() == 3 ? (m.grid.y.periodic ? " py" : " wy") : std::string()) +
            (s.missing > 0.0 ? " masked" : "");
  return m;
}

// NaN-aware exact equality of two vectors.
bool sameValues(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t q = 0; q < a.size(); ++q) {
    if (isMissing(a[q]) != isMissing(b[q])) return false;
    if (!isMissing(a[q]) && a[q] != b[q]) return false;
  }
  return true;
}

bool sameOrBothMissing(double a, double b) {
  return (isMissing(a) && isMissing(b)) || a == b;
}

const CriterionRecord& recordOf(const std::vector<CriterionRecord>& records,
                                const std::string& name) {
  for (const CriterionRecord& r : records)
    if (r.name == name) return r;
  throw std::runtime_error("no record named " + name);
}

const Criterion& criterionOf(const std::vector<std::unique_ptr<Criterion>>& criteria,
                             const std::string& name) {
  for (const auto& c : criteria)
    if (c->name() == name) return *c;
  throw std::runtime_error("no criterion named " + name);
}

// The values of field `name` of record `r` of criterion `c`; fails the test when absent.
const std::vector<double>& fieldOf(const Criterion& c, const CriterionRecord& r,
                                   const std::string& name) {
  const std::vector<double>* v = r.field(c.fields(), name);
  if (v == nullptr) throw std::runtime_error(c.name() + " has no field " + name);
  return *v;
}

double scalarOf(const Criterion& c, const CriterionRecord& r, const std::string& name) {
  const std::vector<double>& v = fieldOf(c, r, name);
  if (v.size() != 1) throw std::runtime_error(c.name() + "." + name + " is not a scalar");
  return v[0];
}

// A sigma_n whose liquefaction level at `tolerance` is exactly `level` (a few ulps of search);
// NaN when none is found.
double sigmaForLevel(double level, double tolerance) {
  double s = level / (1.0 - tolerance);
  for (int step = 0; step < 8; ++step) {
    const double l = liquefactionLevel(s, tolerance);
    if (l == level) return s;
    s = std::nextafter(s, l < level ? kInf : -kInf);
  }
  return kMissing;
}

// Options for the surface criteria: slope 0..3, every mask policy, sometimes a periodicity
// override.
CriteriaOptions randomOptions(Rng& rng) {
  CriteriaOptions o;
  o.surface.slope = static_cast<int>(rng.below(4));
  if (rng.below(3) == 0) o.surface.slopeY = static_cast<int>(rng.below(3));
  o.surface.mask = static_cast<MaskPolicy>(rng.below(3));
  o.surface.fillValue = 0.3;
  if (rng.below(4) == 0) o.surface.periodic = rng.below(2) == 0;
  return o;
}

std::vector<std::string> namesOf(const std::vector<CriterionEntry>& list,
                                 bool (*keep)(const CriterionEntry&)) {
  std::vector<std::string> out;
  for (const auto& e : list)
    if (keep(e)) out.push_back(e.name);
  return out;
}

// --- 1. the verdict ---------------------------------------------------------------------------

TEST(Verdict, ZeroToleranceIsBestAtLeastSigmaN) {
  for (const double sigma : {1.0, 3.0, 1e5, 12345.678, 0.1}) {
    const Verdict at = verdict(sigma, sigma, 0.0);
    EXPECT_TRUE(at.liquefied) << sigma;
    EXPECT_EQ(at.margin, 0.0) << sigma;
    EXPECT_EQ(at.effectiveStress, 0.0) << sigma;
    EXPECT_FALSE(verdict(std::nextafter(sigma, -kInf), sigma, 0.0).liquefied) << sigma;
    EXPECT_TRUE(verdict(std::nextafter(sigma, kInf), sigma, 0.0).liquefied) << sigma;
    EXPECT_TRUE(verdict(2.0 * sigma, sigma, 0.0).liquefied) << sigma;
    EXPECT_FALSE(verdict(0.5 * sigma, sigma, 0.0).liquefied) << sigma;
    EXPECT_FALSE(verdict(-sigma, sigma, 0.0).liquefied) << sigma;
  }
}

TEST(Verdict, MarginAndEffectiveStress) {
  const Verdict a = verdict(103.0, 100.0, 0.0);
  EXPECT_TRUE(relClose(a.margin, 0.03, kExactRel)) << a.margin;
  EXPECT_EQ(a.effectiveStress, -3.0);
  const Verdict b = verdict(96e3, 1e5, 0.04);  // exactly at the default tolerance
  EXPECT_TRUE(relClose(b.margin, -0.04, kExactRel)) << b.margin;
  EXPECT_EQ(b.effectiveStress, 4e3);
  const Verdict c = verdict(25.0, 200.0, 0.5);
  EXPECT_EQ(c.margin, -0.875);
  EXPECT_EQ(c.effectiveStress, 175.0);
  EXPECT_FALSE(c.liquefied);
  // The margin and effective stress do not depend on the tolerance.
  for (const double t : {0.0, 0.04, 0.3}) {
    const Verdict d = verdict(80.0, 64.0, t);
    EXPECT_EQ(d.margin, 0.25) << t;
    EXPECT_EQ(d.effectiveStress, -16.0) << t;
    EXPECT_TRUE(d.liquefied) << t;
  }
}

TEST(Verdict, MissingBestIsNeverLiquefied) {
  for (const double t : {0.0, kDefaultTolerance, 0.5, 0.999}) {
    for (const double sigma : {1e-3, 1.0, 1e5}) {
      const Verdict v = verdict(kMissing, sigma, t);
      EXPECT_FALSE(v.liquefied) << t << " " << sigma;
      EXPECT_TRUE(isMissing(v.margin)) << t << " " << sigma;
      EXPECT_TRUE(isMissing(v.effectiveStress)) << t << " " << sigma;
    }
  }
}

TEST(Verdict, ToleranceBoundaryIsSigmaNTimesOneMinusTolerance) {
  Rng rng(2024, 1);
  std::vector<std::pair<double, double>> cases{
      {1e5, kDefaultTolerance}, {1e5, 0.04}, {1.0, 0.1}, {3.0, 0.5}, {12345.678, 0.25}};
  for (int n = 0; n < 200; ++n) cases.emplace_back(1e-3 + 1e6 * rng.uniform(), 0.9 * rng.uniform());
  for (const auto& [sigma, t] : cases) {
    const double level = sigma * (1.0 - t);
    EXPECT_EQ(liquefactionLevel(sigma, t), level);
    EXPECT_TRUE(verdict(level, sigma, t).liquefied) << sigma << " " << t;
    EXPECT_FALSE(verdict(std::nextafter(level, -kInf), sigma, t).liquefied) << sigma << " " << t;
    // The margin at the level is -t, whatever sigma.
    EXPECT_NEAR(verdict(level, sigma, t).margin, -t, kExactRel) << sigma << " " << t;
  }
}

// --- 2. the percolation level -----------------------------------------------------------------

// percolationLevel(f) is the threshold of percolates(f, .): true at the level, false at the next
// double above; NaN exactly when no threshold percolates.
void expectLevelIsThreshold(const Map& m, int& finite, int& missing) {
  const FieldView f = m.view();
  const double level = percolationLevel(f);
  // Both queues give the same level (kAuto picks the binary heap on these small maps).
  const double radix = percolationLevel(f, PercolationQueue::kRadixHeap);
  EXPECT_TRUE(radix == level || (isMissing(radix) && isMissing(level))) << m.label;
  if (isMissing(level)) {
    ++missing;
    EXPECT_FALSE(percolates(f, -1e300).percolates) << m.label;
    EXPECT_FALSE(percolates(f, -kInf).percolates) << m.label;
    for (const double v : m.values)
      if (!isMissing(v)) {
        EXPECT_FALSE(percolates(f, v).percolates) << m.label << " t " << v;
      }
    return;
  }
  ++finite;
  EXPECT_TRUE(percolates(f, level).percolates) << m.label << " level " << level;
  EXPECT_FALSE(percolates(f, std::nextafter(level, kInf)).percolates)
      << m.label << " level " << level;
  // The level is one of the cell values (the bottleneck of a path).
  EXPECT_NE(std::find(m.values.begin(), m.values.end(), level), m.values.end())
      << m.label << " level " << level;
}

TEST(PercolationLevel, IsTheThresholdOfTheBreadthFirstSearch2D) {
  int finite = 0, missing = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    MapSpec s;
    s.nzMax = 9;
    s.nxMax = 11;
    s.missing = seed % 3 == 0 ? 0.1 : 0.0;
    s.integerValues = seed % 5 == 1;
    expectLevelIsThreshold(randomMap(seed, s), finite, missing);
  }
  EXPECT_GT(finite, 100);
  EXPECT_GT(missing, 2);
}

TEST(PercolationLevel, IsTheThresholdOfTheBreadthFirstSearch3D) {
  int finite = 0, missing = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    MapSpec s;
    s.nzMax = 6;
    s.nyMax = 5;
    s.nxMax = 6;
    s.missing = seed % 3 == 0 ? 0.1 : 0.0;
    s.integerValues = seed % 5 == 1;
    expectLevelIsThreshold(randomMap(seed + 1000, s), finite, missing);
  }
  EXPECT_GT(finite, 40);
  EXPECT_GT(missing, 0);
}

// The oracle: the largest cell value t for which percolates(f, t); NaN when there is none.
double bruteForceLevel(const Map& m) {
  double best = kMissing;
  for (const double t : m.values) {
    if (isMissing(t)) continue;
    if (percolates(m.view(), t).percolates && (isMissing(best) || t > best)) best = t;
  }
  return best;
}

// Large enough for kAuto to take the radix heap: the threshold property and the other queue.
TEST(PercolationLevel, RadixHeapOnLargerMapsIsTheThreshold) {
  Rng rng(20261216, 7);
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t nz = 40 + 5 * static_cast<std::size_t>(trial), nx = 120;
    Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0, trial % 2 == 0);
    std::vector<double> v(g.cells());
    for (double& x : v) {
      x = trial % 3 == 0 ? std::floor(10.0 * rng.uniform()) : rng.uniform();
      if (trial % 4 == 1 && rng.uniform() < 0.05) x = kMissing;
    }
    const FieldView f{&g, v.data()};
    ASSERT_GE(g.cells(), 4096u);
    const double level = percolationLevel(f);
    const double binary = percolationLevel(f, PercolationQueue::kBinaryHeap);
    EXPECT_TRUE(level == binary || (isMissing(level) && isMissing(binary))) << trial;
    if (isMissing(level)) continue;
    EXPECT_TRUE(percolates(f, level).percolates) << trial;
    EXPECT_FALSE(percolates(f, std::nextafter(level, kInf)).percolates) << trial;
  }
}

TEST(PercolationLevel, MatchesBruteForceOnTinyGrids) {
  int finite = 0;
  for (std::uint64_t seed = 0; seed < 600; ++seed) {
    MapSpec s;
    s.nzMax = 4;
    s.nxMax = 4;
    s.nyMax = seed % 4 == 3 ? 3 : 0;
    s.missing = seed % 3 == 0 ? 0.15 : 0.0;
    s.integerValues = seed % 2 == 0;
    const Map m = randomMap(seed + 5000, s);
    const double level = percolationLevel(m.view()), oracle = bruteForceLevel(m);
    EXPECT_TRUE(sameOrBothMissing(level, oracle))
        << m.label << ": level " << level << " oracle " << oracle;
    finite += isMissing(oracle) ? 0 : 1;
  }
  EXPECT_GT(finite, 300);
}

TEST(PercolationLevel, HandBuiltCases) {
  // One row: every cell must be in the set, so the level is the row minimum.
  Grid row = Grid::uniform2D(1, 4, 1.0, 1.0);
  std::vector<double> r{3.0, 1.0, 4.0, 1.5};
  EXPECT_EQ(percolationLevel(FieldView{&row, r.data()}), 1.0);
  r[2] = kMissing;  // a masked cell in the only row joins bottom to top
  EXPECT_TRUE(isMissing(percolationLevel(FieldView{&row, r.data()})));
  // A column of masked cells joins bottom to top: no threshold percolates.
  Grid g = Grid::uniform2D(3, 3, 1.0, 1.0);
  std::vector<double> v{5, kMissing, 5, 5, kMissing, 5, 5, kMissing, 5};
  EXPECT_TRUE(isMissing(percolationLevel(FieldView{&g, v.data()})));
  // A wrapping band at 2 through a field of 1: level 2 (periodic); wall to wall likewise.
  std::vector<double> b{1, 1, 1, 2, 2, 2, 1, 1, 1};
  EXPECT_EQ(percolationLevel(FieldView{&g, b.data()}), 2.0);
  g.x.periodic = false;
  EXPECT_EQ(percolationLevel(FieldView{&g, b.data()}), 2.0);
}

// --- 3. each record against the algorithm behind it ------------------------------------------

TEST(CriterionRecords, MatchTheirAlgorithmsOnRandom2DMaps) {
  int admissible = 0, liquefied = 0, notLiquefied = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng(seed, 23);
    MapSpec s;
    s.nzMax = 10;
    s.nxMax = 12;
    s.missing = seed % 3 == 0 ? 0.12 : 0.0;
    s.integerValues = seed % 4 == 1;
    s.lo = 5e4;
    s.hi = 1.5e5;
    Map m = randomMap(seed + 20000, s);
    if (countValid(m.view()) == 0) m.values[0] = 1e5;
    const FieldView f = m.view();
    const CriteriaOptions o = randomOptions(rng);
    const double tolerances[] = {0.0, kDefaultTolerance, 0.1};
    const CriterionContext ctx{6e4 + 8e4 * rng.uniform(), tolerances[rng.below(3)]};
    const double level = liquefactionLevel(ctx.sigmaN, ctx.tolerance);
    const std::string label = m.label + " K " + std::to_string(o.surface.slope) + " mask " +
                              std::to_string(static_cast<int>(o.surface.mask));

    auto criteria = makeCriteria(selectCriteria("all", 2), m.grid, o);
    const auto records = evaluateCriteria(criteria, f, ctx);
    ASSERT_EQ(records.size(), criteria.size()) << label;
    for (std::size_t q = 0; q < records.size(); ++q) {
      const CriterionRecord& r = records[q];
      EXPECT_EQ(r.name, criteria[q]->name()) << label;
      // Every record's verdict is verdict() of its best (the decision mode is not on here).
      const Verdict v = verdict(r.best, ctx.sigmaN, ctx.tolerance);
      EXPECT_EQ(r.liquefied, v.liquefied) << label << " " << r.name;
      EXPECT_TRUE(sameOrBothMissing(r.margin, v.margin)) << label << " " << r.name;
      EXPECT_TRUE(sameOrBothMissing(r.effectiveStress, v.effectiveStress))
          << label << " " << r.name;
      (r.liquefied ? liquefied : notLiquefied)++;
    }

    // p_mean: the layer mean, and a naive sum of the valid cells.
    const BasicMetrics b = computeBasicMetrics(f);
    const CriterionRecord& mean = recordOf(records, "p_mean");
    EXPECT_EQ(mean.best, b.mean) << label;
    double sum = 0.0;
    std::size_t count = 0;
    for (const double x : m.values) {
      if (isMissing(x)) continue;
      sum += x;
      ++count;
    }
    EXPECT_TRUE(relClose(mean.best, sum / static_cast<double>(count), kExactRel)) << label;
    EXPECT_EQ(scalarOf(criterionOf(criteria, "p_mean"), mean, "valid_cells"),
              static_cast<double>(count))
        << label;

    // p_max: the maximum, at the centre of the lowest cell holding it.
    const Criterion& maxC = criterionOf(criteria, "p_max");
    const CriterionRecord& max = recordOf(records, "p_max");
    double top = -kInf;
    for (const double x : m.values)
      if (!isMissing(x)) top = std::max(top, x);
    EXPECT_EQ(max.best, b.max) << label;
    EXPECT_EQ(max.best, top) << label;
    std::size_t lowestRow = m.grid.nz();
    for (std::size_t k = 0; k < m.grid.nz() && lowestRow == m.grid.nz(); ++k)
      for (std::size_t i = 0; i < m.grid.nx(); ++i)
        if (f(k, i) == top) lowestRow = k;
    const double zMax = scalarOf(maxC, max, "z"), xMax = scalarOf(maxC, max, "x");
    EXPECT_EQ(zMax, m.grid.z.centres[lowestRow]) << label;
    EXPECT_EQ(scalarOf(maxC, max, "row"), static_cast<double>(lowestRow)) << label;
    EXPECT_TRUE(isMissing(scalarOf(maxC, max, "y"))) << label;
    const auto xi = std::find(m.grid.x.centres.begin(), m.grid.x.centres.end(), xMax);
    ASSERT_NE(xi, m.grid.x.centres.end()) << label << ": x " << xMax << " is no cell centre";
    EXPECT_EQ(f(lowestRow, static_cast<std::size_t>(xi - m.grid.x.centres.begin())), top) << label;

    // planar: computePlanar at sigma_n (1 - tolerance).
    const Criterion& planarC = criterionOf(criteria, "planar");
    const CriterionRecord& planar = recordOf(records, "planar");
    const PlanarResult p = computePlanar(f, level);
    EXPECT_TRUE(sameOrBothMissing(planar.best, p.bestAverage)) << label;
    EXPECT_TRUE(sameOrBothMissing(scalarOf(planarC, planar, "best_z"), p.bestZ)) << label;
    if (!isMissing(p.bestAverage)) {
      EXPECT_EQ(scalarOf(planarC, planar, "best_row"), static_cast<double>(p.bestRow)) << label;
    }
    EXPECT_TRUE(sameValues(fieldOf(planarC, planar, "profile"), p.profile)) << label;
    std::vector<double> iv;
    for (const ZInterval& z : p.intervals) iv.insert(iv.end(), {z.begin, z.end});
    EXPECT_TRUE(sameValues(fieldOf(planarC, planar, "intervals"), iv)) << label;
    EXPECT_EQ(planar.liquefied, p.liquefied) << label;

    // surface: the per-start reference search.
    const Criterion& surfC = criterionOf(criteria, "surface");
    const CriterionRecord& surf = recordOf(records, "surface");
    const SurfaceResult ref = searchSurface2DReference(f, o.surface);
    EXPECT_EQ(scalarOf(surfC, surf, "admissible"), ref.admissible ? 1.0 : 0.0) << label;
    if (ref.admissible) {
      ++admissible;
      EXPECT_TRUE(relClose(surf.best, ref.average, kExactRel))
          << label << ": " << surf.best << " vs " << ref.average;
      std::vector<double> rows(ref.rows.begin(), ref.rows.end());
      EXPECT_TRUE(sameValues(fieldOf(surfC, surf, "rows"), rows)) << label;
      EXPECT_TRUE(sameValues(fieldOf(surfC, surf, "z"), ref.z)) << label;
      EXPECT_TRUE(
          relClose(scalarOf(surfC, surf, "projected_average"), ref.projectedAverage, kExactRel))
          << label;
    } else {
      EXPECT_TRUE(isMissing(surf.best)) << label;
      EXPECT_FALSE(surf.liquefied) << label;
    }
    EXPECT_EQ(scalarOf(surfC, surf, "slope"), static_cast<double>(ref.slope)) << label;
    EXPECT_EQ(scalarOf(surfC, surf, "periodic"), ref.periodic ? 1.0 : 0.0) << label;

    // arc: the reference with the arc-length objective.
    const CriterionRecord& arc = recordOf(records, "arc");
    SurfaceOptions arcOptions = o.surface;
    arcOptions.objective = SurfaceObjective::kArcLength;
    const SurfaceResult arcRef = searchSurface2DReference(f, arcOptions);
    if (arcRef.admissible) {
      EXPECT_TRUE(relClose(arc.best, arcRef.average, kExactRel))
          << label << ": " << arc.best << " vs " << arcRef.average;
    } else {
      EXPECT_TRUE(isMissing(arc.best)) << label;
    }

    // percolation: the level, and the breadth-first search at sigma_n (1 - tolerance).
    const Criterion& percC = criterionOf(criteria, "percolation");
    const CriterionRecord& perc = recordOf(records, "percolation");
    EXPECT_TRUE(sameOrBothMissing(perc.best, percolationLevel(f))) << label;
    const PercolationResult pr = percolates(f, level);
    EXPECT_EQ(scalarOf(percC, perc, "cells_in_set"), static_cast<double>(pr.cellsInSet)) << label;
    EXPECT_EQ(scalarOf(percC, perc, "cells_reached_from_bottom"),
              static_cast<double>(pr.cellsReachedFromBottom))
        << label;
    EXPECT_EQ(perc.liquefied, pr.percolates) << label;
  }
  EXPECT_GT(admissible, 200);
  EXPECT_GT(liquefied, 100);
  EXPECT_GT(notLiquefied, 100);
}

TEST(CriterionRecords, MatchTheirAlgorithmsOnRandom3DMaps) {
  int enumerated = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    Rng rng(seed, 29);
    MapSpec s;
    s.nzMax = 6;
    s.nyMax = 4;
    s.nxMax = 5;
    s.integerValues = seed % 4 == 1;
    s.lo = 5e4;
    s.hi = 1.5e5;
    const Map m = randomMap(seed + 30000, s);
    const FieldView f = m.view();
    const Grid& g = m.grid;
    const CriteriaOptions o = randomOptions(rng);
    auto criteria = makeCriteria(selectCriteria("", 3), g, o);
    const CriterionContext ctx{9e4 + 2e4 * rng.uniform(), kDefaultTolerance};
    const double level = liquefactionLevel(ctx.sigmaN, ctx.tolerance);
    const auto records = evaluateCriteria(criteria, f, ctx);

    // p_mean and p_max, the maximum at the centre (z, y, x) of the lowest cell holding it.
    const BasicMetrics b = computeBasicMetrics(f);
    EXPECT_EQ(recordOf(records, "p_mean").best, b.mean) << m.label;
    const Criterion& maxC = criterionOf(criteria, "p_max");
    const CriterionRecord& max = recordOf(records, "p_max");
    const double top = *std::max_element(m.values.begin(), m.values.end());
    EXPECT_EQ(max.best, top) << m.label;
    std::size_t lowestRow = g.nz();
    for (std::size_t c = 0; c < g.cells() && lowestRow == g.nz(); ++c)
      if (m.values[c] == top) lowestRow = c / g.rowCells();
    EXPECT_EQ(scalarOf(maxC, max, "z"), g.z.centres[lowestRow]) << m.label;
    const auto yj = std::find(g.y.centres.begin(), g.y.centres.end(), scalarOf(maxC, max, "y"));
    const auto xi = std::find(g.x.centres.begin(), g.x.centres.end(), scalarOf(maxC, max, "x"));
    ASSERT_NE(yj, g.y.centres.end()) << m.label;
    ASSERT_NE(xi, g.x.centres.end()) << m.label;
    EXPECT_EQ(f(lowestRow, static_cast<std::size_t>(yj - g.y.centres.begin()),
                static_cast<std::size_t>(xi - g.x.centres.begin())),
              top)
        << m.label;

    // planar: computePlanar at sigma_n (1 - tolerance).
    const Criterion& planarC = criterionOf(criteria, "planar");
    const CriterionRecord& planar = recordOf(records, "planar");
    const PlanarResult p = computePlanar(f, level);
    EXPECT_EQ(planar.best, p.bestAverage) << m.label;
    EXPECT_EQ(scalarOf(planarC, planar, "best_z"), p.bestZ) << m.label;
    EXPECT_TRUE(sameValues(fieldOf(planarC, planar, "profile"), p.profile)) << m.label;
    EXPECT_EQ(fieldOf(planarC, planar, "intervals").size(), 2 * p.intervals.size()) << m.label;

    // surface: the min-cut search, and the enumeration where it is small enough.
    const SurfaceResult ref = searchSurface3D(f, o.surface);
    const Criterion& surfC = criterionOf(criteria, "surface");
    const CriterionRecord& surf = recordOf(records, "surface");
    ASSERT_TRUE(ref.admissible) << m.label;
    EXPECT_TRUE(relClose(surf.best, ref.average, kExactRel)) << m.label;
    std::vector<double> rows(ref.rows.begin(), ref.rows.end());
    EXPECT_TRUE(sameValues(fieldOf(surfC, surf, "rows"), rows)) << m.label;
    EXPECT_TRUE(sameValues(fieldOf(surfC, surf, "z"), ref.z)) << m.label;
    EXPECT_EQ(scalarOf(surfC, surf, "slope"), static_cast<double>(ref.slope)) << m.label;
    EXPECT_EQ(scalarOf(surfC, surf, "slope_y"), static_cast<double>(ref.slopeY)) << m.label;
    if (std::pow(static_cast<double>(g.nz()), static_cast<double>(g.rowCells())) < 2e5) {
      const SurfaceResult oracle = searchSurface3DExhaustive(f, o.surface);
      EXPECT_TRUE(relClose(surf.best, oracle.average, kExactRel)) << m.label;
      std::vector<double> lowest(oracle.rows.begin(), oracle.rows.end());
      EXPECT_TRUE(sameValues(fieldOf(surfC, surf, "rows"), lowest)) << m.label;
      ++enumerated;
    }

    // percolation: the level, and the verdict of the breadth-first search at the level.
    const CriterionRecord& perc = recordOf(records, "percolation");
    EXPECT_EQ(perc.best, percolationLevel(f)) << m.label;
    EXPECT_EQ(perc.liquefied, percolates(f, level).percolates) << m.label;
  }
  EXPECT_GT(enumerated, 20);
}

TEST(CriterionRecords, EveryCellMissing) {
  const Grid g2 = Grid::uniform2D(3, 4, 1.0, 1.0);
  const Grid g3 = Grid::uniform3D(2, 2, 3, 1.0, 1.0, 1.0);
  for (const Grid* g : {&g2, &g3}) {
    const std::vector<double> v(g->cells(), kMissing);
    const FieldView f{g, v.data()};
    const CriterionContext ctx{1e5, 0.0};
    auto all = makeCriteria(selectCriteria("all", g->rank()), *g, {});
    // The layer mean and the maximum cannot be evaluated: InputError, not a NaN record.
    EXPECT_THROW(evaluateCriteria(all, f, ctx), InputError);
    EXPECT_THROW(makeMeanCriterion()->evaluate(f, ctx), InputError);
    EXPECT_THROW(makeMaxCriterion()->evaluate(f, ctx), InputError);
    // The planar and percolation criteria give a missing best, never liquefied.
    const CriterionRecord planar = makePlanarCriterion()->evaluate(f, ctx);
    EXPECT_TRUE(isMissing(planar.best));
    EXPECT_FALSE(planar.liquefied);
    EXPECT_TRUE(isMissing(planar.fields[0][0]));  // best_row
    const CriterionRecord perc = makePercolationCriterion()->evaluate(f, ctx);
    EXPECT_TRUE(isMissing(perc.best));
    EXPECT_FALSE(perc.liquefied);
  }
}

// --- 4. decision mode against exact mode ------------------------------------------------------

struct DecisionStats {
  int compared = 0, boundDecided = 0, searched = 0, below = 0, above = 0;
};

// The liquefaction levels to try on map m: below, inside and above the bounds bracket, and
// (when `boundaries`) exactly at each bound and at the exact optimum.
std::vector<double> levelsFor(const FieldView& f, const SurfaceOptions& o, double exact,
                              bool boundaries) {
  const SurfaceBounds b = surfaceBounds(f, o);
  std::vector<double> levels;
  if (!b.admissible) return {1e3, 1e5, 1e7};
  double lower = b.planarBest, upper = b.columnMaxMean;
  if (!isMissing(b.invariantLower)) lower = std::max(lower, b.invariantLower);
  if (!isMissing(b.decoupledUpper)) upper = std::min(upper, b.decoupledUpper);
  if (isMissing(lower)) lower = b.layerMean;  // no fully passable row
  const double width = std::max(upper - lower, 1e-6 * std::abs(upper));
  levels = {lower - 0.5 * width, lower - 1e-3 * width, 0.5 * (lower + upper), upper + 1e-3 * width,
            upper + 0.5 * width};
  if (!isMissing(exact)) levels.push_back(0.5 * (lower + exact));
  if (boundaries) {
    for (const double v : {b.planarBest, b.columnMaxMean, b.invariantLower, b.decoupledUpper, exact,
                           std::nextafter(exact, kInf), std::nextafter(exact, -kInf)})
      levels.push_back(v);
  }
  std::vector<double> out;
  for (const double l : levels)
    if (!isMissing(l) && std::isfinite(l) && l > 0.0) out.push_back(l);
  return out;
}

void compareDecisionWithExact(const Map& m, const CriteriaOptions& exactOptions, bool boundaries,
                              DecisionStats& stats) {
  CriteriaOptions decideOptions = exactOptions;
  decideOptions.decide = true;
  auto exact = makeCriteria({"surface"}, m.grid, exactOptions);
  auto decided = makeCriteria({"surface"}, m.grid, decideOptions);
  const FieldView f = m.view();
  const CriterionRecord e0 = exact[0]->evaluate(f, CriterionContext{1e5, 0.0});
  const double best = e0.best;
  const std::vector<FieldSpec>& specs = decided[0]->fields();
  for (const double level : levelsFor(f, exactOptions.surface, best, boundaries)) {
    for (const double t : {0.0, 0.04}) {
      const double sigma = sigmaForLevel(level, t);
      if (isMissing(sigma)) continue;
      const CriterionContext ctx{sigma, t};
      const CriterionRecord e = exact[0]->evaluate(f, ctx);
      const CriterionRecord d = decided[0]->evaluate(f, ctx);
      const std::string label = m.label + " K " + std::to_string(exactOptions.surface.slope) +
                                " mask " +
                                std::to_string(static_cast<int>(exactOptions.surface.mask)) +
                                " level " + std::to_string(level) + " tol " + std::to_string(t);
      ++stats.compared;
      EXPECT_TRUE(sameOrBothMissing(e.best, best)) << label;
      EXPECT_EQ(d.liquefied, e.liquefied)
          << label << ": exact best " << e.best << " (level " << liquefactionLevel(sigma, t)
          << "), decision best " << d.best << " certificate "
          << scalarOf(*decided[0], d, "certificate");
      if (!isMissing(d.best)) {
        ++stats.searched;
        EXPECT_TRUE(relClose(d.best, e.best, kExactRel))
            << label << ": " << d.best << " vs " << e.best;
        EXPECT_TRUE(sameValues(*d.field(specs, "rows"), *e.field(specs, "rows"))) << label;
      } else {
        ++stats.boundDecided;
        EXPECT_TRUE(isMissing(d.margin)) << label;
      }
      // The proven bracket holds the exact optimum.
      if (!isMissing(best)) {
        const double lo = scalarOf(*decided[0], d, "lower_bound");
        const double hi = scalarOf(*decided[0], d, "upper_bound");
        if (!isMissing(lo)) {
          EXPECT_LE(lo, best + kExactRel * std::abs(best)) << label << ": lower " << lo;
        }
        if (!isMissing(hi)) {
          EXPECT_GE(hi, best - kExactRel * std::abs(best)) << label << ": upper " << hi;
        }
      }
      (e.liquefied ? stats.above : stats.below)++;
    }
  }
}

TEST(DecisionMode, AgreesWithExactMode2D) {
  DecisionStats stats;
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    Rng rng(seed, 31);
    MapSpec s;
    s.nzMax = 10;
    s.nxMax = 12;
    s.missing = seed % 4 == 0 ? 0.1 : 0.0;
    s.integerValues = seed % 5 == 2;
    s.lo = 5e4;
    s.hi = 1.5e5;
    Map m = randomMap(seed + 40000, s);
    if (countValid(m.view()) == 0) m.values[0] = 1e5;
    compareDecisionWithExact(m, randomOptions(rng), true, stats);
  }
  EXPECT_GT(stats.boundDecided, 300);
  EXPECT_GT(stats.searched, 300);
  EXPECT_GT(stats.below, 300);
  EXPECT_GT(stats.above, 300);
}

TEST(DecisionMode, AgreesWithExactMode3D) {
  DecisionStats stats;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    Rng rng(seed, 37);
    MapSpec s;
    s.nzMax = 6;
    s.nyMax = 5;
    s.nxMax = 5;
    // Masked 3D frames are exact only up to ~1e-16 M (big-M costs, surface3d.hpp): away from the
    // bounds only.
    s.missing = seed % 4 == 0 ? 0.1 : 0.0;
    s.lo = 5e4;
    s.hi = 1.5e5;
    Map m = randomMap(seed + 50000, s);
    if (countValid(m.view()) == 0) m.values[0] = 1e5;
    compareDecisionWithExact(m, randomOptions(rng), s.missing == 0.0, stats);
  }
  EXPECT_GT(stats.boundDecided, 100);
  EXPECT_GT(stats.searched, 100);
  EXPECT_GT(stats.below, 100);
  EXPECT_GT(stats.above, 100);
}

// --- 5. the hierarchy -------------------------------------------------------------------------

// a <= b up to the rounding of two sums of the same cells in different orders.
void expectAtMost(double a, double b, const std::string& what) {
  EXPECT_LE(a, b + kExactRel * std::max(std::abs(a), std::abs(b)))
      << what << ": " << a << " > " << b;
}

void expectHierarchy(const Map& m, const CriteriaOptions& o, int& checked) {
  auto criteria = makeCriteria(selectCriteria("all", m.grid.rank()), m.grid, o);
  const auto records = evaluateCriteria(criteria, m.view(), CriterionContext{1e5, 0.04});
  const double mean = recordOf(records, "p_mean").best, planar = recordOf(records, "planar").best,
               surface = recordOf(records, "surface").best, max = recordOf(records, "p_max").best,
               perc = recordOf(records, "percolation").best;
  ASSERT_FALSE(isMissing(surface)) << m.label;
  ASSERT_FALSE(isMissing(perc)) << m.label;
  expectAtMost(mean, planar, m.label + " p_mean <= planar");
  expectAtMost(planar, surface, m.label + " planar <= surface");
  expectAtMost(surface, max, m.label + " surface <= p_max");
  EXPECT_LE(perc, max) << m.label;
  if (m.grid.rank() == 2) {
    const double arc = recordOf(records, "arc").best;
    expectAtMost(arc, max, m.label + " arc <= p_max");  // a weighted mean of cell values
  }
  ++checked;
}

TEST(CriteriaHierarchy, MeanPlanarSurfaceMaxAndPercolation) {
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    Rng rng(seed, 41);
    MapSpec s;
    s.nzMax = 10;
    s.nxMax = 12;
    s.integerValues = seed % 3 == 0;
    s.lo = 5e4;
    s.hi = 1.5e5;
    CriteriaOptions o;
    o.surface.slope = static_cast<int>(rng.below(4));
    expectHierarchy(randomMap(seed + 60000, s), o, checked);
    // ...and in 3D
    if (seed % 4 == 0) {
      s.nzMax = 6;
      s.nyMax = 4;
      s.nxMax = 5;
      expectHierarchy(randomMap(seed + 70000, s), o, checked);
    }
  }
  EXPECT_EQ(checked, 250);
}

// --- 6. the selection -------------------------------------------------------------------------

using Names = std::vector<std::string>;

void expectAlwaysOn(const Names& got, const std::string& what) {
  for (const auto& e : criterionList()) {
    if (!e.always) continue;
    EXPECT_NE(std::find(got.begin(), got.end(), e.name), got.end()) << what << " lacks " << e.name;
  }
}

// The message of the InputError that selectCriteria(list, rank) throws; empty when none.
std::string selectionError(const std::string& list, int rank) {
  try {
    selectCriteria(list, rank);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(CriteriaSelection, DefaultsAllAndErrors) {
  const Names defaults{"p_mean", "p_max", "planar", "surface", "percolation"};
  EXPECT_EQ(selectCriteria("", 2), defaults);
  EXPECT_EQ(selectCriteria("", 3), defaults);
  EXPECT_EQ(selectCriteria("all", 2),
            (Names{"p_mean", "p_max", "planar", "surface", "arc", "percolation"}));
  EXPECT_EQ(selectCriteria("all", 3), defaults);
  EXPECT_EQ(selectCriteria("arc", 2), (Names{"p_mean", "p_max", "planar", "arc"}));
  EXPECT_EQ(selectCriteria("percolation,surface", 3),
            (Names{"p_mean", "p_max", "planar", "surface", "percolation"}));
  EXPECT_EQ(selectCriteria("p_mean", 2), (Names{"p_mean", "p_max", "planar"}));
  EXPECT_EQ(selectCriteria("surface,surface", 2), (Names{"p_mean", "p_max", "planar", "surface"}));
  // The list of the factory table agrees: "all" is every entry defined for the rank.
  EXPECT_EQ(selectCriteria("all", 2),
            namesOf(criterionList(), [](const CriterionEntry& e) { return e.rank != 3; }));
  EXPECT_EQ(selectCriteria("all", 3),
            namesOf(criterionList(), [](const CriterionEntry& e) { return e.rank != 2; }));
  EXPECT_EQ(selectCriteria("", 2),
            namesOf(criterionList(), [](const CriterionEntry& e) { return e.byDefault; }));

  const std::string arc3D = selectionError("arc", 3);
  EXPECT_NE(arc3D.find("arc"), std::string::npos) << "'" << arc3D << "'";
  EXPECT_NE(selectionError("surface,arc", 3).find("arc"), std::string::npos);
  EXPECT_NE(selectionError("all,arc", 3).find("arc"), std::string::npos);
  const std::string unknown = selectionError("planar,bogus_criterion", 2);
  EXPECT_NE(unknown.find("bogus_criterion"), std::string::npos) << "'" << unknown << "'";
  EXPECT_NE(selectionError("Surface", 3).find("Surface"), std::string::npos);
  EXPECT_THROW(makeCriteria({"bogus_criterion"}, Grid::uniform2D(2, 2, 1, 1), {}), InputError);

  for (const std::string list : {"", "all", "surface", "percolation", "p_max", "planar,arc"}) {
    expectAlwaysOn(selectCriteria(list, 2), "2D '" + list + "'");
    if (list.find("arc") == std::string::npos)
      expectAlwaysOn(selectCriteria(list, 3), "3D '" + list + "'");
  }
}

TEST(CriteriaSelection, MakeCriteriaBuildsTheNamedCriteria) {
  const Grid g2 = Grid::uniform2D(3, 4, 1.0, 1.0);
  const Grid g3 = Grid::uniform3D(3, 2, 4, 1.0, 1.0, 1.0);
  for (const Grid* g : {&g2, &g3}) {
    const Names names = selectCriteria("all", g->rank());
    const auto criteria = makeCriteria(names, *g, {});
    ASSERT_EQ(criteria.size(), names.size());
    for (std::size_t q = 0; q < names.size(); ++q) {
      EXPECT_EQ(criteria[q]->name(), names[q]);
      EXPECT_FALSE(criteria[q]->longName().empty()) << names[q];
    }
  }
  // Options are validated when the criteria are made.
  CriteriaOptions bad;
  bad.surface.slope = -1;
  EXPECT_THROW(makeCriteria({"surface"}, g2, bad), InputError);
  EXPECT_THROW(makeCriteria({"surface"}, g3, bad), InputError);
  EXPECT_THROW(makeCriteria({"arc"}, g2, bad), InputError);
}

// --- 7. the record layout ---------------------------------------------------------------------

std::size_t expectedSize(const FieldSpec& s, const Grid& g) {
  switch (s.shape) {
    case FieldShape::kScalar:
      return 1;
    case FieldShape::kRows:
      return g.nz();
    case FieldShape::kColumns:
      return g.rowCells();
    case FieldShape::kIntervals:
      return 0;  // variable
  }
  return 0;
}

void expectLayout(const Map& m, const CriteriaOptions& o, const CriterionContext& ctx,
                  int& records) {
  auto criteria = makeCriteria(selectCriteria("all", m.grid.rank()), m.grid, o);
  const auto out = evaluateCriteria(criteria, m.view(), ctx);
  ASSERT_EQ(out.size(), criteria.size()) << m.label;
  for (std::size_t q = 0; q < out.size(); ++q) {
    const Criterion& c = *criteria[q];
    const CriterionRecord& r = out[q];
    const std::vector<FieldSpec>& specs = c.fields();
    const std::string what = m.label + (o.decide ? " decide " : " ") + c.name();
    EXPECT_EQ(r.name, c.name()) << what;
    ASSERT_EQ(r.fields.size(), specs.size()) << what;
    for (std::size_t s = 0; s < specs.size(); ++s) {
      const FieldSpec& spec = specs[s];
      const std::vector<double>& v = r.fields[s];
      EXPECT_EQ(r.field(specs, spec.name), &v) << what << "." << spec.name;
      if (spec.shape == FieldShape::kIntervals) {
        EXPECT_EQ(v.size() % 2, 0u) << what << "." << spec.name;
        EXPECT_LE(v.size() / 2, (m.grid.nz() + 1) / 2) << what << "." << spec.name;
        for (std::size_t a = 0; a + 1 < v.size(); ++a)
          EXPECT_LE(v[a], v[a + 1]) << what << "." << spec.name << " not increasing";
      } else {
        EXPECT_EQ(v.size(), expectedSize(spec, m.grid)) << what << "." << spec.name;
      }
      // A field defined for the other rank only is missing.
      if (spec.rank != 0 && spec.rank != m.grid.rank()) {
        for (const double x : v) EXPECT_TRUE(isMissing(x)) << what << "." << spec.name;
      }
      if (spec.kind == FieldKind::kFlag) {
        for (const double x : v)
          EXPECT_TRUE(isMissing(x) || x == 0.0 || x == 1.0) << what << "." << spec.name << " " << x;
      }
      if (spec.kind == FieldKind::kCategory) {
        for (const double x : v)
          EXPECT_TRUE(
              isMissing(x) ||
              (x >= 0.0 && x < static_cast<double>(spec.categories.size()) && x == std::floor(x)))
              << what << "." << spec.name << " " << x;
      }
      if (spec.kind == FieldKind::kInteger) {
        for (const double x : v)
          EXPECT_TRUE(isMissing(x) || x == std::floor(x)) << what << "." << spec.name << " " << x;
      }
    }
    // Field names are unique within a criterion.
    for (std::size_t s = 0; s < specs.size(); ++s)
      for (std::size_t t = s + 1; t < specs.size(); ++t)
        EXPECT_NE(specs[s].name, specs[t].name) << what;
    EXPECT_EQ(r.field(specs, "no_such_field"), nullptr) << what;
    ++records;
  }
}

TEST(RecordLayout, OneFieldPerSpecWithTheShapesSizes) {
  int records = 0;
  for (std::uint64_t seed = 0; seed < 120; ++seed) {
    Rng rng(seed, 43);
    MapSpec s;
    s.nzMax = 9;
    s.nxMax = 9;
    s.nyMax = seed % 3 == 0 ? 4 : 0;
    if (s.nyMax > 0) s.nzMax = 5;
    s.missing = seed % 4 == 1 ? 0.2 : 0.0;
    s.lo = 5e4;
    s.hi = 1.5e5;
    Map m = randomMap(seed + 80000, s);
    if (countValid(m.view()) == 0) m.values[0] = 1e5;
    CriteriaOptions o = randomOptions(rng);
    o.decide = seed % 2 == 1;
    // sigma_n inside the value range: some planes and surfaces cross it, many intervals.
    expectLayout(m, o, CriterionContext{8e4 + 4e4 * rng.uniform(), kDefaultTolerance}, records);
  }
  // A striped profile has the most intervals: (Nz + 1) / 2.
  Map striped;
  striped.grid = Grid::uniform2D(7, 3, 1.0, 1.0);
  striped.label = "striped";
  for (std::size_t k = 0; k < 7; ++k)
    for (std::size_t i = 0; i < 3; ++i) striped.values.push_back(k % 2 == 0 ? 2e5 : 1e4);
  expectLayout(striped, {}, CriterionContext{1e5, 0.0}, records);
  auto planar = makeCriteria({"planar"}, striped.grid, {});
  const CriterionRecord r = planar[0]->evaluate(striped.view(), CriterionContext{1e5, 0.0});
  EXPECT_EQ(fieldOf(*planar[0], r, "intervals").size(), 8u);
  // No admissible surface (a fully masked column): the surface record keeps its layout.
  Map blocked;
  blocked.grid = Grid::uniform3D(3, 2, 3, 1.0, 1.0, 1.0);
  blocked.label = "blocked 3D";
  blocked.values.assign(blocked.grid.cells(), 1e5);
  for (std::size_t k = 0; k < 3; ++k) blocked.values[blocked.grid.index(k, 1, 2)] = kMissing;
  for (const bool d : {false, true}) {
    CriteriaOptions o;
    o.decide = d;
    expectLayout(blocked, o, CriterionContext{1e5, 0.0}, records);
  }
  EXPECT_EQ(records, 80 * 6 + 40 * 5 + 6 + 2 * 5);
}

}  // namespace
}  // namespace liqcrit
