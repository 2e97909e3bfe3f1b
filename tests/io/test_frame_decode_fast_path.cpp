// The readers' in-place frame path (FrameLayout::storedInOutputOrder + decodeInPlace) against its
// reference, FrameLayout::scatter: which layouts take it, and the same decoded bits for every
// kind of decoder (markers, valid range, packing, units, unsigned) on seeded random values with
// NaN, infinities and signed zeros.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/rng.hpp"
#include "reader_common.hpp"

namespace liqcrit::io::detail {
namespace {

DimSpec dim(const std::string& name, Role role, std::size_t n, bool decreasing = false) {
  DimSpec d;
  d.name = name;
  d.role = role;
  d.length = n;
  if (decreasing) {
    std::vector<double> c(n);
    for (std::size_t i = 0; i < n; ++i) c[i] = static_cast<double>(n - i);
    d.coords = c;
  }
  return d;
}

bool sameBits(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(FrameDecodeFastPath, TakenOnlyWhenStoredOrderIsTheOutputOrder) {
  const ReadOptions o;
  const auto layout = [&](std::vector<DimSpec> d) { return FrameLayout(d, o, "test"); };
  EXPECT_TRUE(layout({dim("z", Role::kZ, 4), dim("x", Role::kX, 5)}).storedInOutputOrder());
  EXPECT_TRUE(layout({dim("t", Role::kTime, 3), dim("z", Role::kZ, 4), dim("x", Role::kX, 5)})
                  .storedInOutputOrder());
  EXPECT_TRUE(layout({dim("t", Role::kTime, 3), dim("z", Role::kZ, 4), dim("y", Role::kY, 2),
                      dim("x", Role::kX, 5)})
                  .storedInOutputOrder());
  // Time last: the hyperslab of one frame still comes back as [z][x] (time is read one value
  // deep), so it is an identity too.
  EXPECT_TRUE(layout({dim("z", Role::kZ, 4), dim("x", Role::kX, 5), dim("t", Role::kTime, 3)})
                  .storedInOutputOrder());
  EXPECT_FALSE(layout({dim("x", Role::kX, 5), dim("z", Role::kZ, 4)}).storedInOutputOrder());
  EXPECT_FALSE(
      layout({dim("t", Role::kTime, 3), dim("z", Role::kZ, 4, true), dim("x", Role::kX, 5)})
          .storedInOutputOrder());
  EXPECT_FALSE(layout({dim("z", Role::kZ, 4), dim("x", Role::kX, 5, true)}).storedInOutputOrder());
  EXPECT_FALSE(layout({dim("z", Role::kZ, 4), dim("x", Role::kX, 5), dim("y", Role::kY, 2)})
                   .storedInOutputOrder());
  // A dimension of length 1 may sit anywhere.
  EXPECT_TRUE(layout({dim("x", Role::kX, 1), dim("z", Role::kZ, 4)}).storedInOutputOrder());
}

std::vector<ValueDecoder> decoders() {
  std::vector<ValueDecoder> d(12);
  d[1].scale = 0.5;
  d[1].offset = -3.0;
  d[1].unitFactor = 1e3;
  d[2].missing = {std::numeric_limits<double>::quiet_NaN()};  // xarray's float _FillValue
  d[3].missing = {9.969209968386869e36, -1.0};
  d[4].validMin = -0.5;
  d[4].validMax = 0.75;
  d[5].unsignedBits = 16;
  d[6].unitFactor = 1e308;  // overflows to infinity: missing
  d[7].missing = {std::numeric_limits<double>::quiet_NaN()};
  d[7].scale = 2.0;
  d[8].validMax = 0.0;
  d[9].missing = {9.969209968386869e36};  // a netCDF variable's default _FillValue
  d[9].scale = 0.25;
  d[10].missing = {-1.0, std::numeric_limits<double>::quiet_NaN(), 9.969209968386869e36};
  d[11].missing = {-1.0, 9.969209968386869e36, 0.0};  // three markers: decode() per value
  return d;
}

TEST(FrameDecodeFastPath, DecodeInPlaceEqualsScatterBitForBit) {
  const ReadOptions o;
  const FrameLayout layout({dim("t", Role::kTime, 2), dim("z", Role::kZ, 7), dim("x", Role::kX, 9)},
                           o, "test");
  ASSERT_TRUE(layout.storedInOutputOrder());
  Rng rng(20261221, 3);
  const std::vector<ValueDecoder> all = decoders();
  int fastDecoders = 0;
  for (std::size_t trial = 0; trial < 200; ++trial) {
    std::vector<double> raw(63);
    for (double& v : raw) {
      const double u = rng.uniform();
      v = 4.0 * rng.uniform() - 2.0;
      if (u < 0.05) v = std::numeric_limits<double>::quiet_NaN();
      if (u >= 0.05 && u < 0.08) v = std::numeric_limits<double>::infinity();
      if (u >= 0.08 && u < 0.1) v = -0.0;
      if (u >= 0.1 && u < 0.12) v = 9.969209968386869e36;
      if (u >= 0.12 && u < 0.14) v = -1.0;
      if (u >= 0.14 && u < 0.16) v = -std::floor(1000.0 * rng.uniform());
    }
    for (std::size_t k = 0; k < all.size(); ++k) {
      const ValueDecoder& dec = all[k];
      if (trial == 0 && dec.branchFree()) ++fastDecoders;
      std::vector<double> reference;
      layout.scatter(raw.data(), dec, reference);
      std::vector<double> fast = raw;
      FrameLayout::decodeInPlace(dec, fast);
      ASSERT_EQ(fast.size(), reference.size());
      for (std::size_t c = 0; c < raw.size(); ++c)
        ASSERT_TRUE(sameBits(fast[c], reference[c]))
            << "trial " << trial << " decoder " << k << " cell " << c << ": raw " << raw[c]
            << " fast " << fast[c] << " reference " << reference[c];
    }
  }
  // Both branches of decodeInPlace ran: the branch-free loop and decode() per value.
  EXPECT_GE(fastDecoders, 4);
  EXPECT_LT(fastDecoders, static_cast<int>(all.size()));
}

}  // namespace
}  // namespace liqcrit::io::detail
