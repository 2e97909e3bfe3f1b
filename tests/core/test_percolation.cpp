// Percolation: the complement breadth-first search against the independent winding-number search
// on seeded random 2D grids, and hand-built 3D sheets.
#include <gtest/gtest.h>

#include "liqcrit/percolation.hpp"
#include "liqcrit/rng.hpp"
#include "random.hpp"

namespace liqcrit {
namespace {

TEST(Percolation, SeparationEqualsWindingBandOnRandomGrids) {
  int yes = 0, no = 0;
  for (std::uint64_t seed = 0; seed < 4000; ++seed) {
    Rng rng(seed, 5);
    const std::size_t nz = 1 + rng.below(9), nx = 1 + rng.below(9);
    Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0, rng.below(2) == 0);
    const std::vector<double> v =
        test::randomValues(seed, g.cells(), 0.0, 1.0, rng.below(3) == 0 ? 0.1 : 0.0);
    const FieldView f{&g, v.data()};
    const double sigma = 0.2 + 0.6 * rng.uniform();
    const bool a = percolates(f, sigma).percolates;
    EXPECT_EQ(a, percolatesByWinding2D(f, sigma))
        << "seed " << seed << " nz " << nz << " nx " << nx << (g.x.periodic ? " periodic" : "");
    (a ? yes : no)++;
  }
  EXPECT_GT(yes, 400);
  EXPECT_GT(no, 400);
}

TEST(Percolation, ThreeDSheetWithAndWithoutAHole) {
  Grid g = Grid::uniform3D(5, 4, 6, 1.0, 1.0, 1.0);
  std::vector<double> v(g.cells(), 0.0);
  // A sheet that steps by one row along x: 26-connected, closes in x and y.
  for (std::size_t j = 0; j < 4; ++j)
    for (std::size_t i = 0; i < 6; ++i) v[g.index(1 + (i % 3 == 0 ? 1 : 0), j, i)] = 2.0;
  EXPECT_TRUE(percolates(FieldView{&g, v.data()}, 1.0).percolates);
  // A 6-connected complement path would need a face gap in the stepped sheet; it has none.
  // Punch a hole: one cell of the sheet set below sigma.
  v[g.index(2, 2, 3)] = 0.0;
  EXPECT_FALSE(percolates(FieldView{&g, v.data()}, 1.0).percolates);
  // Masked cells are never in the set.
  v[g.index(2, 2, 3)] = kMissing;
  EXPECT_FALSE(percolates(FieldView{&g, v.data()}, 1.0).percolates);
  // Not periodic in y: a sheet still separates (it meets the side walls).
  g.y.periodic = false;
  v[g.index(2, 2, 3)] = 2.0;
  EXPECT_TRUE(percolates(FieldView{&g, v.data()}, 1.0).percolates);
}

}  // namespace
}  // namespace liqcrit
