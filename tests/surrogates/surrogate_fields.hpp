// The structureless fields of the surrogate tests (Gaussian, stationary along x, rows
// independent or AR(1) down the layer), the embedded meandering band, the rejection rate of the
// excess test and the binomial interval it is judged by.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "liqcrit/field.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surrogates/surrogates.hpp"

namespace liqcrit::surrogates::test {

constexpr std::size_t kNz = 12, kNx = 34;
constexpr double kSigmaN = 1.0, kTolerance = 0.04;
constexpr double kFieldSd = 0.1, kFieldMean = 0.5;  // in sigma_n
constexpr int kSurrogates = 19;                     // p = rank / 20 reaches 0.05

// A Gaussian field of mean kFieldMean and standard deviation kFieldSd, stationary along x:
// rows independent (rho = 0) or an AR(1) process down the rows with correlation rho.
inline std::vector<double> gaussianField(Rng& rng, double rho) {
  std::vector<double> v(kNz * kNx);
  for (std::size_t i = 0; i < kNx; ++i) {
    double e = rng.normal();
    for (std::size_t k = 0; k < kNz; ++k) {
      if (k > 0) e = rho * e + std::sqrt(1 - rho * rho) * rng.normal();
      v[k * kNx + i] = e;
    }
  }
  for (double& x : v) x = kFieldMean + kFieldSd * x;
  return v;
}

// Adds `amplitude` (in field standard deviations) along a connected meandering path, one cell
// per column: z(i) = 6 + round(3 sin(2 pi i / nx)); successive columns differ by at most one
// row, so the K = 1 surface can follow it.
inline void embedBand(std::vector<double>& v, double amplitude) {
  for (std::size_t i = 0; i < kNx; ++i) {
    const long z = 6 + std::lround(3 * std::sin(6.283185307179586 * double(i) / double(kNx)));
    v[static_cast<std::size_t>(z) * kNx + i] += amplitude * kFieldSd;
  }
}

// The share of `fields` maps with p <= 0.05.
inline double rejectionRate(Method method, int fields, double rho, double band,
                            std::uint64_t seed) {
  const Grid g = Grid::uniform2D(kNz, kNx, 1.0, 1.0);
  ExcessTester tester(g, {method});
  Rng fieldRng(seed, 0x6669656c64), nullRng(seed, 0x6e756c6c);
  int rejected = 0;
  for (int f = 0; f < fields; ++f) {
    std::vector<double> v = gaussianField(fieldRng, rho);
    if (band > 0) embedBand(v, band);
    rejected += tester.test(v.data(), kSigmaN, kTolerance, kSurrogates, nullRng).pValue <= 0.05;
  }
  return rejected / double(fields);
}

// The central 95% interval of a binomial(n, p) share: the 2.5% and 97.5% quantiles of the count.
inline std::pair<double, double> binomialInterval(int n, double p) {
  double cdf = 0;
  int lo = -1, hi = -1;
  for (int k = 0; k <= n; ++k) {
    cdf += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                    k * std::log(p) + (n - k) * std::log1p(-p));
    if (lo < 0 && cdf >= 0.025) lo = k;
    if (hi < 0 && cdf >= 0.975) hi = k;
  }
  return {lo / double(n), hi / double(n)};
}

}  // namespace liqcrit::surrogates::test
