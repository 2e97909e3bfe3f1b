// Planar criterion and basic metrics against direct computation on seeded random fields.
#include <gtest/gtest.h>

#include "liqcrit/planar.hpp"
#include "random.hpp"
#include "tolerances.hpp"

namespace liqcrit {
namespace {

using test::kExactRel;
using test::relClose;

TEST(Planar, MatchesDirectComputationOnRandomFields) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Rng shape(seed, 99);
    const std::size_t nz = 1 + shape.below(12), nx = 1 + shape.below(15);
    const bool threeD = seed % 3 == 0;
    const std::size_t ny = threeD ? 1 + shape.below(5) : 1;
    Grid g = threeD ? Grid::uniform3D(nz, ny, nx, 0.002, 0.003, 0.004)
                    : Grid::uniform2D(nz, nx, 0.002, 0.004);
    auto v = test::randomValues(seed, g.cells(), -1e6, 3e6, 0.1);
    FieldView f{&g, v.data()};
    const double sigmaN = 1e6;

    // Direct: nested loops, independent of the library's indexing helpers.
    double total = 0.0, best = kMissing, mx = kMissing;
    std::size_t count = 0, bestRow = 0;
    for (std::size_t k = 0; k < nz; ++k) {
      double rowSum = 0.0;
      std::size_t rowCount = 0;
      for (std::size_t c = 0; c < ny * nx; ++c) {
        const double x = v[k * ny * nx + c];
        if (std::isnan(x)) continue;
        rowSum += x;
        ++rowCount;
        if (std::isnan(mx) || x > mx) mx = x;
      }
      total += rowSum;
      count += rowCount;
      if (rowCount > 0 && (std::isnan(best) || rowSum / static_cast<double>(rowCount) > best)) {
        best = rowSum / static_cast<double>(rowCount);
        bestRow = k;
      }
    }
    const BasicMetrics m = computeBasicMetrics(f);
    const PlanarResult p = computePlanar(f, sigmaN);
    ASSERT_EQ(m.validCells, count);
    if (count == 0) {
      EXPECT_TRUE(std::isnan(m.mean));
      EXPECT_TRUE(std::isnan(p.bestAverage));
      continue;
    }
    EXPECT_TRUE(relClose(m.mean, total / static_cast<double>(count), kExactRel)) << "seed " << seed;
    EXPECT_EQ(m.max, mx);
    EXPECT_EQ(v[g.index(m.maxK, m.maxJ, m.maxI)], mx);
    EXPECT_TRUE(relClose(p.bestAverage, best, kExactRel)) << "seed " << seed;
    EXPECT_EQ(p.bestRow, bestRow);
    EXPECT_EQ(p.liquefied, best >= sigmaN);
    EXPECT_TRUE(relClose(p.margin, (best - sigmaN) / sigmaN, kExactRel));
    // The hierarchy's first link: layer mean <= best plane <= max.
    EXPECT_LE(m.mean, p.bestAverage * (1 + kExactRel) + 1e-9);
    EXPECT_LE(p.bestAverage, m.max);
  }
}

TEST(Planar, IntervalsInterpolateCrossings) {
  // Row centres 0.5, 1.5, 2.5, 3.5; profile 0, 2, 2, 0; threshold 1 -> [1.0, 3.0].
  const std::vector<double> z{0.5, 1.5, 2.5, 3.5};
  auto iv = profileIntervals(z, {0.0, 2.0, 2.0, 0.0}, 1.0);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_DOUBLE_EQ(iv[0].begin, 1.0);
  EXPECT_DOUBLE_EQ(iv[0].end, 3.0);
  // Touching at an endpoint row gives an interval that starts at that row's centre.
  iv = profileIntervals(z, {3.0, 0.0, 0.0, 1.0}, 1.0);
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_DOUBLE_EQ(iv[0].begin, 0.5);
  EXPECT_DOUBLE_EQ(iv[0].end, 0.5 + 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(iv[1].begin, 3.5);
  EXPECT_DOUBLE_EQ(iv[1].end, 3.5);
  // A gap (empty row) splits the profile: no interpolation across it.
  iv = profileIntervals(z, {2.0, kMissing, 2.0, 0.0}, 1.0);
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_DOUBLE_EQ(iv[0].begin, 0.5);
  EXPECT_DOUBLE_EQ(iv[0].end, 0.5);
  EXPECT_DOUBLE_EQ(iv[1].begin, 2.5);
  EXPECT_DOUBLE_EQ(iv[1].end, 3.0);
  // Nothing reaches the threshold.
  EXPECT_TRUE(profileIntervals(z, {0.0, 0.5, 0.9, 0.0}, 1.0).empty());
}

TEST(Planar, EmptyRowIsReportedAndSkipped) {
  Grid g = Grid::uniform2D(3, 2, 1.0, 1.0);
  std::vector<double> v{1.0, 3.0, kMissing, kMissing, 5.0, kMissing};
  const PlanarResult p = computePlanar(FieldView{&g, v.data()}, 4.0);
  EXPECT_EQ(p.rowValid[1], 0u);
  EXPECT_TRUE(std::isnan(p.profile[1]));
  EXPECT_EQ(p.bestRow, 2u);
  EXPECT_DOUBLE_EQ(p.bestAverage, 5.0);
  EXPECT_DOUBLE_EQ(p.bestZ, 2.5);
  EXPECT_TRUE(p.liquefied);
  EXPECT_DOUBLE_EQ(p.margin, 0.25);
}

TEST(Rng, IsDeterministicAndStreamsDiffer) {
  Rng a(42), b(42), c(42, 1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(Rng(42).next(), c.next());
  Rng u(7);
  for (int i = 0; i < 1000; ++i) {
    const double x = u.uniform();
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
}

}  // namespace
}  // namespace liqcrit
