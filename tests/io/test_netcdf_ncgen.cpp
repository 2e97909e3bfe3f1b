// netCDF files made by another tool (netcdf-bin's ncgen, from CDL text here): classic and
// netCDF-4, packed short data, _FillValue/missing_value, kPa units, odd dimension names known
// only by `axis` or `standard_name`, decreasing and depth coordinates, groups, sigma_n forms.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.hpp"
#include "liqcrit/io/frames.hpp"
#include "tolerances.hpp"

namespace liqcrit::test {
namespace {

class Ncgen : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!haveTool("ncgen")) GTEST_SKIP() << "ncgen (Debian package netcdf-bin) is not installed";
  }
  TempDir dir;
};

// Classic file, short data packed with scale_factor/add_offset, kPa, a fill value, dimension
// names that mean nothing (recognised through axis attributes), mm and minutes.
const char* kPackedClassic = R"(netcdf packed {
dimensions:
  rec_k = UNLIMITED ; lev_j = 3 ; pos_i = 4 ;
variables:
  double rec_k(rec_k) ; rec_k:axis = "T" ; rec_k:units = "minutes since 2020-01-01" ;
  float lev_j(lev_j) ; lev_j:axis = "Z" ; lev_j:units = "mm" ;
  float pos_i(pos_i) ; pos_i:axis = "X" ; pos_i:units = "cm" ;
  short pp(rec_k, lev_j, pos_i) ;
    pp:scale_factor = 0.5 ; pp:add_offset = 100. ; pp:_FillValue = -999s ; pp:units = "kPa" ;
  :sigma_n = 2.4 ; :sigma_n_units = "MPa" ;
data:
  rec_k = 0, 1.5 ;
  lev_j = 1, 2, 4 ;
  pos_i = 0.5, 1.5, 2.5, 3.5 ;
  pp = 0, 1, 2, 3,   10, 11, 12, 13,   20, 21, -999, 23,
       -2, -4, -6, -8,   -999, -999, -999, -999,   100, 200, 300, 400 ;
}
)";

TEST_F(Ncgen, ClassicPackedShortKpaWithAxisAttributes) {
  for (const std::string kind : {"nc3", "nc6"}) {
    const std::string path = ncgen(dir, "packed_" + kind, kPackedClassic, kind);
    auto src = io::openFrames(path);
    EXPECT_EQ(src->format(), "netcdf");
    EXPECT_EQ(src->variable(), "pp");
    ASSERT_EQ(src->frameCount(), 2u);
    const Grid& g = src->grid();
    ASSERT_EQ(g.nz(), 3u);
    ASSERT_EQ(g.nx(), 4u);
    EXPECT_EQ(g.rank(), 2);
    EXPECT_TRUE(relClose(g.z.centres[2], 4e-3, kFloat32Rel));
    EXPECT_TRUE(relClose(g.x.centres[1], 1.5e-2, kFloat32Rel));
    EXPECT_FALSE(g.x.periodic);  // no `periodic` attribute: bounded
    ASSERT_EQ(src->times().size(), 2u);
    EXPECT_EQ(src->times()[1], 90.0);  // 1.5 minutes since the reference date
    ASSERT_EQ(src->sigmaN().size(), 1u);
    EXPECT_TRUE(relClose(src->sigmaN()[0], 2.4e6, kExactRel));
    const Frame f0 = src->read(0);
    const Frame f1 = src->read(1);
    // value = (stored * 0.5 + 100) kPa
    auto pa = [](double stored) { return (stored * 0.5 + 100.0) * 1e3; };
    EXPECT_EQ(f0.values[0], pa(0));
    EXPECT_EQ(f0.values[g.index(1, 0, 3)], pa(13));
    EXPECT_TRUE(isMissing(f0.values[g.index(2, 0, 2)]));
    EXPECT_EQ(f1.values[g.index(0, 0, 3)], pa(-8));
    EXPECT_EQ(countValid(f1.view(g)), 8u);
    EXPECT_EQ(f1.values[g.index(2, 0, 3)], pa(400));
    EXPECT_EQ(*f1.time, 90.0);
    EXPECT_EQ(*f1.sigmaN, src->sigmaN()[0]);
  }
}

// netCDF-4, 3D (time, z, y, x) float, dimension names recognised through standard_name,
// z given as increasing depth (positive down) so it must be flipped, per-frame sigma_n variable in
// MPa, missing_value, and a second variable (a coordinate-like 2-D field) that is not
// pressure-like.
const char* kNetcdf4Depth = R"(netcdf deep {
dimensions:
  tt = 2 ; dd = 3 ; yy = 2 ; xx = 2 ;
variables:
  double tt(tt) ; tt:standard_name = "time" ; tt:units = "ms" ;
  double dd(dd) ; dd:standard_name = "depth" ; dd:positive = "down" ; dd:units = "m" ;
  double yy(yy) ; yy:standard_name = "projection_y_coordinate" ;
  double xx(xx) ; xx:standard_name = "projection_x_coordinate" ; xx:periodic = "false" ;
  float excess_pressure(tt, dd, yy, xx) ; excess_pressure:missing_value = -1.f ;
    excess_pressure:units = "bar" ;
  float porosity(tt, dd, yy, xx) ; porosity:long_name = "solid fraction" ;
  double sigma_n(tt) ; sigma_n:units = "MPa" ;
data:
  tt = 0, 20 ;
  dd = 0.1, 0.2, 0.3 ;
  yy = 0, 1 ;
  xx = 0, 1 ;
  excess_pressure = 1, 2, 3, 4,  5, 6, 7, 8,  9, 10, 11, -1,
                    13, 14, 15, 16,  17, 18, 19, 20,  21, 22, 23, 24 ;
  porosity = 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5,
             0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5 ;
  sigma_n = 2.4, 2.5 ;
}
)";

TEST_F(Ncgen, Netcdf4DepthFlippedAndPerFrameSigma) {
  const std::string path = ncgen(dir, "deep", kNetcdf4Depth, "nc4");
  auto src = io::openFrames(path);
  EXPECT_EQ(src->variable(), "excess_pressure");  // preferred over porosity by its name
  const Grid& g = src->grid();
  ASSERT_EQ(g.rank(), 3);
  ASSERT_EQ(g.nz(), 3u);
  // Depths 0.1, 0.2, 0.3 (positive down) are heights -0.1, -0.2, -0.3: decreasing, so the axis
  // is flipped and z index 0 is the deepest cell (file index 2).
  EXPECT_EQ(g.z.centres, (std::vector<double>{-0.3, -0.2, -0.1}));
  EXPECT_FALSE(g.x.periodic);
  EXPECT_FALSE(g.y.periodic);  // no `periodic` attribute anywhere: bounded
  ASSERT_EQ(src->times().size(), 2u);
  EXPECT_EQ(src->times()[1], 0.02);
  ASSERT_EQ(src->sigmaN().size(), 2u);
  const Frame f0 = src->read(0), f1 = src->read(1);
  EXPECT_TRUE(relClose(*f1.sigmaN, 2.5e6, kExactRel));
  EXPECT_EQ(f0.values[g.index(2, 0, 0)], 1e5);
  EXPECT_EQ(f0.values[g.index(0, 0, 0)], 9e5);
  EXPECT_EQ(f0.values[g.index(0, 1, 0)], 11e5);
  EXPECT_TRUE(isMissing(f0.values[g.index(0, 1, 1)]));
  EXPECT_EQ(countValid(f0.view(g)), 11u);
  EXPECT_EQ(f1.values[g.index(1, 0, 1)], 18e5);
  // Choosing the other variable explicitly works too.
  io::ReadOptions o;
  o.variable = "porosity";
  EXPECT_EQ(io::openFrames(path, o)->variable(), "porosity");
}

// Height coordinate stored top-first: the reader flips it (and the data) so index 0 is the
// bottom. No time dimension: one frame. No units: Pa. Integer storage; _Unsigned bytes.
const char* kDecreasingZ = R"(netcdf dec {
dimensions:
  z = 3 ; x = 2 ;
variables:
  double z(z) ; z:units = "m" ;
  int p(z, x) ;
  byte q(z, x) ; q:_Unsigned = "true" ; q:units = "kPa" ;
  :sigma_n = "2.4 MPa" ;
data:
  z = 3, 2, 1 ;
  p = 30, 31, 20, 21, 10, 11 ;
  q = -1, 1, 2, 3, 4, 5 ;
}
)";

TEST_F(Ncgen, DecreasingZIsFlippedIntegerAndUnsignedStorage) {
  const std::string path = ncgen(dir, "dec", kDecreasingZ, "nc3");
  io::ReadOptions o;
  o.variable = "p";
  auto src = io::openFrames(path, o);
  const Grid& g = src->grid();
  EXPECT_EQ(g.z.centres, (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(src->times().empty());
  ASSERT_EQ(src->frameCount(), 1u);
  ASSERT_EQ(src->sigmaN().size(), 1u);
  EXPECT_EQ(src->sigmaN()[0], 2.4e6);
  const Frame f = src->read(0);
  EXPECT_EQ(f.values, (std::vector<double>{10, 11, 20, 21, 30, 31}));
  EXPECT_FALSE(f.time.has_value());
  o.variable = "q";
  const Frame q = io::openFrames(path, o)->read(0);
  EXPECT_EQ(q.values[4], 255e3);  // stored -1 as unsigned byte, top row -> last row
  EXPECT_EQ(q.values[0], 4e3);
}

// No coordinate variables: uniform 1 m cells; global sigma_n as a number in Pa; a variable in
// a netCDF-4 group addressed by path.
const char* kGroups = R"(netcdf grp {
dimensions:
  time = 2 ; z = 2 ; x = 3 ;
group: run1 {
  variables:
    double pressure(time, z, x) ; pressure:sigma_n = 5.e5 ;
  data:
    pressure = 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 ;
}
}
)";

TEST_F(Ncgen, GroupVariableAndIndexCoordinates) {
  const std::string path = ncgen(dir, "grp", kGroups, "nc4");
  io::ReadOptions o;
  o.variable = "/run1/pressure";
  auto src = io::openFrames(path, o);
  EXPECT_EQ(src->grid().x.centres, (std::vector<double>{0.5, 1.5, 2.5}));
  EXPECT_EQ(src->grid().z.centres, (std::vector<double>{0.5, 1.5}));
  ASSERT_EQ(src->sigmaN().size(), 1u);
  EXPECT_EQ(src->sigmaN()[0], 5e5);
  EXPECT_EQ(src->read(1).values[5], 12.0);
  EXPECT_TRUE(src->times().empty());
}

// Dimension order (x, z): the frame comes back as [z][x] anyway.
TEST_F(Ncgen, TransposedDimensionOrder) {
  const std::string path = ncgen(dir, "tr", R"(netcdf tr {
dimensions: x = 3 ; z = 2 ;
variables: double p(x, z) ;
data: p = 1, 2, 3, 4, 5, 6 ;
}
)",
                                 "nc3");
  const Frame f = io::openFrames(path)->read(0);
  EXPECT_EQ(f.values, (std::vector<double>{1, 3, 5, 2, 4, 6}));
}

// The simulator's run-file layout (docs/simulator.md "Run file"): a scalar series over `time`
// beside maps over `frame` whose times are in `frame_time`; sigma_n as a global attribute.
TEST_F(Ncgen, RunFileLayoutFramesWithFrameTime) {
  const std::string path = ncgen(dir, "run", R"(netcdf run {
dimensions: time = UNLIMITED ; frame = UNLIMITED ; z = 2 ; x = 3 ;
variables:
  double time(time) ; time:units = "s" ;
  double mu_a(time) ;
  double frame_time(frame) ; frame_time:units = "s" ;
  double x(x) ; x:units = "m" ; double z(z) ; z:units = "m" ;
  float pore_pressure(frame, z, x) ; pore_pressure:units = "Pa" ;
  :sigma_n = 2.4e6 ;
data:
  time = 0, 0.1, 0.2, 0.3 ; mu_a = 0.3, 0.4, 0.5, 0.6 ;
  frame_time = 0.05, 0.25 ;
  x = 0.001, 0.003, 0.005 ; z = 0.001, 0.003 ;
  pore_pressure = 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 ;
}
)",
                                 "nc4");
  auto src = io::openFrames(path);
  EXPECT_EQ(src->variable(), "pore_pressure");
  ASSERT_EQ(src->frameCount(), 2u);
  EXPECT_EQ(src->times(), (std::vector<double>{0.05, 0.25}));
  EXPECT_EQ(src->sigmaN(), (std::vector<double>{2.4e6}));
  EXPECT_EQ(src->read(1).values[0], 7.0);
}

// A scalar sigma_n variable with its own units wins over a global attribute.
TEST_F(Ncgen, ScalarSigmaNVariableWinsOverAttribute) {
  const std::string path = ncgen(dir, "sig", R"(netcdf sig {
dimensions: z = 2 ; x = 2 ;
variables: double p(z, x) ; double sigma_n ; sigma_n:units = "kPa" ;
  :sigma_n = 1. ;
data: p = 1, 2, 3, 4 ; sigma_n = 2400 ;
}
)",
                                 "nc3");
  auto src = io::openFrames(path);
  EXPECT_EQ(src->variable(), "p");
  EXPECT_EQ(src->sigmaN(), (std::vector<double>{2.4e6}));
  EXPECT_EQ(src->read(0).sigmaN, 2.4e6);
}

// A 1-D variable over x whose name mentions time is not taken as the x coordinate.
TEST_F(Ncgen, TimeNamedVariableOverXIsNotACoordinate) {
  const std::string path = ncgen(dir, "arr", R"(netcdf arr {
dimensions: z = 2 ; x = 2 ;
variables: double p(z, x) ; double arrival_time(x) ; arrival_time:units = "s" ;
data: p = 1, 2, 3, 4 ; arrival_time = 5, 3 ;
}
)",
                                 "nc3");
  auto src = io::openFrames(path);
  EXPECT_EQ(src->grid().x.centres, (std::vector<double>{0.5, 1.5}));
  EXPECT_EQ(src->read(0).values, (std::vector<double>{1, 2, 3, 4}));
}

// Periodicity: a map says it wraps around with a `periodic` attribute, on x's coordinate, on
// the pressure variable or global (first found wins); without one it is bounded (walls).
const char* kPeriodic = R"(netcdf per {
dimensions:
  z = 2 ; x = 3 ;
variables:
  double x(x) ; x:units = "m" ;
  double p(z, x) ; p:units = "Pa" ;
  double q(z, x) ; q:units = "Pa" ; q:periodic = "no" ;
  :periodic = "yes" ;
data:
  x = 0.5, 1.5, 2.5 ;
  p = 1, 2, 3, 4, 5, 6 ;
  q = 1, 2, 3, 4, 5, 6 ;
}
)";

TEST_F(Ncgen, PeriodicFromTheGlobalOrVariableAttributeElseBounded) {
  const std::string path = ncgen(dir, "per", kPeriodic, "nc4");
  io::ReadOptions o;
  o.variable = "p";
  EXPECT_TRUE(io::openFrames(path, o)->grid().x.periodic);  // the global attribute
  o.variable = "q";
  EXPECT_FALSE(io::openFrames(path, o)->grid().x.periodic);  // the variable's wins
  o.periodic = true;
  EXPECT_TRUE(io::openFrames(path, o)->grid().x.periodic);  // --periodic wins over both
  const std::string bare = ncgen(dir, "bare",
                                 "netcdf bare {\ndimensions: z = 2 ; x = 2 ;\nvariables:\n"
                                 "  double p(z, x) ; p:units = \"Pa\" ;\ndata:\n"
                                 "  p = 1, 2, 3, 4 ;\n}\n",
                                 "nc3");
  EXPECT_FALSE(io::openFrames(bare)->grid().x.periodic);
}

}  // namespace
}  // namespace liqcrit::test
