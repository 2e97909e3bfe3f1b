// Round trips through the project's own writer: writeMapSeriesNetcdf / MapSeriesWriter, read
// back with openFrames. Seeded random fields with masked cells; non-uniform coordinates.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.hpp"
#include "liqcrit/io/frames.hpp"
#include "map_writer.hpp"
#include "random.hpp"
#include "tolerances.hpp"

namespace liqcrit::test {
namespace {

using test::MapStorage;
using test::MapWriteOptions;

// A 2D grid with uneven z spacing (cells refined near the bottom), x non-periodic.
Grid unevenGrid2D(std::size_t nz, std::size_t nx) {
  Grid g = Grid::uniform2D(nz, nx, 1e-3, 2e-3, false);
  for (std::size_t k = 0; k < nz; ++k)
    g.z.centres[k] = 1e-3 * (static_cast<double>(k) + 0.05 * static_cast<double>(k * k));
  return g;
}

std::vector<Frame> randomFrames(const Grid& g, std::size_t n, std::uint64_t seed, double missing) {
  std::vector<Frame> frames(n);
  for (std::size_t t = 0; t < n; ++t) {
    frames[t].index = t;
    frames[t].time = 0.25 * static_cast<double>(t);
    frames[t].values = randomValues(seed + t, g.cells(), -1e5, 2.5e6, missing);
  }
  return frames;
}

void expectAxisEqual(const Axis& a, const Axis& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.centres[i], b.centres[i]) << i;
  EXPECT_EQ(a.periodic, b.periodic);
}

// Compares values: the same cells missing, others within `rel` (or `abs`).
void expectValues(const std::vector<double>& want, const std::vector<double>& got, double rel,
                  double abs = 0.0) {
  ASSERT_EQ(want.size(), got.size());
  for (std::size_t c = 0; c < want.size(); ++c) {
    ASSERT_EQ(isMissing(want[c]), isMissing(got[c])) << "cell " << c;
    if (isMissing(want[c])) continue;
    if (abs > 0.0) {
      EXPECT_LE(std::abs(want[c] - got[c]), abs) << "cell " << c;
    } else {
      EXPECT_TRUE(relClose(want[c], got[c], rel))
          << "cell " << c << ": " << want[c] << " vs " << got[c];
    }
  }
}

TEST(WriterRoundTrip, TwoDimensionalFloat64IsExact) {
  TempDir dir;
  const Grid g = unevenGrid2D(7, 5);
  std::vector<Frame> frames = randomFrames(g, 4, 11, 0.15);
  for (std::size_t t = 0; t < frames.size(); ++t)
    frames[t].sigmaN = 2.4e6 + 1e3 * static_cast<double>(t);
  const std::string path = dir.file("a.nc");
  MapWriteOptions o;
  o.title = "round trip";
  test::writeMapSeriesNetcdf(path, g, frames, o);

  auto src = io::openFrames(path);
  EXPECT_EQ(src->format(), "netcdf");
  EXPECT_EQ(src->variable(), "pore_pressure");
  ASSERT_EQ(src->frameCount(), 4u);
  EXPECT_EQ(src->grid().rank(), 2);
  expectAxisEqual(src->grid().z, g.z);
  expectAxisEqual(src->grid().x, g.x);
  ASSERT_EQ(src->times().size(), 4u);
  ASSERT_EQ(src->sigmaN().size(), 4u);
  // Read out of order: frames are independent hyperslabs.
  for (std::size_t t : {3u, 0u, 2u, 1u}) {
    const Frame f = src->read(t);
    EXPECT_EQ(f.index, t);
    ASSERT_TRUE(f.time.has_value());
    EXPECT_EQ(*f.time, 0.25 * static_cast<double>(t));
    ASSERT_TRUE(f.sigmaN.has_value());
    EXPECT_EQ(*f.sigmaN, 2.4e6 + 1e3 * static_cast<double>(t));
    expectValues(frames[t].values, f.values, 0.0);
    EXPECT_LT(countValid(f.view(src->grid())), g.cells());  // some cells really are masked
  }
}

TEST(WriterRoundTrip, ThreeDimensionalFloat32WithinFloatRounding) {
  TempDir dir;
  const Grid g = Grid::uniform3D(4, 3, 5, 1e-3, 1.5e-3, 2e-3, true, false);
  const std::vector<Frame> frames = randomFrames(g, 3, 23, 0.1);
  const std::string path = dir.file("b.nc");
  MapWriteOptions o;
  o.storage = MapStorage::kFloat32;
  o.sigmaN = 1.5e6;
  o.deflateLevel = 4;
  test::writeMapSeriesNetcdf(path, g, frames, o);

  auto src = io::openFrames(path);
  ASSERT_EQ(src->grid().rank(), 3);
  expectAxisEqual(src->grid().y, g.y);
  EXPECT_TRUE(src->grid().x.periodic);
  EXPECT_FALSE(src->grid().y.periodic);
  ASSERT_EQ(src->sigmaN().size(), 1u);
  EXPECT_EQ(src->sigmaN()[0], 1.5e6);
  for (std::size_t t = 0; t < frames.size(); ++t) {
    const Frame f = src->read(t);
    EXPECT_EQ(f.sigmaN, 1.5e6);
    expectValues(frames[t].values, f.values, kFloat32Rel);
  }
}

TEST(WriterRoundTrip, Int16PackingWithinHalfAStep) {
  TempDir dir;
  const Grid g = Grid::uniform2D(6, 8, 1e-3, 1e-3);
  const std::vector<Frame> frames = randomFrames(g, 2, 5, 0.2);
  const std::string path = dir.file("c.nc");
  MapWriteOptions o;
  o.storage = MapStorage::kInt16;
  o.units = "kPa";
  test::writeMapSeriesNetcdf(path, g, frames, o);
  double lo = 1e300, hi = -1e300;
  for (const auto& f : frames)
    for (double v : f.values)
      if (!isMissing(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  // 65533 levels over [lo, hi]: rounding error at most half a level (plus float slack).
  const double halfStep = 0.5 * (hi - lo) / 65533.0 * (1.0 + 1e-9);

  auto src = io::openFrames(path);
  for (std::size_t t = 0; t < frames.size(); ++t)
    expectValues(frames[t].values, src->read(t).values, 0.0, halfStep);
}

TEST(WriterRoundTrip, WrittenUnitsAreConvertedBackToPascal) {
  TempDir dir;
  const Grid g = Grid::uniform2D(3, 4, 1.0, 1.0);
  const std::vector<Frame> frames = randomFrames(g, 1, 9, 0.0);
  const std::string path = dir.file("d.nc");
  MapWriteOptions o;
  o.units = "MPa";
  test::writeMapSeriesNetcdf(path, g, frames, o);
  auto src = io::openFrames(path);
  // Dividing by 1e6 then multiplying back: a couple of roundings.
  expectValues(frames[0].values, src->read(0).values, kExactRel);
}

TEST(WriterRoundTrip, PeriodicityOverrideAndFramesWithoutTime) {
  TempDir dir;
  const Grid g = Grid::uniform2D(3, 4, 1.0, 1.0, true);
  std::vector<Frame> frames = randomFrames(g, 2, 3, 0.0);
  for (auto& f : frames) f.time.reset();
  const std::string path = dir.file("e.nc");
  test::writeMapSeriesNetcdf(path, g, frames);
  auto src = io::openFrames(path);
  EXPECT_TRUE(src->grid().x.periodic);
  EXPECT_TRUE(src->times().empty());
  EXPECT_FALSE(src->read(1).time.has_value());
  EXPECT_TRUE(src->sigmaN().empty());
  io::ReadOptions ro;
  ro.periodic = false;
  EXPECT_FALSE(io::openFrames(path, ro)->grid().x.periodic);
}

TEST(WriterRoundTrip, StreamingWriterAndLongSeriesLastFrame) {
  // 2000 frames streamed one at a time; read(1999) reads one hyperslab (the reader never loads
  // the series: see docs/io.md), and its values match.
  TempDir dir;
  const Grid g = Grid::uniform2D(4, 6, 1e-3, 1e-3);
  const std::string path = dir.file("long.nc");
  const std::size_t n = 2000;
  {
    MapWriteOptions o;
    o.deflateLevel = 1;
    test::MapSeriesWriter w(path, g, o);
    std::vector<double> v(g.cells());
    for (std::size_t t = 0; t < n; ++t) {
      for (std::size_t c = 0; c < v.size(); ++c) v[c] = static_cast<double>(t * 100 + c);
      w.append(FieldView{&g, v.data()}, 1e-3 * static_cast<double>(t));
    }
    EXPECT_EQ(w.framesWritten(), n);
    w.close();
  }
  auto src = io::openFrames(path);
  ASSERT_EQ(src->frameCount(), n);
  const Frame last = src->read(n - 1);
  for (std::size_t c = 0; c < g.cells(); ++c)
    EXPECT_EQ(last.values[c], static_cast<double>((n - 1) * 100 + c));
  EXPECT_EQ(*last.time, 1e-3 * static_cast<double>(n - 1));
  EXPECT_EQ(src->read(1000).values[5], 1000.0 * 100 + 5);
}

TEST(WriterRoundTrip, AllMissingFrameIsReturnedNotRejected) {
  TempDir dir;
  const Grid g = Grid::uniform2D(3, 3, 1.0, 1.0);
  std::vector<Frame> frames(2);
  frames[0].values.assign(g.cells(), 1.0);
  frames[1].values.assign(g.cells(), kMissing);
  const std::string path = dir.file("m.nc");
  test::writeMapSeriesNetcdf(path, g, frames);
  auto src = io::openFrames(path);
  EXPECT_EQ(countValid(src->read(1).view(src->grid())), 0u);
  EXPECT_EQ(countValid(src->read(0).view(src->grid())), g.cells());
}

TEST(WriterRoundTrip, InvalidOptionsAreAllReported) {
  TempDir dir;
  MapWriteOptions o;
  o.variable = "";
  o.units = "m/s";
  o.deflateLevel = 12;
  o.sigmaN = -1.0;
  const auto problems = o.validate();
  EXPECT_EQ(problems.size(), 4u);
  const std::string path = dir.file("bad.nc");
  const std::string msg = inputErrorOf(
      [&] { test::writeMapSeriesNetcdf(path, Grid::uniform2D(2, 2, 1.0, 1.0), {}, o); });
  expectMessage(msg, path, {"variable name is empty", "m/s", "deflateLevel 12", "sigmaN"});
  std::vector<Frame> wrong(1);
  wrong[0].values.assign(3, 0.0);
  expectMessage(inputErrorOf([&] {
                  test::writeMapSeriesNetcdf(path, Grid::uniform2D(2, 2, 1.0, 1.0), wrong);
                }),
                path, {"3 values", "4"});
}

}  // namespace
}  // namespace liqcrit::test
