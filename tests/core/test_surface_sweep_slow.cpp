// Long sweeps (label `slow`): many more seeded random cases than the unit tests, larger grids,
// for the 2D search (against enumeration and the per-start reference) and the 3D cut (against
// enumeration, and against LEMON's Preflow on medium grids).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "liqcrit/rng.hpp"
#include "liqcrit/surface3d.hpp"
#include "random.hpp"
#include "tolerances.hpp"

namespace liqcrit {
namespace {

using test::kExactRel;
using test::relClose;

TEST(SurfaceSweep, TwoDimensionalAgainstEnumeration) {
  for (std::uint64_t seed = 0; seed < 20000; ++seed) {
    Rng rng(seed, 21);
    const std::size_t nz = 1 + rng.below(7), nx = 1 + rng.below(8);
    const int k = static_cast<int>(rng.below(4));
    if (static_cast<double>(nz) * std::pow(std::min<double>(2.0 * k + 1, static_cast<double>(nz)),
                                           static_cast<double>(nx) - 1.0) >
        2e5)
      continue;
    Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0, rng.below(2) == 0);
    std::vector<double> v =
        test::randomValues(seed + 3, g.cells(), -1.0, 1.0, rng.below(3) == 0 ? 0.2 : 0.0);
    if (rng.below(2) == 0) {
      for (auto& x : v) {
        if (!isMissing(x)) x = std::round(3.0 * x);
      }
    }
    SurfaceOptions o;
    o.slope = k;
    o.mask = static_cast<MaskPolicy>(rng.below(3));
    const FieldView f{&g, v.data()};
    const SurfaceResult e = searchSurface2DExhaustive(f, o);
    const SurfaceResult s = searchSurface2D(f, o);
    ASSERT_EQ(s.admissible, e.admissible) << seed;
    if (!e.admissible) continue;
    ASSERT_TRUE(relClose(s.average, e.average, kExactRel)) << seed;
    ASSERT_EQ(s.rows, e.rows) << seed;
  }
}

TEST(SurfaceSweep, TwoDimensionalAgainstReferenceOnLargerGrids) {
  for (std::uint64_t seed = 0; seed < 1500; ++seed) {
    Rng rng(seed, 22);
    const std::size_t nz = 2 + rng.below(120), nx = 2 + rng.below(120);
    Grid g = Grid::uniform2D(nz, nx, 1.0, 1.0, rng.below(5) != 0);
    std::vector<double> v =
        test::randomValues(seed + 5, g.cells(), 0.0, 1.0, rng.below(4) == 0 ? 0.02 : 0.0);
    SurfaceOptions o;
    o.slope = static_cast<int>(rng.below(6));
    const FieldView f{&g, v.data()};
    const SurfaceResult r = searchSurface2DReference(f, o);
    const SurfaceResult s = searchSurface2D(f, o);
    ASSERT_EQ(s.admissible, r.admissible) << seed;
    if (!r.admissible) continue;
    ASSERT_TRUE(relClose(s.average, r.average, kExactRel)) << seed;
    ASSERT_EQ(s.rows, r.rows) << seed;
  }
}

TEST(SurfaceSweep, ThreeDimensionalAgainstEnumeration) {
  for (std::uint64_t seed = 0; seed < 6000; ++seed) {
    Rng rng(seed, 23);
    const std::size_t nz = 1 + rng.below(5), ny = 1 + rng.below(3), nx = 1 + rng.below(4);
    if (std::pow(static_cast<double>(nz), static_cast<double>(nx * ny)) > 2e5) continue;
    Grid g = Grid::uniform3D(nz, ny, nx, 1.0, 1.0, 1.0, rng.below(3) != 0, rng.below(3) != 0);
    std::vector<double> v =
        test::randomValues(seed + 9, g.cells(), -1.0, 1.0, rng.below(4) == 0 ? 0.1 : 0.0);
    SurfaceOptions o;
    o.slope = static_cast<int>(rng.below(3));
    o.slopeY = static_cast<int>(rng.below(3));
    const FieldView f{&g, v.data()};
    const SurfaceResult e = searchSurface3DExhaustive(f, o);
    const SurfaceResult s = searchSurface3D(f, o);
    ASSERT_EQ(s.admissible, e.admissible) << seed;
    if (!e.admissible) continue;
    ASSERT_TRUE(relClose(s.average, e.average, kExactRel)) << seed;
    ASSERT_EQ(s.rows, e.rows) << seed;
  }
}

TEST(SurfaceSweep, ThreeDimensionalNativeAgainstLemonOnMediumGrids) {
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Rng rng(seed, 24);
    Grid g = Grid::uniform3D(4 + rng.below(16), 3 + rng.below(14), 3 + rng.below(14), 1.0, 1.0, 1.0,
                             rng.below(4) != 0, rng.below(4) != 0);
    std::vector<double> v = test::randomValues(seed + 11, g.cells(), 0.0, 1.0);
    SurfaceOptions o;
    o.slope = static_cast<int>(rng.below(3));
    const FieldView f{&g, v.data()};
    const SurfaceResult a = searchSurface3D(f, o);
    const SurfaceResult b =
        searchSurface3D(f, o, MinCutOptions{MaxFlowBackend::kLemonPreflow, false});
    ASSERT_TRUE(relClose(a.average, b.average, kExactRel)) << seed;
    ASSERT_EQ(a.rows, b.rows) << seed;
  }
}

}  // namespace
}  // namespace liqcrit
