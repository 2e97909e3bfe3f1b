// Files written by the tools researchers use: xarray's to_netcdf and h5py (chunked + gzip,
// dimension scales, labels, unlabelled arrays). Made at test time with Debian's
// /usr/bin/python3; skipped with a message when the module is missing (scripts/setup.sh
// installs python3-xarray and python3-h5py, so CI runs them). Values follow a formula both sides
// know: p(t, k, i) = 1000 * (t + 1) + 10 * k + i in the file's units.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.hpp"
#include "liqcrit/io/frames.hpp"
#include "tolerances.hpp"

namespace liqcrit::test {
namespace {

double formula(std::size_t t, std::size_t k, std::size_t i, std::size_t j = 0) {
  return 1000.0 * static_cast<double>(t + 1) + 10.0 * static_cast<double>(k) +
         static_cast<double>(i) + 0.25 * static_cast<double>(j);
}

class Xarray : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!havePythonModule("xarray") || !havePythonModule("netCDF4"))
      GTEST_SKIP() << "/usr/bin/python3 lacks xarray or netCDF4 (Debian python3-xarray, "
                      "python3-netcdf4)";
  }
  TempDir dir;
};

class H5py : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!havePythonModule("h5py")) GTEST_SKIP() << "/usr/bin/python3 lacks h5py (python3-h5py)";
  }
  TempDir dir;
};

TEST_F(Xarray, ToNetcdfWithNanCoordinatesInMmAndKpa) {
  ASSERT_EQ(runPython(dir, "make", R"(
import numpy as np, xarray as xr
t, nz, nx = 3, 5, 7
p = np.array([[[1000.0*(a+1) + 10*k + i for i in range(nx)] for k in range(nz)] for a in range(t)])
p[1, 2, 3] = np.nan
ds = xr.Dataset(
    {"pore_pressure": (("time", "z", "x"), p, {"units": "kPa", "long_name": "pore pressure"}),
     "porosity": (("z", "x"), np.full((nz, nx), 0.4))},
    coords={"time": ("time", [0.0, 0.5, 1.0], {"units": "s"}),
            "z": ("z", np.arange(nz) * 2.0 + 1.0, {"units": "mm"}),
            "x": ("x", np.arange(nx) * 2.0 + 1.0, {"units": "mm"})},
    attrs={"sigma_n": 2.4e6})
ds.to_netcdf("xr.nc")
enc = {"pore_pressure": {"dtype": "int16", "scale_factor": 0.5, "add_offset": 2000.0,
                         "_FillValue": -32768}}
ds.to_netcdf("xr_packed.nc", encoding=enc)
)"),
            0);
  for (const std::string name : {"xr.nc", "xr_packed.nc"}) {
    const std::string path = dir.file(name);
    auto src = io::openFrames(path);
    EXPECT_EQ(src->format(), "netcdf");
    EXPECT_EQ(src->variable(), "pore_pressure");  // porosity is 2-D (z, x) too: not pressure-like
    const Grid& g = src->grid();
    ASSERT_EQ(g.nz(), 5u);
    ASSERT_EQ(g.nx(), 7u);
    EXPECT_TRUE(relClose(g.x.centres[3], 7e-3, kExactRel));
    EXPECT_TRUE(relClose(g.z.spacing(), 2e-3, kExactRel));
    ASSERT_EQ(src->times().size(), 3u);
    EXPECT_EQ(src->times()[2], 1.0);
    ASSERT_EQ(src->sigmaN().size(), 1u);
    EXPECT_EQ(src->sigmaN()[0], 2.4e6);
    for (std::size_t t = 0; t < 3; ++t) {
      const Frame f = src->read(t);
      for (std::size_t k = 0; k < 5; ++k) {
        for (std::size_t i = 0; i < 7; ++i) {
          const double v = f.values[g.index(k, 0, i)];
          if (t == 1 && k == 2 && i == 3) {
            EXPECT_TRUE(isMissing(v));
            continue;
          }
          // Packing at 0.5 kPa steps reproduces these integers exactly.
          EXPECT_TRUE(relClose(v, formula(t, k, i) * 1e3, kExactRel)) << name << " " << t;
        }
      }
    }
  }
}

TEST_F(H5py, ChunkedGzipWithDimensionScales) {
  ASSERT_EQ(runPython(dir, "make", R"(
import numpy as np, h5py
t, nz, nx = 40, 6, 9
p = np.array([[[1000.0*(a+1) + 10*k + i for i in range(nx)] for k in range(nz)] for a in range(t)],
             dtype=np.float32)
p[5, 0, :] = np.nan
with h5py.File("scaled.h5", "w") as f:
    f.attrs["sigma_n"] = 2.4
    f.attrs["sigma_n_units"] = "MPa"
    time = f.create_dataset("time", data=np.arange(t) * 0.01)
    z = f.create_dataset("z", data=np.arange(nz) * 0.5 + 0.25); z.attrs["units"] = "mm"
    x = f.create_dataset("x", data=np.arange(nx) * 0.5 + 0.25); x.attrs["units"] = "mm"
    g = f.create_group("maps")
    d = g.create_dataset("pressure", data=p, chunks=(1, nz, nx), compression="gzip",
                         compression_opts=6, shuffle=True)
    d.attrs["units"] = "kPa"
    for ds, name in ((time, "time"), (z, "z"), (x, "x")):
        ds.make_scale(name)
    d.dims[0].attach_scale(time); d.dims[1].attach_scale(z); d.dims[2].attach_scale(x)
    f.create_dataset("porosity_profile", data=np.zeros(nz))
)"),
            0);
  const std::string path = dir.file("scaled.h5");
  auto src = io::openFrames(path);
  EXPECT_EQ(src->format(), "hdf5");
  EXPECT_EQ(src->variable(), "/maps/pressure");
  ASSERT_EQ(src->frameCount(), 40u);
  const Grid& g = src->grid();
  ASSERT_EQ(g.nz(), 6u);
  ASSERT_EQ(g.nx(), 9u);
  EXPECT_TRUE(relClose(g.x.centres[0], 0.25e-3, kExactRel));
  ASSERT_EQ(src->times().size(), 40u);
  EXPECT_EQ(src->times()[39], 39 * 0.01);
  ASSERT_EQ(src->sigmaN().size(), 1u);
  EXPECT_TRUE(relClose(src->sigmaN()[0], 2.4e6, kExactRel));
  for (std::size_t t : {39u, 5u, 0u}) {
    const Frame f = src->read(t);
    for (std::size_t k = 0; k < 6; ++k) {
      for (std::size_t i = 0; i < 9; ++i) {
        const double v = f.values[g.index(k, 0, i)];
        if (t == 5 && k == 0) {
          EXPECT_TRUE(isMissing(v));
          continue;
        }
        EXPECT_EQ(v, formula(t, k, i) * 1e3);  // float32 holds these integers exactly
      }
    }
  }
}

TEST_F(H5py, UnlabelledNeedsDimsOptionAndRank2DefaultsToZX) {
  ASSERT_EQ(runPython(dir, "make", R"(
import numpy as np, h5py
t, nz, nx = 4, 3, 5
p = np.array([[[1000.0*(a+1) + 10*k + i for i in range(nx)] for k in range(nz)] for a in range(t)])
with h5py.File("bare.h5", "w") as f:
    f.create_dataset("data/p", data=p, chunks=(2, nz, nx), compression="gzip")
    f.create_dataset("data/p0", data=p[0])
    f["data/p"].attrs["_FillValue"] = 1000.0
)"),
            0);
  const std::string path = dir.file("bare.h5");
  io::ReadOptions o;
  o.variable = "data/p";
  expectMessage(inputErrorOf([&] { io::openFrames(path, o); }), path,
                {"/data/p", "unlabelled", "--dims"});
  o.dims = {"time", "z", "x"};
  auto src = io::openFrames(path, o);
  ASSERT_EQ(src->frameCount(), 4u);
  const Grid& g = src->grid();
  EXPECT_EQ(g.x.centres[4], 4.5);  // no coordinates: 1 m cells
  const Frame f = src->read(3);
  EXPECT_EQ(f.values[g.index(2, 0, 4)], formula(3, 2, 4));
  EXPECT_TRUE(isMissing(src->read(0).values[0]));  // 1000 is the _FillValue attribute
  // The same data as (x, z) roles: transposed on read.
  o.dims = {"time", "x", "z"};
  EXPECT_EQ(io::openFrames(path, o)->grid().nx(), 3u);

  io::ReadOptions two;
  two.variable = "/data/p0";
  auto s2 = io::openFrames(path, two);
  EXPECT_EQ(s2->frameCount(), 1u);
  EXPECT_EQ(s2->grid().nz(), 3u);
  EXPECT_EQ(s2->read(0).values[g.index(1, 0, 2)], formula(0, 1, 2));
}

TEST_F(H5py, LabelsDiscoveryAndSiblingCoordinates) {
  ASSERT_EQ(runPython(dir, "make", R"(
import numpy as np, h5py
nz, ny, nx = 3, 2, 4
p = np.array([[[1000.0 + 10*k + i + 0.25*j for i in range(nx)] for j in range(ny)] for k in range(nz)],
             dtype=np.float64)
with h5py.File("labels.h5", "w") as f:
    d = f.create_dataset("pore_pressure", data=(p * 4).astype(np.int32))
    d.attrs["scale_factor"] = 0.25
    d.attrs["units"] = "Pa"
    d.dims[0].label = "z"; d.dims[1].label = "y"; d.dims[2].label = "x"
    f.create_dataset("x", data=np.array([0.0, 0.1, 0.2, 0.3]))
    f.create_dataset("stress_map", data=np.zeros((2, 2)))
)"),
            0);
  const std::string path = dir.file("labels.h5");
  // Two candidates; the one named like pressure wins.
  auto src = io::openFrames(path);
  EXPECT_EQ(src->variable(), "/pore_pressure");
  const Grid& g = src->grid();
  ASSERT_EQ(g.rank(), 3);
  EXPECT_EQ(g.x.centres, (std::vector<double>{0.0, 0.1, 0.2, 0.3}));  // sibling dataset "x"
  EXPECT_EQ(g.y.centres, (std::vector<double>{0.5, 1.5}));
  const Frame f = src->read(0);
  EXPECT_EQ(f.values[g.index(2, 1, 3)], formula(0, 2, 3, 1));
}

TEST_F(H5py, BadHdf5InputsAreNamed) {
  ASSERT_EQ(runPython(dir, "make", R"(
import numpy as np, h5py
with h5py.File("bad.h5", "w") as f:
    f.create_group("grp")
    f.create_dataset("names", data=np.array([b"a", b"b"]))
    d = f.create_dataset("sensors", data=np.zeros((3, 4)))
    d.dims[0].label = "sensor"; d.dims[1].label = "x"
    e = f.create_dataset("wiggly", data=np.zeros((2, 3)))
    x = f.create_dataset("xw", data=np.array([0.0, 2.0, 1.0])); x.make_scale("x")
    e.dims[0].label = "z"; e.dims[1].attach_scale(x)
    f.create_dataset("lzf", data=np.zeros((4, 4)), chunks=(2, 2), compression="lzf")
    k = f.create_dataset("kelvin", data=np.zeros((2, 2))); k.attrs["units"] = "K"
)"),
            0);
  const std::string path = dir.file("bad.h5");
  io::ReadOptions o;
  auto err = [&](const std::string& var) {
    o.variable = var;
    return inputErrorOf([&] { io::openFrames(path, o); });
  };
  expectMessage(err("/grp"), path, {"'/grp'", "not a dataset"});
  expectMessage(err("/names"), path, {"'/names'", "not numeric"});
  expectMessage(err("/nothing"), path, {"no dataset '/nothing'", "/sensors[3x4]"});
  expectMessage(err("/sensors"), path, {"dataset '/sensors'", "dimension 'sensor'"});
  expectMessage(err("/wiggly"), path, {"dataset '/wiggly'", "'x'", "not strictly monotone"});
  expectMessage(err("/lzf"), path, {"dataset '/lzf'", "filter 32000"});
  expectMessage(err("/kelvin"), path, {"dataset '/kelvin'", "units 'K'"});
}

}  // namespace
}  // namespace liqcrit::test
