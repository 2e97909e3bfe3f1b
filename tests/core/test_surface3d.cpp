// 3D graph surfaces by minimum cut against exhaustive enumeration on tiny tori (and boxes with
// walls), every max-flow backend, with and without the column pre-flow; K = 0 against the planar
// profile; the hierarchy and the 3D bounds; the decision.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "liqcrit/error.hpp"
#include "liqcrit/planar.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surface3d.hpp"
#include "random.hpp"
#include "tolerances.hpp"

namespace liqcrit {
namespace {

using test::kExactRel;
using test::relClose;

struct Case3D {
  Grid grid;
  std::vector<double> values;
  SurfaceOptions options;
  std::string label;
};

Case3D randomCase(std::uint64_t seed, bool integerValues) {
  Rng rng(seed, 13);
  Case3D c;
  for (;;) {
    const std::size_t nz = 1 + rng.below(4), ny = 1 + rng.below(3), nx = 1 + rng.below(4);
    if (std::pow(static_cast<double>(nz), static_cast<double>(nx * ny)) > 3e4) continue;
    c.grid = Grid::uniform3D(nz, ny, nx, 1.0, 1.0, 1.0, rng.below(3) != 0, rng.below(3) != 0);
    break;
  }
  c.options.slope = static_cast<int>(rng.below(3));
  c.options.slopeY = static_cast<int>(rng.below(3));
  c.values =
      test::randomValues(seed * 7 + 3, c.grid.cells(), -1.0, 1.0, rng.below(4) == 0 ? 0.1 : 0.0);
  if (integerValues) {
    for (auto& v : c.values) {
      if (!isMissing(v)) v = std::floor(v * 2.0);
    }
  }
  c.options.mask = rng.below(2) == 0 ? MaskPolicy::kImpassable : MaskPolicy::kFillRowMean;
  c.label = "seed " + std::to_string(seed) + " " + std::to_string(c.grid.nz()) + "x" +
            std::to_string(c.grid.ny()) + "x" + std::to_string(c.grid.nx()) + " K " +
            std::to_string(c.options.slope) + "," + std::to_string(*c.options.slopeY) +
            (c.grid.x.periodic ? " px" : "") + (c.grid.y.periodic ? " py" : "");
  return c;
}

void check(const Case3D& c, const MinCutOptions& m) {
  const FieldView f{&c.grid, c.values.data()};
  const SurfaceResult oracle = searchSurface3DExhaustive(f, c.options);
  const SurfaceResult cut = searchSurface3D(f, c.options, m);
  const std::string label =
      c.label + " " + cut.algorithm + (m.columnPreflow ? " pre-flow" : " plain");
  ASSERT_EQ(cut.admissible, oracle.admissible) << label;
  if (!oracle.admissible) return;
  EXPECT_TRUE(relClose(cut.average, oracle.average, kExactRel))
      << label << ": " << cut.average << " vs " << oracle.average;
  EXPECT_EQ(cut.rows, oracle.rows) << label << " (lowest optimal surface)";
}

TEST(Surface3D, MinCutMatchesExhaustiveOnTinyTori) {
  for (std::uint64_t seed = 0; seed < 1500; ++seed) check(randomCase(seed, false), {});
}

TEST(Surface3D, MinCutGivesTheLowestOptimalSurfaceUnderTies) {
  for (std::uint64_t seed = 0; seed < 1000; ++seed) check(randomCase(seed + 50000, true), {});
}

TEST(Surface3D, EveryBackendAgrees) {
  for (MaxFlowBackend b :
       {MaxFlowBackend::kNative, MaxFlowBackend::kLemonPreflow,
        MaxFlowBackend::kBoostBoykovKolmogorov, MaxFlowBackend::kBoostPushRelabel}) {
    for (bool pre : {false, true}) {
      for (std::uint64_t seed = 0; seed < 150; ++seed)
        check(randomCase(seed + 90000, seed % 2 == 0), MinCutOptions{b, pre});
    }
  }
}

TEST(Surface3D, SlopeZeroIsThePlanarProfileAndHierarchyHolds) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Grid g = Grid::uniform3D(6 + seed % 5, 4 + seed % 3, 5 + seed % 4, 1.0, 1.0, 1.0);
    std::vector<double> v = test::randomValues(seed + 1, g.cells(), 0.0, 1.0);
    const FieldView f{&g, v.data()};
    SurfaceOptions o;
    o.slope = 0;
    const SurfaceResult s0 = searchSurface3D(f, o);
    const PlanarResult pl = computePlanar(f, 0.5);
    EXPECT_EQ(s0.average, pl.bestAverage);  // same cells summed in the same order
    const SurfaceBounds b = surfaceBounds(f, o);
    double prev = s0.average;
    for (int k = 1; k <= 3; ++k) {
      o.slope = k;
      const SurfaceResult s = searchSurface3D(f, o);
      EXPECT_LE(prev, s.average);
      const SurfaceBounds bk = surfaceBounds(f, o);
      EXPECT_LE(bk.invariantLower, s.average * (1 + kExactRel));
      EXPECT_GE(bk.decoupledUpper, s.average * (1 - kExactRel));
      prev = s.average;
    }
    EXPECT_LE(b.layerMean, b.planarBest);
    EXPECT_LE(prev, b.columnMaxMean);
  }
}

TEST(Surface3D, DecisionAgreesWithTheExactCut) {
  int exact = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Rng rng(seed, 17);
    Grid g = Grid::uniform3D(3 + rng.below(5), 2 + rng.below(4), 2 + rng.below(4), 1.0, 1.0, 1.0);
    std::vector<double> v = test::randomValues(seed + 4, g.cells(), 0.0, 1.0);
    const FieldView f{&g, v.data()};
    SurfaceOptions o;
    o.slope = 1;
    const SurfaceResult s = searchSurface3D(f, o);
    const double sigma = s.average * (0.97 + 0.06 * rng.uniform());
    const Decision d = decide3D(f, sigma, o);
    EXPECT_TRUE(d.decided);
    EXPECT_EQ(d.liquefied, s.average >= sigma) << "seed " << seed << " " << d.certificate;
    if (d.certificate == "exact-search") ++exact;
  }
  EXPECT_GT(exact, 5);
}

// A sinuous high-pressure sheet z = zc(x, y), 3 cells thick, 1.2 sigma inside, 0.5 sigma outside,
// climbing at most one row per cell along x and y: a K = 1 surface stays inside it everywhere,
// no plane does.
TEST(Surface3D, SinuousSheetLiquefiesOnASurfaceButNotOnAPlane) {
  const double sigma = 2e4;
  const std::size_t nz = 24, ny = 32, nx = 32;
  Grid g = Grid::uniform3D(nz, ny, nx, 1.0, 1.0, 1.0);
  std::vector<double> v(g.cells());
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const double zc = 12.0 + 4.5 * std::sin(2.0 * M_PI * static_cast<double>(i) / nx) *
                                     std::cos(2.0 * M_PI * static_cast<double>(j) / ny);
        v[g.index(k, j, i)] =
            std::abs(static_cast<double>(k) - zc) <= 1.5 ? 1.2 * sigma : 0.5 * sigma;
      }
    }
  }
  const FieldView f{&g, v.data()};
  EXPECT_FALSE(computePlanar(f, sigma).liquefied);
  SurfaceOptions o;
  o.slope = 1;
  const SurfaceResult s = searchSurface3D(f, o);
  ASSERT_TRUE(s.admissible);
  EXPECT_DOUBLE_EQ(s.average, 1.2 * sigma);
  const Decision d = decide3D(f, sigma, o);
  EXPECT_TRUE(d.liquefied);
  o.slope = 0;
  EXPECT_FALSE(decide3D(f, sigma, o).liquefied);
}

TEST(Surface3D, ArcLengthIsRejectedIn3D) {
  Grid g = Grid::uniform3D(2, 2, 2, 1.0, 1.0, 1.0);
  std::vector<double> v(8, 1.0);
  SurfaceOptions o;
  o.objective = SurfaceObjective::kArcLength;
  EXPECT_THROW(searchSurface3D(FieldView{&g, v.data()}, o), InputError);
}

}  // namespace
}  // namespace liqcrit
