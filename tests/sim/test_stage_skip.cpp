// A scene without a stage pays nothing for it (docs/work-precision.md "What a scene does not
// need"): a dry scene builds no fluid stage, and World::step() never enters the fluid or the
// body-force stage of a scene without them. Under --profile a stage that is never entered keeps
// exactly zero seconds (its timer is never read), so the test reads the profile for "entered or
// not", never for how long; the controls (a fluid, gravity) show that the same entries do fill.
#include <gtest/gtest.h>

#include "dem_support.hpp"
#include "liqcrit/sim/fluid_stage.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

constexpr int kSteps = 200;

double stageSeconds(const World& w, Stage s) {
  return w.profile().seconds[static_cast<std::size_t>(s)];
}

WorldOptions profiled() {
  WorldOptions o;
  o.profile = true;
  return o;
}

TEST(StageSkip, ADrySceneWithoutGravityBuildsNoFluidStageAndNeverEntersIt) {
  SceneDef scene = test::smallLayerScene();
  ASSERT_EQ(scene.fluid.model, FluidModel::kNone);
  ASSERT_EQ(scene.grains.gravity, 0.0);
  ASSERT_TRUE(validate(scene).empty());
  World w(scene, generateLoosePacking(scene), profiled());
  compact(w);
  EXPECT_EQ(makeFluidStage(scene, w), nullptr);
  for (int k = 0; k < kSteps; ++k) w.step();
  EXPECT_GT(w.profile().steps, static_cast<std::uint64_t>(kSteps));
  EXPECT_GT(stageSeconds(w, Stage::kComputeContacts), 0.0);  // the timers run
  EXPECT_EQ(stageSeconds(w, Stage::kFluidForces), 0.0);
  EXPECT_EQ(stageSeconds(w, Stage::kBodyForces), 0.0);
}

TEST(StageSkip, TheControlsEnterTheSameStages) {
  SceneDef scene = test::smallLayerScene();
  scene.grains.gravity = 9.81;
  scene.fluid.model = FluidModel::kGrid;
  scene.fluid.boundary = FluidBoundary::kDrained;
  scene.fluid.permeability_carman_kozeny = false;
  scene.fluid.permeability = 1e-14;
  const std::vector<std::string> problems = validate(scene);
  ASSERT_TRUE(problems.empty()) << problems.front();
  World w(scene, generateLoosePacking(scene), profiled());
  compact(w);
  std::unique_ptr<FluidCoupling> fluid = makeFluidStage(scene, w);
  ASSERT_NE(fluid, nullptr);
  w.setFluidCoupling(std::move(fluid));
  const double before = stageSeconds(w, Stage::kFluidForces);
  EXPECT_EQ(before, 0.0);  // the compaction ran dry
  for (int k = 0; k < kSteps; ++k) w.step();
  EXPECT_GT(stageSeconds(w, Stage::kFluidForces), 0.0);
  EXPECT_GT(stageSeconds(w, Stage::kBodyForces), 0.0);
}

}  // namespace
}  // namespace liqcrit::sim
