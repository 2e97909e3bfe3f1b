// Coarse-graining along z (liqcrit/coarse_grain.hpp): LENGTH and model against maps filtered by
// hand (wall rows, masked cells, a non-uniform axis), and the fast operator against the slow
// direct reference on seeded random maps, 2D and 3D.
#include <gtest/gtest.h>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/error.hpp"
#include "random.hpp"
#include "tolerances.hpp"

namespace liqcrit {
namespace {

using test::kExactRel;
using test::relClose;

// Hand-filtered values are ratios of small integers: equal up to rounding in a few sums.
constexpr double kHandRel = 1e-12;

void expectField(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (std::isnan(want[i])) {
      EXPECT_TRUE(std::isnan(got[i])) << "cell " << i;
    } else {
      EXPECT_TRUE(relClose(got[i], want[i], kHandRel))
          << "cell " << i << ": " << got[i] << " != " << want[i];
    }
  }
}

std::vector<double> filtered(const CoarseGrain& cg, const Grid& g, const std::vector<double>& v) {
  std::vector<double> out;
  coarseGrain(cg, FieldView{&g, v.data()}, out);
  return out;
}

// 4 rows x 2 columns, dz = 2 mm; column 1 has a masked cell in row 1. [z][x] order.
const double N = kMissing;
const std::vector<double> kSmall = {4,  1,   // row 0 (bottom wall)
                                    8,  N,   // row 1
                                    0,  3,   // row 2
                                    12, 5};  // row 3 (top wall)

TEST(CoarseGrain, LengthTwoCellsIsOneTwoOneWithTruncatedWalls) {
  const Grid g = Grid::uniform2D(4, 2, 0.002, 0.003);
  // Column 0: walls keep weights (1, 1/2) renormalised: (2/3, 1/3); inside 1-2-1.
  // Column 1: the masked cell drops out of its neighbours' sums and stays masked.
  const std::vector<double> want = {16.0 / 3, 1.0,        // (2*4+8)/3; (1)/1
                                    5.0,      N,          // (4+16+0)/4
                                    5.0,      11.0 / 3,   // (8+0+12)/4; (3+2.5)/1.5
                                    8.0,      13.0 / 3};  // (0+24)/3; (1.5+5)/1.5
  expectField(filtered(CoarseGrain::tent(0.004), g, kSmall), want);
}

TEST(CoarseGrain, ModelFoldsTheWallGhostOntoTheBoundaryRow) {
  const Grid g = Grid::uniform2D(4, 2, 0.002, 0.003);
  const std::vector<double> want = {5.0, 1.0,       // 0.75*4+0.25*8; 0.75*1/0.75
                                    5.0, N,         // (4+16+0)/4
                                    5.0, 11.0 / 3,  // (8+0+12)/4; (1.5+1.25)/0.75
                                    9.0, 4.5};      // 0.25*0+0.75*12; 0.75+3.75
  expectField(filtered(CoarseGrain::model(), g, kSmall), want);
}

TEST(CoarseGrain, WiderTentAndOneRowAndNoFilter) {
  // FWHM 6 mm on 2 mm cells: weights 1, 2/3, 1/3 at 0, 1, 2 cells.
  const Grid g = Grid::uniform2D(5, 1, 0.002, 0.002);
  const std::vector<double> spike = {0, 0, 9, 0, 0};
  expectField(filtered(CoarseGrain::tent(0.006), g, spike), {1.5, 2.25, 3.0, 2.25, 1.5});
  // Below one cell spacing the tent reaches no neighbour: the map is unchanged.
  expectField(filtered(CoarseGrain::tent(0.0019), g, spike), spike);
  expectField(filtered(CoarseGrain::none(), g, spike), spike);
  const Grid one = Grid::uniform2D(1, 3, 0.002, 0.002);
  const std::vector<double> row = {1, N, 3};
  expectField(filtered(CoarseGrain::model(), one, row), row);
  expectField(filtered(CoarseGrain::tent(0.01), one, row), row);
}

TEST(CoarseGrain, LengthUsesTheCoordinatesOfANonUniformAxis) {
  Grid g = Grid::uniform2D(3, 1, 0.002, 0.002);
  g.z.centres = {0.001, 0.002, 0.005};
  // FWHM 4 mm: d = 1 mm -> 3/4, d = 3 mm -> 1/4, d = 4 mm -> 0.
  expectField(filtered(CoarseGrain::tent(0.004), g, {0, 4, 100}),
              {3.0 / 1.75, 29.0 / 2.0, 101.0 / 1.25});
}

TEST(CoarseGrain, FiltersInZOnlyAndKeepsLinearProfilesInside) {
  // Variation along x and y only: unchanged (per-column filter). A linear profile in z: its
  // interior rows are unchanged at any cell size (symmetric weights), so LENGTH is a physical
  // length, not a cell count.
  for (double dz : {0.004, 0.002, 0.001}) {
    const std::size_t nz = static_cast<std::size_t>(0.032 / dz + 0.5);
    const Grid g = Grid::uniform3D(nz, 3, 4, dz, 0.002, 0.002);
    std::vector<double> across(g.cells()), linear(g.cells());
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t i = 0; i < 4; ++i) {
          across[g.index(k, j, i)] = 10.0 * static_cast<double>(i) + 100.0 * static_cast<double>(j);
          linear[g.index(k, j, i)] = 1e6 + 3e7 * g.z.centres[k];
        }
    const CoarseGrain cg = CoarseGrain::tent(0.008);
    expectField(filtered(cg, g, across), across);
    const std::vector<double> out = filtered(cg, g, linear);
    const std::size_t reach = static_cast<std::size_t>(0.008 / dz);  // rows the tent reaches
    for (std::size_t k = reach; k + reach < nz; ++k)
      for (std::size_t c = 0; c < g.rowCells(); ++c)
        EXPECT_TRUE(relClose(out[k * g.rowCells() + c], linear[k * g.rowCells() + c], kHandRel))
            << "dz " << dz << " row " << k;
  }
}

TEST(CoarseGrain, FastMatchesTheDirectReferenceOnRandomMaps) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    Rng shape(seed, 21);
    const std::size_t nz = 1 + shape.below(14), nx = 1 + shape.below(9);
    const bool threeD = seed % 3 == 0;
    const std::size_t ny = 1 + shape.below(4);
    const double dz = 0.001 + 0.003 * shape.uniform();
    Grid g =
        threeD ? Grid::uniform3D(nz, ny, nx, dz, 0.002, 0.003) : Grid::uniform2D(nz, nx, dz, 0.002);
    if (seed % 2 == 0)  // non-uniform z
      for (std::size_t k = 1; k < nz; ++k)
        g.z.centres[k] = g.z.centres[k - 1] + dz * (0.3 + 1.4 * shape.uniform());
    const auto v = test::randomValues(seed, g.cells(), -1e6, 3e6, seed % 4 == 1 ? 0.0 : 0.15);
    const FieldView f{&g, v.data()};
    const CoarseGrain kinds[] = {CoarseGrain::none(), CoarseGrain::model(),
                                 CoarseGrain::tent(dz * (0.5 + 6.0 * shape.uniform()))};
    for (const CoarseGrain& cg : kinds) {
      std::vector<double> fast;
      coarseGrain(cg, f, fast);
      const std::vector<double> slow = coarseGrainReference(cg, f);
      ASSERT_EQ(fast.size(), slow.size());
      for (std::size_t i = 0; i < fast.size(); ++i) {
        ASSERT_EQ(std::isnan(fast[i]), std::isnan(v[i])) << "seed " << seed << " cell " << i;
        if (!std::isnan(v[i])) {
          ASSERT_TRUE(relClose(fast[i], slow[i], kExactRel))
              << "seed " << seed << " " << cg.describe() << " cell " << i << ": " << fast[i]
              << " vs " << slow[i];
        }
      }
    }
  }
}

TEST(CoarseGrain, StatesItsScaleAndRefusesABadLength) {
  EXPECT_EQ(CoarseGrain::none().describe(), "none");
  EXPECT_EQ(CoarseGrain::model().describe(), "model (1-2-1 in z, wall rows 3-1)");
  EXPECT_EQ(CoarseGrain::tent(0.004).describe(), "tent in z, FWHM 4 mm");
  EXPECT_EQ(CoarseGrain::tent(0.004).value(), "0.004");
  EXPECT_EQ(CoarseGrain::tent(0.004).method(), "length");
  EXPECT_EQ(CoarseGrain::model().value(), "model");
  EXPECT_THROW(CoarseGrain::tent(-1.0).validate("--coarse-grain"), InputError);
  EXPECT_THROW(CoarseGrain::tent(kMissing).validate("--coarse-grain"), InputError);
  EXPECT_NO_THROW(CoarseGrain::tent(1e-3).validate("--coarse-grain"));
}

}  // namespace
}  // namespace liqcrit
