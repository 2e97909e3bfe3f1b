// The excess test (ExcessTester): rank and p-value against its own surrogate excesses, the
// determinism of a seed, the calibration of the phase null on structureless Gaussian fields
// (the share of p <= 0.05 inside its binomial 95% interval), the row-shuffle null's bias on
// vertically correlated fields, and the power against an embedded meandering band. The measured
// rates are printed; docs/validation.md quotes them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "liqcrit/field.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surrogates/surrogates.hpp"
#include "surrogate_fields.hpp"

namespace liqcrit::surrogates {
namespace {

using namespace test;  // NOLINT: the fields and rates of surrogate_fields.hpp

TEST(ExcessTest, RankAndPValueFromItsOwnSurrogates) {
  const Grid g = Grid::uniform2D(kNz, kNx, 1.0, 1.0);
  Rng fieldRng(3);
  std::vector<double> v = gaussianField(fieldRng, 0.0);
  ExcessTester tester(g, {Method::kPhase});
  Rng a(5), b(5);
  const ExcessTest t = tester.test(v.data(), kSigmaN, kTolerance, 39, a);
  ASSERT_EQ(t.surrogateExcess.size(), 39u);
  std::size_t above = 0;
  double mean = 0;
  for (double e : t.surrogateExcess) above += e >= t.excess, mean += e / 39;
  EXPECT_EQ(t.rank, 1 + above);
  EXPECT_DOUBLE_EQ(t.pValue, (1.0 + static_cast<double>(above)) / 40.0);
  EXPECT_NEAR(t.mean, mean, 1e-12);
  EXPECT_LE(t.q05, t.q50);
  EXPECT_LE(t.q50, t.q95);
  EXPECT_DOUBLE_EQ(t.excess, (t.surface - t.plane) / kSigmaN);
  EXPECT_GE(t.excess, 0.0);  // a plane is one of the surfaces
  // The same seed, the same result.
  const ExcessTest u = tester.test(v.data(), kSigmaN, kTolerance, 39, b);
  EXPECT_EQ(u.surrogateExcess, t.surrogateExcess);
  EXPECT_EQ(u.rank, t.rank);
}

TEST(ExcessTest, PhaseNullIsCalibratedOnStructurelessFields) {
  // 4000 fields each of independent and of vertically correlated rows (rho = 0.7): under the
  // null, the map and its 19 surrogates are exchangeable, so P(p <= 0.05) = 1/20.
  const int fields = 4000;
  const auto [lo, hi] = binomialInterval(fields, 0.05);
  for (double rho : {0.0, 0.7}) {
    const double rate = rejectionRate(Method::kPhase, fields, rho, 0.0, 1);
    std::printf(
        "phase null, rho %.1f: %d fields, share p <= 0.05 = %.4f (binomial 95%% %.4f-%.4f)\n", rho,
        fields, rate, lo, hi);
    EXPECT_GE(rate, lo) << rho;
    EXPECT_LE(rate, hi) << rho;
  }
}

TEST(ExcessTest, RowShuffleNullIsBiasedWhereRowsAreCorrelated) {
  // Independent rows: the row shifts are exchangeable with the map, so the null is calibrated.
  // Correlated rows (rho = 0.7): the shifts destroy the vertical correlation that the real
  // map's surface rides on, and the rejection rate moves out of its interval (docs/validation.md).
  const int fields = 400;
  const auto [lo, hi] = binomialInterval(fields, 0.05);
  const double iid = rejectionRate(Method::kShuffleRows, fields, 0.0, 0.0, 2);
  const double correlated = rejectionRate(Method::kShuffleRows, fields, 0.7, 0.0, 2);
  std::printf(
      "shuffle-rows null: %d fields, share p <= 0.05 = %.4f (rho 0), %.4f (rho 0.7); "
      "binomial 95%% %.4f-%.4f\n",
      fields, iid, correlated, lo, hi);
  EXPECT_GE(iid, lo);
  EXPECT_LE(iid, hi);
  EXPECT_TRUE(correlated < lo || correlated > hi) << correlated;
}

TEST(ExcessTest, PhaseNullDetectsAMeanderingBand) {
  // A connected band along a meander (embedBand) of 1 and 2 field standard deviations, on
  // independent rows, 400 fields each. Measured (docs/validation.md): power 0.34 at 1 sd, 0.995 at
  // 2 sd (1.0 with rho = 0.7 rows), IAAFT 0.985 at 2 sd; the floors are well under them.
  const int fields = 400;
  const double weak = rejectionRate(Method::kPhase, fields, 0.0, 1.0, 3);
  const double strong = rejectionRate(Method::kPhase, fields, 0.0, 2.0, 3);
  const double strongCorrelated = rejectionRate(Method::kPhase, fields, 0.7, 2.0, 3);
  const double iaaft = rejectionRate(Method::kIaaft, fields, 0.0, 2.0, 3);
  std::printf(
      "phase null, meandering band: %d fields, share p <= 0.05 = %.4f (1 sd), %.4f "
      "(2 sd), %.4f (2 sd, rho 0.7); iaaft, 2 sd: %.4f\n",
      fields, weak, strong, strongCorrelated, iaaft);
  EXPECT_GE(weak, 0.15);
  EXPECT_GE(strong, 0.8);
  EXPECT_GE(strongCorrelated, 0.8);
  EXPECT_GE(iaaft, 0.8);
}

}  // namespace
}  // namespace liqcrit::surrogates
