// Every kind of bad input that the reader owns (docs/io.md): one-line InputError messages that
// start with the file path and name the variable, dimension or attribute. Never a crash.
// (Missing or non-positive sigma_n and all-missing frames are the application's to report: the
// reader passes sigma_n through and returns an all-missing frame as it is.)
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io_test_util.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/rng.hpp"
#include "map_writer.hpp"

namespace liqcrit::test {
namespace {

class BadInput : public ::testing::Test {
 protected:
  std::string nc(const std::string& name, const std::string& cdl, const std::string& kind = "nc4") {
    if (!haveTool("ncgen")) return "";
    return ncgen(dir, name, cdl, kind);
  }
  // Opens and reads every frame: a reader may detect damage at open or at read.
  static void openAndReadAll(const std::string& path, const io::ReadOptions& o = {}) {
    auto src = io::openFrames(path, o);
    for (std::size_t t = 0; t < src->frameCount(); ++t) src->read(t);
  }
  std::string validSeries(const std::string& name) {
    const Grid g = Grid::uniform2D(16, 24, 1e-3, 1e-3);
    std::vector<Frame> frames(6);
    for (auto& f : frames) f.values.assign(g.cells(), 1.5e6);
    const std::string path = dir.file(name);
    test::writeMapSeriesNetcdf(path, g, frames);
    return path;
  }
  static void cutInHalf(const std::string& path) {
    std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  }
  TempDir dir;
};

#define NEED_NCGEN() \
  if (!haveTool("ncgen")) GTEST_SKIP() << "ncgen (netcdf-bin) is not installed"

TEST_F(BadInput, MissingFile) {
  const std::string path = dir.file("nope.nc");
  expectMessage(inputErrorOf([&] { io::openFrames(path); }), path, {"no such file"});
  expectMessage(inputErrorOf([&] { io::openFrames(dir.file("")); }), dir.file(""), {"directory"});
}

TEST_F(BadInput, EmptyAndBinaryJunk) {
  const std::string empty = dir.file("empty.nc"), junk = dir.file("junk.nc");
  writeText(empty, "");
  Rng rng(7);
  std::string bytes(3000, '\0');
  for (char& c : bytes) c = static_cast<char>(rng.uniform() * 256.0);
  writeText(junk, bytes);
  expectMessage(inputErrorOf([&] { io::openFrames(empty); }), empty, {"empty"});
  expectMessage(inputErrorOf([&] { io::openFrames(junk); }), junk, {"not a netCDF, HDF5 or CSV"});
}

TEST_F(BadInput, TruncatedClassicNetcdf) {
  NEED_NCGEN();
  const std::string path = nc(
      "classic",
      R"(netcdf c {
dimensions: time = UNLIMITED ; z = 10 ; x = 20 ;
variables: double p(time, z, x) ; double q(z, x) ;
data: p = )" +
          [] {
            std::string s;
            for (int i = 0; i < 3 * 200; ++i) s += (i ? ", " : "") + std::to_string(i);
            return s;
          }() +
          " ; q = 1 ; }\n",
      "nc3");
  cutInHalf(path);
  // netCDF itself would read the missing bytes as zeros; the reader checks the size.
  expectMessage(inputErrorOf([&] { openAndReadAll(path); }), path, {"truncated"});
}

TEST_F(BadInput, TruncatedNetcdf4AndHdf5) {
  const std::string path = validSeries("series.nc");
  cutInHalf(path);
  expectMessage(inputErrorOf([&] { openAndReadAll(path); }), path, {"truncated or corrupt"});
  if (!havePythonModule("h5py")) GTEST_SKIP() << "/usr/bin/python3 lacks h5py";
  ASSERT_EQ(runPython(dir, "make", R"(
import numpy as np, h5py
with h5py.File("plain.h5", "w") as f:
    f.create_dataset("p", data=np.random.default_rng(1).random((50, 30, 40)), chunks=(1, 30, 40),
                     compression="gzip")
)"),
            0);
  const std::string h5 = dir.file("plain.h5");
  cutInHalf(h5);
  io::ReadOptions o;
  o.dims = {"time", "z", "x"};
  expectMessage(inputErrorOf([&] { openAndReadAll(h5, o); }), h5, {"truncated or corrupt"});
}

TEST_F(BadInput, CorruptHeaders) {
  const std::string nc4 = validSeries("a.nc");
  std::string bytes = readBytes(nc4);
  for (std::size_t i = 8; i < 200; ++i) bytes[i] = static_cast<char>(0xA5);
  const std::string bad4 = dir.file("bad4.nc");
  writeText(bad4, bytes);
  expectMessage(inputErrorOf([&] { openAndReadAll(bad4); }), bad4, {"corrupt"});

  const std::string bad3 = dir.file("bad3.nc");
  writeText(bad3, std::string("CDF\x01", 4) + std::string(60, '\xff'));
  expectMessage(inputErrorOf([&] { openAndReadAll(bad3); }), bad3, {"netCDF"});
}

// A CDF5 header written byte by byte: dimensions (name, length; length 0 is the record
// dimension), one double variable p over dimension ids `pDims`, `numrecs` records, and
// `padding` zero bytes of data after the header. A variable's vsize is written as stored
// (wrapped to 64 bits for absurd lengths), its begin right after the header.
std::string cdf5(std::uint64_t numrecs,
                 const std::vector<std::pair<std::string, std::uint64_t>>& dims,
                 const std::vector<std::uint64_t>& pDims, std::size_t padding = 64) {
  auto be = [](std::uint64_t v, int bytes) {
    std::string s;
    for (int b = bytes - 1; b >= 0; --b) s += static_cast<char>((v >> (8 * b)) & 0xff);
    return s;
  };
  auto name = [&](const std::string& n) {
    return be(n.size(), 8) + n + std::string((4 - n.size() % 4) % 4, '\0');
  };
  std::string h = std::string("CDF\x05", 4) + be(numrecs, 8);
  h += be(0x0A, 4) + be(dims.size(), 8);
  for (const auto& [n, len] : dims) h += name(n) + be(len, 8);
  h += be(0, 4) + be(0, 8);  // no global attributes
  h += be(0x0B, 4) + be(1, 8);
  std::uint64_t vsize = 8;
  for (std::uint64_t id : pDims)
    if (dims[id].second != 0) vsize *= dims[id].second;  // wraps, as a careless writer's would
  std::string v = name("p") + be(pDims.size(), 8);
  for (std::uint64_t id : pDims) v += be(id, 8);
  v += be(0, 4) + be(0, 8) + be(6, 4);  // no attributes; NC_DOUBLE
  const std::uint64_t begin = h.size() + v.size() + 16;
  return h + v + be(vsize, 8) + be(begin, 8) + std::string(padding, '\0');
}

// A CDF5 dimension (or record count) of 2^64 - 1 made analyze exit 1 with a C++ message
// ("cannot create std::vector larger than max_size()"), a record count of 2^62 read frames
// past the end of the file as zeros, and 2^63 crashed inside libnetcdf (SIGFPE): the header's
// sizes overflowed 64 bits and the file looked long enough.
TEST_F(BadInput, Cdf5DimensionOf2To64Minus1IsAOneLineError) {
  const std::uint64_t kMax = ~0ull;
  const std::string valid = dir.file("valid.nc");
  writeText(valid, cdf5(0, {{"z", 4}, {"x", 2}}, {0, 1}));
  io::ReadOptions o;
  o.dims = {"z", "x"};
  EXPECT_NO_THROW(openAndReadAll(valid, o));
  const std::pair<const char*, std::string> damaged[] = {
      {"z.nc", cdf5(0, {{"z", kMax}, {"x", 2}}, {0, 1})},
      {"x.nc", cdf5(0, {{"z", 2}, {"x", kMax}}, {0, 1})},
      {"half.nc", cdf5(0, {{"z", 1ull << 63}, {"x", 2}}, {0, 1})},
      {"records.nc", cdf5(kMax, {{"time", 0}, {"z", 2}, {"x", 2}}, {0, 1, 2})},
      {"records62.nc", cdf5(1ull << 62, {{"time", 0}, {"z", 2}, {"x", 2}}, {0, 1, 2})},
  };
  for (const auto& [file, bytes] : damaged) {
    SCOPED_TRACE(file);
    const std::string path = dir.file(file);
    writeText(path, bytes);
    expectMessage(inputErrorOf([&] { openAndReadAll(path); }), path,
                  {"truncated netCDF file", "2^64 or more bytes"});
  }
}

// A CDF5 name length of 2^64 - 1 passed the header check (its padding to 4 bytes wrapped to
// 0), and libnetcdf copied -1 bytes: heap corruption, analyze and validate aborted
// (fuzz_run finding).
TEST_F(BadInput, Cdf5NameLengthOf2To64Minus1IsAOneLineError) {
  std::string bytes = std::string("CDF\x05", 4) + std::string(8, '\0');   // no records
  bytes += std::string("\0\0\0\x0A", 4) + std::string(7, '\0') + "\x01";  // one dimension
  bytes += std::string(8, '\xff') + "grain" + std::string(64, '\0');      // named 2^64 - 1
  const std::string path = dir.file("name.nc");
  writeText(path, bytes);
  expectMessage(inputErrorOf([&] { openAndReadAll(path); }), path,
                {"corrupt or truncated netCDF header"});
}

// A netCDF-4 file with a sparse time dimension of 2^33 frames (11 kB on disk) made the reader
// allocate its time coordinate (64 GiB): std::bad_alloc, exit 1.
TEST_F(BadInput, HugeTimeDimensionIsRefusedBeforeAllocating) {
  if (!havePythonModule("netCDF4")) GTEST_SKIP() << "/usr/bin/python3 lacks netCDF4";
  ASSERT_EQ(runPython(dir, "make", R"(
import netCDF4, numpy as np
ds = netCDF4.Dataset("sparse.nc", "w")
ds.createDimension("time", None); ds.createDimension("z", 2); ds.createDimension("x", 2)
ds.createVariable("time", "f8", ("time",), chunksizes=(1024,))
p = ds.createVariable("p", "f8", ("time", "z", "x"), chunksizes=(1, 2, 2))
p.units = "Pa"; ds.sigma_n = 1.0
p[2**33, :, :] = np.ones((2, 2))
ds.close()
)"),
            0);
  const std::string path = dir.file("sparse.nc");
  expectMessage(inputErrorOf([&] { io::openFrames(path); }), path,
                {"dimension 'time' has length 8589934593", "more than this machine can read"});
}

const char* kTwoMaps = R"(netcdf two {
dimensions: time = 2 ; z = 2 ; x = 2 ;
variables:
  double p_top(time, z, x) ; p_top:long_name = "pressure at the top sensor" ;
  double p_bottom(time, z, x) ; p_bottom:long_name = "pressure at the bottom sensor" ;
  double wall(time) ;
data: p_top = 1, 2, 3, 4, 5, 6, 7, 8 ; p_bottom = 1, 2, 3, 4, 5, 6, 7, 8 ; wall = 1, 2 ;
}
)";

TEST_F(BadInput, UnknownVariableListsCandidates) {
  NEED_NCGEN();
  const std::string path = nc("two", kTwoMaps);
  io::ReadOptions o;
  o.variable = "pressure";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"'pressure'", "p_top(time,z,x)", "p_bottom(time,z,x)"});
}

TEST_F(BadInput, AmbiguousVariableListsBoth) {
  NEED_NCGEN();
  const std::string path = nc("two", kTwoMaps);
  expectMessage(inputErrorOf([&] { io::openFrames(path); }), path,
                {"several", "p_top", "p_bottom", "--var"});
  if (!havePythonModule("h5py")) return;
  ASSERT_EQ(runPython(dir, "make", R"(
import numpy as np, h5py
with h5py.File("two.h5", "w") as f:
    f.create_dataset("a", data=np.zeros((3, 4)))
    f.create_dataset("b/c", data=np.zeros((3, 4)))
)"),
            0);
  expectMessage(inputErrorOf([&] { io::openFrames(dir.file("two.h5")); }), dir.file("two.h5"),
                {"several", "/a[3x4]", "/b/c[3x4]"});
}

TEST_F(BadInput, WrongRank) {
  NEED_NCGEN();
  const std::string path = nc("rank", R"(netcdf r {
dimensions: time = 2 ; a = 1 ; z = 2 ; y = 1 ; x = 2 ;
variables: double wall(time) ; double p5(time, a, z, y, x) ;
data: wall = 1, 2 ; p5 = 1, 2, 3, 4, 5, 6, 7, 8 ;
}
)");
  io::ReadOptions o;
  o.variable = "wall";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"variable 'wall'", "rank 1"});
  o.variable = "p5";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path, {"variable 'p5'", "rank 5"});
  // Nothing qualifies for discovery: the message lists what there is.
  expectMessage(inputErrorOf([&] { io::openFrames(path); }), path,
                {"no variable looks like a pressure map", "wall(time)", "p5(time,a,z,y,x)"});
}

TEST_F(BadInput, UnrecognisedDimensions) {
  NEED_NCGEN();
  const std::string path = nc("dims", R"(netcdf d {
dimensions: sensor = 3 ; x = 2 ;
variables: double p(sensor, x) ;
data: p = 1, 2, 3, 4, 5, 6 ;
}
)");
  io::ReadOptions o;
  o.variable = "p";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"variable 'p'", "dimension 'sensor'", "not recognised"});
  o.dims = {"z", "x", "time"};
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"variable 'p'", "2 dimensions", "3 dimension roles"});
  o.dims = {"z", "w"};
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path, {"'w'"});
  o.dims = {"z", "x"};
  EXPECT_EQ(io::openFrames(path, o)->grid().nz(), 3u);  // explicit roles make it readable
}

TEST_F(BadInput, NonMonotoneCoordinates) {
  NEED_NCGEN();
  const std::string path = nc("mono", R"(netcdf m {
dimensions: z = 2 ; x = 3 ;
variables: double x(x) ; double p(z, x) ;
data: x = 0, 2, 1 ; p = 1, 2, 3, 4, 5, 6 ;
}
)");
  expectMessage(inputErrorOf([&] { io::openFrames(path); }), path,
                {"variable 'p'", "coordinate 'x'", "not strictly monotone", "index 2"});
}

TEST_F(BadInput, EmptyGrid) {
  NEED_NCGEN();
  // netCDF-4 allows several unlimited dimensions; an unwritten one has length 0.
  const std::string path = nc("empty", R"(netcdf e {
dimensions: time = 2 ; z = 3 ; x = UNLIMITED ;
variables: double p(time, z, x) ;
}
)");
  expectMessage(inputErrorOf([&] { io::openFrames(path); }), path,
                {"variable 'p'", "dimension 'x'", "length 0", "empty grid"});
  const std::string noFrames = nc("noframes", R"(netcdf n {
dimensions: time = UNLIMITED ; z = 3 ; x = 2 ;
variables: double p(time, z, x) ;
}
)",
                                  "nc3");
  expectMessage(inputErrorOf([&] { io::openFrames(noFrames); }), noFrames,
                {"dimension 'time'", "no frames"});
  const std::string csv = dir.file("empty.csv");
  writeText(csv, "# only a comment\n\n");
  expectMessage(inputErrorOf([&] { io::openFrames(csv); }), csv, {"empty grid"});
}

TEST_F(BadInput, NonPressureAndBadCoordinateUnits) {
  NEED_NCGEN();
  const std::string path = nc("units", R"(netcdf u {
dimensions: z = 2 ; x = 2 ; time = 1 ; col = 2 ;
variables: double p(z, x) ; p:units = "m/s" ;
  double q(time, z, x) ; double time(time) ; time:units = "fortnights" ;
  double r(z, col) ; double col(col) ; col:units = "degrees_east" ;
data: p = 1, 2, 3, 4 ; q = 1, 2, 3, 4 ; time = 0 ; r = 1, 2, 3, 4 ; col = 0, 1 ;
}
)");
  io::ReadOptions o;
  o.variable = "p";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"variable 'p'", "units 'm/s'", "pressure"});
  o.variable = "q";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"variable 'q'", "'time'", "'fortnights'"});
  o.variable = "r";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"variable 'r'", "'col'", "degrees_east"});
}

TEST_F(BadInput, FrameOutOfRangeAndAllMissingFrame) {
  const std::string path = validSeries("ok.nc");
  auto src = io::openFrames(path);
  expectMessage(inputErrorOf([&] { src->read(6); }), path,
                {"variable 'pore_pressure'", "frame 6", "6 frames"});
  // All-missing frames are returned (the application reports them), not rejected.
  const Grid g = Grid::uniform2D(2, 2, 1.0, 1.0);
  std::vector<Frame> frames(1);
  frames[0].values.assign(g.cells(), kMissing);
  const std::string allMissing = dir.file("nan.nc");
  test::writeMapSeriesNetcdf(allMissing, g, frames);
  EXPECT_EQ(countValid(io::openFrames(allMissing)->read(0).view(g)), 0u);
}

TEST_F(BadInput, BadSigmaNAttribute) {
  NEED_NCGEN();
  const std::string path = nc("sig", R"(netcdf s {
dimensions: z = 2 ; x = 2 ;
variables: double p(z, x) ;
  :sigma_n = "a lot" ;
data: p = 1, 2, 3, 4 ;
}
)");
  expectMessage(inputErrorOf([&] { io::openFrames(path); }), path,
                {"sigma_n", "'a lot'", "not a number"});
}

}  // namespace
}  // namespace liqcrit::test
