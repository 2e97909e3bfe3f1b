#include "liqcrit/sim/fluid_stage.hpp"

#include "liqcrit/sim/fluid/world_stage.hpp"

namespace liqcrit::sim {

std::unique_ptr<FluidCoupling> makeFluidStage(const SceneDef& scene, World& world) {
  if (scene.fluid.model == FluidModel::kNone) return nullptr;  // dry: no fluid allocated
  return fluid::makeWorldFluidStage(scene, world);
}

}  // namespace liqcrit::sim
