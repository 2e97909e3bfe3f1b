// The size of the IAAFT null on structureless fields (slow: about 25 s; ctest -L slow): the
// share of p <= 0.05 on 1000 Gaussian fields with independent rows and 1000 with rows
// correlated down the layer. Measured 0.034 and 0.017 (docs/validation.md): conservative; the
// test checks it is not above the binomial 95% interval around 0.05 (never anti-conservative).
#include <gtest/gtest.h>

#include <cstdio>

#include "surrogate_fields.hpp"

namespace liqcrit::surrogates {
namespace {

TEST(IaaftSize, NotAntiConservativeOnStructurelessFields) {
  const int fields = 1000;
  const auto [lo, hi] = test::binomialInterval(fields, 0.05);
  for (double rho : {0.0, 0.7}) {
    const double rate = test::rejectionRate(Method::kIaaft, fields, rho, 0.0, 1);
    std::printf(
        "iaaft null, rho %.1f: %d fields, share p <= 0.05 = %.4f (binomial 95%% %.4f-%.4f)\n", rho,
        fields, rate, lo, hi);
    EXPECT_LE(rate, hi) << rho;
  }
}

}  // namespace
}  // namespace liqcrit::surrogates
