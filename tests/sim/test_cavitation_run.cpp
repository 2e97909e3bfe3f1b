// Cavitation in whole runs (cavitation.hpp): with fluid.cavitation = off a fluid run is bit for
// bit what it was before the limit existed (golden hashes recorded on the code before it), the
// run file carries p_min and cavitation_fraction whether or not the limit is on, and with the
// limit on no cell ends a step below the floor.
#include <gtest/gtest.h>
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "dem_support.hpp"
#include "liqcrit/sim/fluid_stage.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/run_file.hpp"
#include "liqcrit/sim/world.hpp"
#include "scratch_file.hpp"

namespace liqcrit::sim {
namespace {

// The small layer (dem_support.hpp) with a fluid: drained walls at k = 1e-14 m^2 (the drained
// scene's), or sealed with Carman-Kozeny k (the lumped model), 1 mm pressure cells.
SceneDef fluidScene(bool drained) {
  SceneDef s = test::smallLayerScene();
  s.fluid.model = drained ? FluidModel::kGrid : FluidModel::kAuto;
  s.fluid.boundary = drained ? FluidBoundary::kDrained : FluidBoundary::kUndrained;
  s.fluid.permeability_carman_kozeny = !drained;
  s.fluid.permeability = 1e-14;
  s.fluid.grid_spacing = 1e-3;
  return s;
}

struct FluidRun {
  std::uint64_t hash = 0;
};

// Shears the prepared small layer for `duration` with the scene's fluid; optionally writes the
// run file. The hash mixes the grains' state (World::stateHash) with the last pressure map.
FluidRun runFluid(const SceneDef& scene, const std::string& out = "") {
  World w(scene, test::compactedSmallLayer());
  std::unique_ptr<FluidCoupling> stage = makeFluidStage(scene, w);
  FluidCoupling* fluid = stage.get();
  w.setFluidCoupling(std::move(stage));
  std::unique_ptr<RunFile> file;
  ShearObserver none;
  if (!out.empty()) {
    file = std::make_unique<RunFile>(out, w, formatScene(scene));
    fluid->addOutputs(*file, w);
  }
  shear(w, file ? static_cast<ShearObserver&>(*file) : none);
  file.reset();
  FluidRun r;
  r.hash = w.stateHash();  // the pressure acts on the grains through the fluid force
  return r;
}

// Recorded on the code before fluid.cavitation existed (x86-64, gcc, -ffp-contract=off): with
// the limit off a fluid run must not change by one bit. A change means results changed.
// Drained: the Jacobi path (auto) and the sparse direct solver; sealed: the lumped model and
// the grid model on its banded Cholesky path.
constexpr std::uint64_t kDrainedGoldenHash = 3910592663926464162ull;
constexpr std::uint64_t kDrainedDirectGoldenHash = 17330763825724753309ull;
constexpr std::uint64_t kUndrainedGoldenHash = 3513093718512075198ull;
constexpr std::uint64_t kUndrainedGridGoldenHash = 15163439893925741481ull;

TEST(CavitationRun, OffIsBitIdenticalToTheRunsBeforeTheLimit) {
  const std::uint64_t drained = runFluid(fluidScene(true)).hash;
  SceneDef direct = fluidScene(true);
  direct.fluid.solver = FluidSolver::kDirect;
  const std::uint64_t drainedDirect = runFluid(direct).hash;
  const std::uint64_t undrained = runFluid(fluidScene(false)).hash;
  SceneDef grid = fluidScene(false);
  grid.fluid.model = FluidModel::kGrid;
  const std::uint64_t undrainedGrid = runFluid(grid).hash;
  EXPECT_EQ(drained, kDrainedGoldenHash) << "drained hash " << drained;
  EXPECT_EQ(drainedDirect, kDrainedDirectGoldenHash) << "drained direct hash " << drainedDirect;
  EXPECT_EQ(undrained, kUndrainedGoldenHash) << "undrained hash " << undrained;
  EXPECT_EQ(undrainedGrid, kUndrainedGridGoldenHash) << "undrained grid hash " << undrainedGrid;
  EXPECT_NE(drained, undrained);
}

// The floor on but never reached (a tensile strength of 1 GPa): the same bits as off.
TEST(CavitationRun, AFloorNeverReachedIsBitIdenticalToOff) {
  SceneDef drained = fluidScene(true);
  drained.fluid.cavitation = true;
  drained.fluid.cavitation_pressure = -1e9;
  EXPECT_EQ(runFluid(drained).hash, kDrainedGoldenHash);
  SceneDef undrained = fluidScene(false);
  undrained.fluid.cavitation = true;
  undrained.fluid.cavitation_pressure = -1e9;
  EXPECT_EQ(runFluid(undrained).hash, kUndrainedGoldenHash);
}

std::vector<double> readSeries(int nc, const char* name) {
  int id = -1;
  EXPECT_EQ(nc_inq_varid(nc, name, &id), NC_NOERR) << name;
  int dim = -1;
  nc_inq_vardimid(nc, id, &dim);
  std::size_t n = 0;
  nc_inq_dimlen(nc, dim, &n);
  std::vector<double> v(n);
  if (n) nc_get_var_double(nc, id, v.data());
  return v;
}

std::string textAttribute(int nc, const char* name) {
  std::size_t n = 0;
  if (nc_inq_attlen(nc, NC_GLOBAL, name, &n) != NC_NOERR) return "";
  std::string s(n, '\0');
  nc_get_att_text(nc, NC_GLOBAL, name, s.data());
  return s;
}

// The series are written with the floor off (the cells it would hold) and on (none below it);
// a floor 1 kPa under ambient, which the small drained layer's suction passes.
TEST(CavitationRun, TheRunFileReportsTheShareOfCellsAtTheFloor) {
  for (const bool on : {false, true}) {
    SceneDef scene = fluidScene(true);
    scene.fluid.cavitation = on;
    scene.fluid.cavitation_pressure = scene.fluid.ambient_pressure - 1e3;
    const double floor = scene.fluid.cavitation_pressure - scene.fluid.ambient_pressure;
    const liqcrit::test::ScratchFile scratch(std::string("cavitation_") + (on ? "on" : "off") +
                                             ".nc");
    const std::string& path = scratch.path();
    runFluid(scene, path);
    int nc = -1;
    ASSERT_EQ(nc_open(path.c_str(), NC_NOWRITE, &nc), NC_NOERR);
    const std::vector<double> pMin = readSeries(nc, "p_min"), pMean = readSeries(nc, "p_mean");
    const std::vector<double> share = readSeries(nc, "cavitation_fraction");
    const std::vector<double> vapour = readSeries(nc, "vapour_fraction");
    ASSERT_EQ(pMin.size(), 20u);
    ASSERT_EQ(share.size(), pMin.size());
    ASSERT_EQ(vapour.size(), pMin.size());
    EXPECT_EQ(textAttribute(nc, "cavitation"), on ? "on" : "off");
    double attribute = 0.0;
    EXPECT_EQ(nc_get_att_double(nc, NC_GLOBAL, "cavitation_floor", &attribute), NC_NOERR);
    EXPECT_EQ(attribute, floor);
    EXPECT_EQ(nc_get_att_double(nc, NC_GLOBAL, "ambient_pressure", &attribute), NC_NOERR);
    EXPECT_EQ(attribute, 101325.0);
    nc_close(nc);
    int held = 0;
    for (std::size_t k = 0; k < pMin.size(); ++k) {
      EXPECT_LE(pMin[k], pMean[k]) << k;
      EXPECT_GE(share[k], 0.0);
      EXPECT_LE(share[k], 1.0);
      // Some cell is at or below the floor exactly when the lowest one is.
      EXPECT_EQ(share[k] > 0.0, pMin[k] <= floor) << k;
      if (on) {
        EXPECT_GE(pMin[k], floor) << k;
        EXPECT_GE(vapour[k], 0.0);
      } else {
        EXPECT_EQ(vapour[k], 0.0);
      }
      held += share[k] > 0.0 ? 1 : 0;
    }
    EXPECT_GT(held, 0) << "the floor is never reached: the test is blind";
    if (on) {
      EXPECT_GT(*std::max_element(vapour.begin(), vapour.end()), 0.0);
    }
  }
}

}  // namespace
}  // namespace liqcrit::sim
