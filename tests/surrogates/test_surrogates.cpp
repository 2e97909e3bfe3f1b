// The surrogate maps against direct computations: the phase surrogate keeps every row mean and
// every (cross-)spectrum and equals a direct-DFT reference; IAAFT keeps every row's values and
// flags a surrogate that is a shift of the map; masked cells come back in place; the row shifts
// draw as validate always did.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surrogates/surrogates.hpp"
#include "tolerances.hpp"

namespace liqcrit::surrogates {
namespace {

using Complex = std::complex<double>;
constexpr double kTwoPi = 6.283185307179586;

std::vector<double> gaussianMap(std::uint64_t seed, std::size_t nz, std::size_t nx) {
  Rng rng(seed, 7);
  std::vector<double> v(nz * nx);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i)
      v[k * nx + i] = 3.0 + static_cast<double>(k) + rng.normal() + 0.5 * std::sin(0.3 * double(i));
  return v;
}

// The direct DFT of row k at wavenumber m.
Complex dft(const std::vector<double>& v, std::size_t nx, std::size_t k, std::size_t m) {
  Complex c = 0;
  for (std::size_t i = 0; i < nx; ++i)
    c += v[k * nx + i] * std::polar(1.0, -kTwoPi * double(m * i % nx) / double(nx));
  return c;
}

class PhaseSurrogate : public ::testing::TestWithParam<std::size_t> {};

TEST_P(PhaseSurrogate, KeepsRowMeansAndEveryCrossSpectrum) {
  const std::size_t nz = 6, nx = GetParam();
  const std::vector<double> x = gaussianMap(nx, nz, nx);
  SurrogateMaker maker(nz, nx, {Method::kPhase});
  Rng rng(11, 1);
  std::vector<double> s;
  for (int draw = 0; draw < 3; ++draw) {
    maker.make(x.data(), rng, s);
    for (std::size_t k = 0; k < nz; ++k) {
      double mx = 0, ms = 0;
      for (std::size_t i = 0; i < nx; ++i) mx += x[k * nx + i], ms += s[k * nx + i];
      EXPECT_TRUE(test::relClose(mx / double(nx), ms / double(nx), test::kExactRel)) << k;
    }
    // Power spectra (a = b) and cross-spectra X_a conj(X_b), at every wavenumber, to round-off
    // relative to the row's largest power.
    for (std::size_t a = 0; a < nz; ++a)
      for (std::size_t b = 0; b < nz; ++b) {
        double scale = 0;
        for (std::size_t m = 0; m < nx; ++m)
          scale = std::max(scale, std::abs(dft(x, nx, a, m) * std::conj(dft(x, nx, b, m))));
        for (std::size_t m = 0; m < nx; ++m) {
          const Complex cx = dft(x, nx, a, m) * std::conj(dft(x, nx, b, m));
          const Complex cs = dft(s, nx, a, m) * std::conj(dft(s, nx, b, m));
          EXPECT_LE(std::abs(cx - cs), 1e-12 * scale) << a << " " << b << " m " << m;
        }
      }
    // The surrogate is not the map (nx > 2 randomises something).
    double diff = 0;
    for (std::size_t c = 0; c < x.size(); ++c) diff = std::max(diff, std::abs(x[c] - s[c]));
    EXPECT_GT(diff, 1e-3);
  }
}

TEST_P(PhaseSurrogate, EqualsTheDirectDftReference) {
  const std::size_t nz = 5, nx = GetParam();
  std::vector<double> x = gaussianMap(100 + nx, nz, nx);
  x[3] = kMissing, x[nx + 1] = kMissing;  // two masked cells
  SurrogateMaker maker(nz, nx, {Method::kPhase});
  Rng a(3, 9), b(3, 9);
  std::vector<double> fast;
  for (int draw = 0; draw < 3; ++draw) {
    maker.make(x.data(), a, fast);
    const std::vector<double> slow = phaseSurrogateReference(x, nz, nx, b);
    for (std::size_t c = 0; c < x.size(); ++c) {
      if (std::isnan(x[c])) {
        EXPECT_TRUE(std::isnan(fast[c]) && std::isnan(slow[c])) << c;  // the mask comes back
        continue;
      }
      EXPECT_NEAR(fast[c], slow[c], 1e-12 * 10) << c;
    }
  }
  EXPECT_EQ(a.next(), b.next());  // the same draws
}

INSTANTIATE_TEST_SUITE_P(EvenAndOdd, PhaseSurrogate, ::testing::Values(16, 17, 34));

TEST(PhaseSurrogate, MaskedRowsKeepTheirFilledMean) {
  // The policy: masked cells hold the row's valid mean during the transform. The row's full
  // mean (valid mean x valid cells + valid mean x masked cells) is then kept, so the valid
  // cells of the surrogate sum to valid mean x nx - the surrogate's values at the masked cells.
  const std::size_t nz = 3, nx = 12;
  std::vector<double> x = gaussianMap(5, nz, nx);
  x[nx + 4] = kMissing;
  double valid = 0;
  for (std::size_t i = 0; i < nx; ++i)
    if (i != 4) valid += x[nx + i];
  SurrogateMaker maker(nz, nx, {Method::kPhase});
  Rng rng(1);
  std::vector<double> s;
  maker.make(x.data(), rng, s);
  EXPECT_TRUE(std::isnan(s[nx + 4]));
  double sum = 0;
  for (std::size_t i = 0; i < nx; ++i)
    if (i != 4) sum += s[nx + i];
  // The missing term: the filled map's surrogate value at cell 4 (recomputed with the filled map).
  std::vector<double> filled = x;
  filled[nx + 4] = valid / double(nx - 1);
  Rng again(1);
  std::vector<double> sf;
  maker.make(filled.data(), again, sf);
  EXPECT_NEAR(sum + sf[nx + 4], valid / double(nx - 1) * double(nx), 1e-10);
}

TEST(ShuffleRows, DrawsOneShiftPerRowInOrder) {
  // validate's row-shuffle null before the library: shifted[k][(i + shift) % nx] = row k[i],
  // with one below(nx) per row.
  const std::size_t nz = 4, nx = 9;
  const std::vector<double> x = gaussianMap(2, nz, nx);
  SurrogateMaker maker(nz, nx, {Method::kShuffleRows});
  Rng a(1, 0x73687566), b(1, 0x73687566);
  std::vector<double> s, ref(nz * nx);
  for (int draw = 0; draw < 5; ++draw) {
    maker.make(x.data(), a, s);
    for (std::size_t k = 0; k < nz; ++k) {
      const std::size_t shift = b.below(nx);
      for (std::size_t i = 0; i < nx; ++i) ref[k * nx + (i + shift) % nx] = x[k * nx + i];
    }
    EXPECT_EQ(s, ref);
  }
}

TEST(Iaaft, KeepsEveryRowsValuesAndApproximatesTheSpectra) {
  const std::size_t nz = 6, nx = 34;
  const std::vector<double> x = gaussianMap(8, nz, nx);
  SurrogateMaker maker(nz, nx, {Method::kIaaft});
  Rng rng(4);
  std::vector<double> s;
  const Draw d = maker.make(x.data(), rng, s);
  EXPECT_FALSE(d.collapsed);
  EXPECT_GT(d.iterations, 0);
  for (std::size_t k = 0; k < nz; ++k) {
    std::vector<double> a(x.begin() + long(k * nx), x.begin() + long((k + 1) * nx));
    std::vector<double> b(s.begin() + long(k * nx), s.begin() + long((k + 1) * nx));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << k;  // the same values, exactly
    // Power within 20% of the original's total at every wavenumber (IAAFT matches approximately).
    double total = 0;
    for (std::size_t m = 1; m < nx; ++m) total += std::norm(dft(x, nx, k, m));
    for (std::size_t m = 1; m < nx; ++m)
      EXPECT_LE(std::abs(std::norm(dft(s, nx, k, m)) - std::norm(dft(x, nx, k, m))), 0.2 * total);
  }
}

TEST(Iaaft, FlagsASurrogateThatIsAShift) {
  // With nx = 2 nothing can be randomised: the surrogate is the map itself, a shift by 0.
  const std::vector<double> x = {1, 2, 5, 3, 4, 0};
  SurrogateMaker maker(3, 2, {Method::kIaaft});
  Rng rng(1);
  std::vector<double> s;
  EXPECT_TRUE(maker.make(x.data(), rng, s).collapsed);
  EXPECT_EQ(s, x);
}

TEST(Iaaft, FlagsAPureSinusoidThatConvergesToAShift) {
  // Rows c_k + a_k cos(2 pi i / nx): the start (a phase-shifted cosine) rank-ordered onto the
  // row's own values is the row shifted by a whole number of cells, which the spectral step
  // keeps: the surrogate is a circular shift of the map.
  const std::size_t nz = 3, nx = 16;
  std::vector<double> x(nz * nx);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i)
      x[k * nx + i] = double(k) + (1.0 + double(k)) * std::cos(kTwoPi * double(i) / double(nx));
  SurrogateMaker maker(nz, nx, {Method::kIaaft});
  Rng rng(6);
  std::vector<double> s;
  for (int draw = 0; draw < 5; ++draw) EXPECT_TRUE(maker.make(x.data(), rng, s).collapsed) << draw;
}

TEST(CircularShift, HandValues) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 9};        // 2 rows of 4
  const std::vector<double> shifted = {4, 1, 2, 3, 9, 5, 6, 7};  // both rows by 1
  const std::vector<double> mixed = {4, 1, 2, 3, 6, 7, 9, 5};    // rows by different shifts
  EXPECT_TRUE(isCircularShift(shifted, x, 2, 4, 1e-12));
  EXPECT_TRUE(isCircularShift(x, x, 2, 4, 1e-12));
  EXPECT_FALSE(isCircularShift(mixed, x, 2, 4, 1e-12));
  std::vector<double> near = shifted;
  near[0] += 1e-8;
  EXPECT_TRUE(isCircularShift(near, x, 2, 4, 1e-6));
  EXPECT_FALSE(isCircularShift(near, x, 2, 4, 1e-12));
}

TEST(Methods, NamesRoundTripAndBadNamesAreRefused) {
  for (Method m : {Method::kShuffleRows, Method::kPhase, Method::kIaaft})
    EXPECT_EQ(methodOf(nameOf(m)), m);
  try {
    methodOf("fourier", "--null");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--null fourier: expected shuffle-rows, phase or iaaft");
  }
}

}  // namespace
}  // namespace liqcrit::surrogates
