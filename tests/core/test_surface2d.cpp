// 2D graph surfaces: the fast search and the per-start reference against exhaustive enumeration
// on seeded random small grids; K = 0 against the planar criterion; the hierarchy; the analytic
// sinuous band; masks, slope conversion and option validation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "liqcrit/error.hpp"
#include "liqcrit/planar.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surface.hpp"
#include "random.hpp"
#include "tolerances.hpp"

namespace liqcrit {
namespace {

using test::kExactRel;
using test::relClose;

struct Case {
  Grid grid;
  std::vector<double> values;
  SurfaceOptions options;
  std::string label;
};

// A random tiny case whose enumeration stays below `budget` surfaces.
Case randomCase(std::uint64_t seed, bool integerValues, double budget = 3e4) {
  Rng rng(seed, 7);
  Case c;
  for (;;) {
    const std::size_t nz = 1 + rng.below(6), nx = 1 + rng.below(7);
    const int k = static_cast<int>(rng.below(4));
    const double count =
        static_cast<double>(nz) * std::pow(std::min<double>(2.0 * k + 1, static_cast<double>(nz)),
                                           static_cast<double>(nx) - 1.0);
    if (count > budget) continue;
    c.grid = Grid::uniform2D(nz, nx, 0.5, 1.0, rng.below(2) == 0);
    c.options.slope = k;
    break;
  }
  const double missing = rng.below(3) == 0 ? 0.15 : 0.0;
  c.values = test::randomValues(seed * 31 + 1, c.grid.cells(), 0.0, 1.0, missing);
  if (integerValues) {
    for (auto& v : c.values) {
      if (!isMissing(v)) v = std::floor(v * 4.0);  // few levels: many exact ties
    }
  }
  c.options.mask = static_cast<MaskPolicy>(rng.below(3));
  c.options.fillValue = 0.25;
  c.label = "seed " + std::to_string(seed) + " nz " + std::to_string(c.grid.nz()) + " nx " +
            std::to_string(c.grid.nx()) + " K " + std::to_string(c.options.slope) +
            (c.grid.x.periodic ? " periodic" : " walls") + " mask " +
            std::to_string(static_cast<int>(c.options.mask));
  return c;
}

void expectSame(const SurfaceResult& a, const SurfaceResult& b, const std::string& label,
                bool compareRows) {
  ASSERT_EQ(a.admissible, b.admissible) << label;
  if (!a.admissible) return;
  EXPECT_TRUE(relClose(a.average, b.average, kExactRel))
      << label << ": " << a.average << " vs " << b.average;
  if (compareRows) {
    EXPECT_EQ(a.rows, b.rows) << label;
  }
}

TEST(Surface2D, FastAndReferenceMatchExhaustiveOnRandomGrids) {
  for (std::uint64_t seed = 0; seed < 3000; ++seed) {
    const Case c = randomCase(seed, false);
    const FieldView f{&c.grid, c.values.data()};
    const SurfaceResult oracle = searchSurface2DExhaustive(f, c.options);
    // Continuous random values: exact ties have probability zero, so the rows must agree too.
    expectSame(searchSurface2D(f, c.options), oracle, c.label, true);
    expectSame(searchSurface2DReference(f, c.options), oracle, c.label, true);
  }
}

TEST(Surface2D, TiesGiveTheLowestOptimalSurface) {
  // Integer values: sums are exact, ties are frequent, and the lowest optimal surface (pointwise
  // minimum of all optimal surfaces, computed by enumeration) is a well-defined target.
  int tied = 0;
  for (std::uint64_t seed = 0; seed < 3000; ++seed) {
    const Case c = randomCase(seed + 100000, true);
    const FieldView f{&c.grid, c.values.data()};
    const SurfaceResult oracle = searchSurface2DExhaustive(f, c.options);
    const SurfaceResult fast = searchSurface2D(f, c.options);
    expectSame(fast, oracle, c.label, true);
    expectSame(searchSurface2DReference(f, c.options), oracle, c.label, true);
    if (fast.admissible && oracle.admissible && c.grid.nz() > 1) ++tied;
  }
  EXPECT_GT(tied, 1000);
}

TEST(Surface2D, ArcLengthMatchesExhaustive) {
  for (std::uint64_t seed = 0; seed < 600; ++seed) {
    Case c = randomCase(seed + 200000, false, 5e3);
    c.options.objective = SurfaceObjective::kArcLength;
    const FieldView f{&c.grid, c.values.data()};
    const SurfaceResult oracle = searchSurface2DExhaustive(f, c.options);
    expectSame(searchSurface2D(f, c.options), oracle, c.label, false);
    expectSame(searchSurface2DReference(f, c.options), oracle, c.label, false);
  }
}

TEST(Surface2D, DivideAndConquerMatchesReferenceOnMediumGrids) {
  for (std::uint64_t seed = 0; seed < 120; ++seed) {
    Rng rng(seed, 11);
    const std::size_t nz = 5 + rng.below(40), nx = 3 + rng.below(40);
    Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0, rng.below(4) != 0);
    std::vector<double> v =
        test::randomValues(seed + 5, g.cells(), -1.0, 1.0, rng.below(3) == 0 ? 0.05 : 0.0);
    SurfaceOptions o;
    o.slope = static_cast<int>(rng.below(5));
    const FieldView f{&g, v.data()};
    expectSame(searchSurface2D(f, o), searchSurface2DReference(f, o),
               "seed " + std::to_string(seed), true);
  }
}

// A new fast projected search reads a frame without masked cells in place (strided columns); a
// reused one, and the per-start reference always, read the column-major copy. Same rows and the
// same average bit for bit, periodic and wall to wall, K = 1..4, on maps up to 90 x 110, for a
// new search on each frame and for one search reused over in-place and masked frames.
TEST(Surface2D, InPlaceFrameMatchesTheCopy) {
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Rng rng(seed, 23);
    const std::size_t nz = 20 + rng.below(71), nx = 20 + rng.below(91);
    Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0, seed % 3 != 0);
    const std::vector<double> v = test::randomValues(seed + 77, g.cells(), 0.0, 3e6);
    std::vector<double> masked = v;
    masked[rng.below(masked.size())] = kMissing;
    SurfaceOptions o;
    o.slope = 1 + static_cast<int>(seed % 4);
    o.mask = MaskPolicy::kFillValue;
    o.fillValue = 1.5e6;
    const FieldView f{&g, v.data()}, fm{&g, masked.data()};
    const std::string label = "seed " + std::to_string(seed) + " " + std::to_string(nz) + " x " +
                              std::to_string(nx) + " K " + std::to_string(o.slope);
    GraphSurfaceSearch2D reused(o);
    for (const FieldView& frame : {f, fm, f}) {
      const SurfaceResult ref = searchSurface2DReference(frame, o);
      for (const SurfaceResult& fast : {searchSurface2D(frame, o), reused.run(frame)}) {
        ASSERT_TRUE(fast.admissible && ref.admissible) << label;
        EXPECT_EQ(fast.rows, ref.rows) << label;
        EXPECT_EQ(fast.average, ref.average) << label;
        EXPECT_EQ(fast.filledCells, ref.filledCells) << label;
      }
    }
  }
}

TEST(Surface2D, SlopeZeroReproducesPlanarExactly) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Grid g = Grid::uniform2D(7 + seed % 13, 5 + seed % 17, 0.1, 0.2);
    std::vector<double> v = test::randomValues(seed, g.cells(), 1e3, 2e3);
    const FieldView f{&g, v.data()};
    SurfaceOptions o;
    o.slope = 0;
    const SurfaceResult s = searchSurface2D(f, o);
    const PlanarResult p = computePlanar(f, 1.5e3);
    ASSERT_TRUE(s.admissible);
    EXPECT_EQ(s.average, p.bestAverage) << "seed " << seed;  // same cells, same order
    for (int r : s.rows) EXPECT_EQ(r, static_cast<int>(p.bestRow));
    // Masked cells filled with the row mean: the K = 0 surface is the planar profile again.
    v[3] = kMissing;
    o.mask = MaskPolicy::kFillRowMean;
    const SurfaceResult sm = searchSurface2D(f, o);
    EXPECT_TRUE(relClose(sm.average, computePlanar(f, 1.5e3).bestAverage, kExactRel));
    EXPECT_EQ(sm.filledCells, 1u);
  }
}

TEST(Surface2D, HierarchyHoldsAndIsMonotoneInK) {
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Grid g = Grid::uniform2D(10 + seed % 20, 8 + seed % 25, 1.0, 1.0, seed % 3 != 0);
    std::vector<double> v = test::randomValues(seed + 77, g.cells(), 0.0, 10.0);
    const FieldView f{&g, v.data()};
    SurfaceOptions o;
    const SurfaceBounds b = surfaceBounds(f, o);
    EXPECT_LE(b.layerMean, b.planarBest);
    double prev = b.planarBest;
    for (int k = 0; k <= 5; ++k) {
      o.slope = k;
      const double a = searchSurface2D(f, o).average;
      if (k == 0) {
        EXPECT_EQ(a, b.planarBest);
      }
      EXPECT_LE(prev, a) << "seed " << seed << " K " << k;
      prev = a;
    }
    EXPECT_LE(prev, b.columnMaxMean);
    EXPECT_LE(b.columnMaxMean, b.maxP);
    o.slope = static_cast<int>(g.nz());  // K >= Nz - 1 reaches every row: the column maxima
    EXPECT_TRUE(relClose(searchSurface2D(f, o).average, b.columnMaxMean, kExactRel));
  }
}

// A sinuous high-pressure band: P = 1.2 sigma inside |z - zc(x)| <= w, 0.5 sigma outside, with
// zc(x) = z0 + A sin(2 pi x / L) climbing at most one row per column. Any K >= 1 surface can
// stay inside the band; a flat row crosses it only briefly.
TEST(Surface2D, SinuousBandLiquefiesOnASurfaceButNotOnAPlane) {
  const double sigma = 1e4;
  const std::size_t nz = 48, nx = 96;
  Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0);
  std::vector<double> v(g.cells());
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double zc = 24.0 + 12.0 * std::sin(2.0 * M_PI * static_cast<double>(i) / nx);
      v[k * nx + i] = std::abs(static_cast<double>(k) - zc) <= 1.5 ? 1.2 * sigma : 0.5 * sigma;
    }
  }
  const FieldView f{&g, v.data()};
  const PlanarResult plane = computePlanar(f, sigma);
  EXPECT_FALSE(plane.liquefied);
  SurfaceOptions o;
  o.slope = 1;
  const SurfaceResult s = searchSurface2D(f, o);
  ASSERT_TRUE(s.admissible);
  EXPECT_DOUBLE_EQ(s.average, 1.2 * sigma);  // every column inside the band
  for (std::size_t i = 0; i < nx; ++i) {
    EXPECT_EQ(v[static_cast<std::size_t>(s.rows[i]) * nx + i], 1.2 * sigma);
  }
  const Decision d = decide(f, sigma, o);
  EXPECT_TRUE(d.liquefied);
  EXPECT_EQ(d.certificate, "exact-search");
  o.slope = 0;
  EXPECT_FALSE(decide(f, sigma, o).liquefied);
}

TEST(Surface2D, MaskedColumnMeansNoAdmissibleSurface) {
  Grid g = Grid::uniform2D(4, 5, 1.0, 1.0);
  std::vector<double> v = test::randomValues(3, g.cells(), 0.0, 1.0);
  for (std::size_t k = 0; k < 4; ++k) v[k * 5 + 2] = kMissing;
  const FieldView f{&g, v.data()};
  SurfaceOptions o;
  const SurfaceResult r = searchSurface2D(f, o);
  EXPECT_FALSE(r.admissible);
  EXPECT_TRUE(r.rows.empty());
  EXPECT_TRUE(std::isnan(r.average));
  EXPECT_EQ(decide(f, 0.5, o).certificate, "no-admissible-surface");
  o.mask = MaskPolicy::kFillValue;
  o.fillValue = 7.0;
  const SurfaceResult filled = searchSurface2D(f, o);
  ASSERT_TRUE(filled.admissible);
  EXPECT_EQ(filled.filledCells, 4u);
}

TEST(Surface2D, DecisionAgreesWithExactSearch) {
  int byBound = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng(seed, 3);
    Grid g = Grid::uniform2D(3 + rng.below(12), 3 + rng.below(12), 1.0, 1.0);
    std::vector<double> v = test::randomValues(seed + 9, g.cells(), 0.0, 1.0);
    const FieldView f{&g, v.data()};
    SurfaceOptions o;
    o.slope = static_cast<int>(rng.below(3));
    const double sigma = 0.3 + 0.6 * rng.uniform();
    const Decision d = decide(f, sigma, o);
    const SurfaceResult exact = searchSurface2DReference(f, o);
    ASSERT_TRUE(d.decided);
    EXPECT_EQ(d.liquefied, exact.average >= sigma) << "seed " << seed << " " << d.certificate;
    EXPECT_LE(d.lowerBound, exact.average);
    EXPECT_GE(d.upperBound, exact.average);
    if (d.certificate != "exact-search") ++byBound;
  }
  EXPECT_GT(byBound, 30);  // the bounds do decide a share of the random cases
}

TEST(Surface2D, ReusedSearchGivesTheSameAnswers) {
  SurfaceOptions o;
  o.slope = 2;
  GraphSurfaceSearch2D search(o);
  Grid g = Grid::uniform2D(12, 35, 1.0, 1.0);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    std::vector<double> v = test::randomValues(seed, g.cells(), 0.0, 1.0);
    const FieldView f{&g, v.data()};
    const SurfaceResult fresh = searchSurface2D(f, o);
    const SurfaceResult& reused = search.run(f);
    EXPECT_EQ(fresh.average, reused.average);
    EXPECT_EQ(fresh.rows, reused.rows);
  }
}

TEST(Surface2D, SlopeFromAngleRoundsDown) {
  EXPECT_EQ(slopeFromAngle(45.0, 1.0, 1.0), 1);
  EXPECT_EQ(slopeFromAngle(0.0, 1.0, 1.0), 0);
  EXPECT_EQ(slopeFromAngle(45.0, 2.0, 1.0), 2);
  EXPECT_EQ(slopeFromAngle(60.0, 1.0, 1.0), 1);   // tan 60 = 1.73
  EXPECT_EQ(slopeFromAngle(30.0, 1.0, 0.25), 2);  // 0.577 * 4 = 2.31
  Grid g = Grid::uniform2D(6, 8, 0.25, 1.0);
  std::vector<double> v = test::randomValues(1, g.cells(), 0.0, 1.0);
  SurfaceOptions o;
  o.maxAngleDeg = 30.0;
  const SurfaceResult r = searchSurface2D(FieldView{&g, v.data()}, o);
  EXPECT_EQ(r.slope, 2);
  EXPECT_NEAR(r.slopeAngleDeg, std::atan(0.5) * 180.0 / M_PI, 1e-12);
  EXPECT_EQ(r.objective, "projected");
}

TEST(Surface2D, ValidateReportsEveryProblemAtOnce) {
  SurfaceOptions o;
  o.slope = -1;
  o.maxAngleDeg = 90.0;
  try {
    o.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("slope=-1"), std::string::npos) << m;
    EXPECT_NE(m.find("max-angle=90"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace liqcrit

namespace liqcrit {
namespace {

// Why arc length is not the default: on a blob of high pressure the projected optimum does not
// depend on K once the surface can reach the blob, while the arc-length optimum keeps growing
// with K (longer zig-zags inside the blob), towards max P.
TEST(Surface2D, ArcLengthRewardsZigZagsProjectedDoesNot) {
  const std::size_t nz = 24, nx = 40;
  Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0);
  std::vector<double> v(g.cells(), 0.5);
  for (std::size_t k = 8; k < 16; ++k) {
    for (std::size_t i = 10; i < 22; ++i) v[k * nx + i] = 1.0;
  }
  const FieldView f{&g, v.data()};
  SurfaceOptions o;
  std::vector<double> projected, arc;
  for (int k : {1, 4, 8}) {
    o.slope = k;
    o.objective = SurfaceObjective::kProjected;
    projected.push_back(searchSurface2D(f, o).average);
    o.objective = SurfaceObjective::kArcLength;
    const SurfaceResult a = searchSurface2D(f, o);
    EXPECT_EQ(a.objective, "arc-length");
    EXPECT_GE(a.iterations, 1);
    arc.push_back(a.average);
  }
  EXPECT_DOUBLE_EQ(projected[0], projected[2]);
  EXPECT_LT(arc[0], arc[1]);
  EXPECT_LT(arc[1], arc[2]);
  EXPECT_GT(arc[2], projected[2] + 0.05);
}

}  // namespace
}  // namespace liqcrit
