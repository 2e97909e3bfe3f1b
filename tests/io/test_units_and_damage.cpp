// Unit conversion tables, and damaged classic netCDF / CSV files: seeded random byte changes
// and cuts must end in a result or an InputError, never a crash or another exception.
// (HDF5-based files are not fuzzed here: random bytes in HDF5 metadata can crash the HDF5
// library itself, see docs/io.md.)
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/rng.hpp"

namespace liqcrit::test {
namespace {

TEST(Units, PressureFactors) {
  EXPECT_EQ(io::pressureUnitFactor("", "w"), 1.0);
  EXPECT_EQ(io::pressureUnitFactor("N m-2", "w"), 1.0);
  EXPECT_EQ(io::pressureUnitFactor(" kPa ", "w"), 1e3);
  EXPECT_EQ(io::pressureUnitFactor("MPa", "w"), 1e6);
  EXPECT_EQ(io::pressureUnitFactor("bar", "w"), 1e5);
  EXPECT_EQ(io::pressureUnitFactor("dbar", "w"), 1e4);
  EXPECT_EQ(io::pressureUnitFactor("atm", "w"), 101325.0);
  EXPECT_NEAR(io::pressureUnitFactor("psi", "w"), 6894.757, 1e-3);
  expectMessage(inputErrorOf([] { io::pressureUnitFactor("degC", "f.nc: variable 'p'"); }),
                "f.nc: variable 'p'", {"'degC'", "pressure unit"});
}

// Command-line times: seconds, or a number and a time unit.
TEST(Units, DurationsTakeUnits) {
  EXPECT_EQ(io::parseDuration("0.02", "--t"), 0.02);
  EXPECT_EQ(io::parseDuration("0.02 s", "--t"), 0.02);
  EXPECT_DOUBLE_EQ(io::parseDuration("20 ms", "--t"), 0.02);
  EXPECT_EQ(io::parseDuration("2min", "--t"), 120.0);
  EXPECT_EQ(io::parseDuration(" 1 h ", "--t"), 3600.0);
  EXPECT_EQ(inputErrorOf([] { io::parseDuration("20 parsecs", "--t"); }),
            "--t '20 parsecs': 'parsecs' is not a time unit (s, ms, us, min, h, d)");
  EXPECT_EQ(inputErrorOf([] { io::parseDuration("soon", "--t"); }),
            "--t 'soon': expected a time in seconds or with a unit ('0.02 s', '20 ms')");
  EXPECT_EQ(inputErrorOf([] { io::parseDuration("1 s since 2020", "--t"); }),
            "--t '1 s since 2020': expected a time in seconds or with a unit ('0.02 s', '20 ms')");
}

TEST(Units, CsvInPsiAndDbar) {
  TempDir dir;
  const std::string a = dir.file("a.csv"), b = dir.file("b.csv");
  writeText(a, "# units: psi\n1,2\n");
  writeText(b, "# units: dbar\n1,2\n");
  EXPECT_NEAR(io::openFrames(a)->read(0).values[1], 2 * 6894.757293168361, 1e-9);
  EXPECT_EQ(io::openFrames(b)->read(0).values[1], 2e4);
}

std::size_t damageAndOpen(const TempDir& dir, const std::string& good, std::uint64_t seed,
                          int rounds) {
  const std::string bytes = readBytes(good);
  Rng rng(seed);
  std::size_t rejected = 0;
  for (int r = 0; r < rounds; ++r) {
    std::string b = bytes;
    const int changes = 1 + static_cast<int>(rng.uniform() * 8);
    for (int c = 0; c < changes; ++c)
      b[static_cast<std::size_t>(rng.uniform() * static_cast<double>(b.size()))] =
          static_cast<char>(rng.uniform() * 256);
    if (rng.uniform() < 0.3)
      b.resize(static_cast<std::size_t>(rng.uniform() * static_cast<double>(b.size())));
    const std::string path = dir.file("damaged");
    writeText(path, b);
    try {
      auto src = io::openFrames(path);
      for (std::size_t t = 0; t < std::min<std::size_t>(src->frameCount(), 4); ++t) src->read(t);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
      ++rejected;
    }
  }
  return rejected;
}

TEST(Damage, ClassicNetcdfNeverCrashes) {
  if (!haveTool("ncgen")) GTEST_SKIP() << "ncgen (netcdf-bin) is not installed";
  TempDir dir;
  const std::string good = ncgen(dir, "good", R"(netcdf g {
dimensions: time = UNLIMITED ; z = 4 ; x = 5 ;
variables: double time(time) ; time:units = "s" ; double x(x) ; x:units = "mm" ;
  short p(time, z, x) ; p:scale_factor = 2. ; p:units = "kPa" ; p:_FillValue = -1s ;
  :sigma_n = 2.4e6 ;
data: time = 0, 1, 2 ; x = 1, 2, 3, 4, 5 ;
  p = 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
      1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
      1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20 ;
}
)",
                                 "nc3");
  const std::size_t rejected = damageAndOpen(dir, good, 2024, 200);
  EXPECT_GT(rejected, 20u);  // damage is noticed, not just survived
}

TEST(Damage, CsvNeverCrashes) {
  TempDir dir;
  const std::string good = dir.file("good.csv");
  writeText(good, "# units: kPa\n# dx: 1 mm\nx0,x1,x2\n1,2,3\n4,,nan\n7,8,9\n");
  damageAndOpen(dir, good, 77, 150);
}

}  // namespace
}  // namespace liqcrit::test
