// Threads are not a precision knob (docs/work-precision.md "Threads"): a run with the grid
// pore fluid reaches a bit-identical state for one and two threads, so the thread count changes
// only the cost. The dry case is Determinism.SameSeedGivesBitIdenticalStateForAnyThreadCount;
// this one adds the fluid stage (serial) between the threaded contact and integration loops.
// The control: a different fluid compressibility changes the hash (the hash sees the fluid).
#include <gtest/gtest.h>

#include <cstdint>

#include "dem_support.hpp"
#include "liqcrit/sim/fluid_stage.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

constexpr int kSteps = 300;

SceneDef fluidLayer(double compressibility) {
  SceneDef scene = test::smallLayerScene();
  scene.fluid.model = FluidModel::kGrid;
  scene.fluid.boundary = FluidBoundary::kDrained;
  scene.fluid.permeability_carman_kozeny = false;
  scene.fluid.permeability = 1e-14;
  scene.fluid.compressibility = compressibility;
  return scene;
}

std::uint64_t hashAfterSteps(const SceneDef& scene, int threads) {
  const Packing& prepared = test::compactedSmallLayer();
  WorldOptions o;
  o.threads = threads;
  o.parallelMinItems = 0;  // the threaded loops even on this small layer
  World w(scene, prepared, o);
  w.setFluidCoupling(makeFluidStage(scene, w));
  for (int k = 0; k < kSteps; ++k) w.step();
  return w.stateHash();
}

TEST(ThreadsFluid, OneAndTwoThreadsGiveTheSameStateWithTheGridFluid) {
  const SceneDef scene = fluidLayer(4.5e-10);
  ASSERT_TRUE(validate(scene).empty()) << validate(scene).front();
  EXPECT_EQ(hashAfterSteps(scene, 1), hashAfterSteps(scene, 2));
  EXPECT_NE(hashAfterSteps(scene, 1), hashAfterSteps(fluidLayer(1e-9), 1));
}

}  // namespace
}  // namespace liqcrit::sim
