#include "liqcrit/sim/fluid_stage.hpp"

#include "liqcrit/error.hpp"

namespace liqcrit::sim {

std::unique_ptr<FluidCoupling> makeFluidStage(const SceneDef& scene, World&) {
  if (scene.fluid.model == FluidModel::kNone) return nullptr;
  // The pore-fluid models are being connected (issue 5); refuse rather than run dry silently.
  throw InputError(
      "fluid.model: only 'none' runs in this build (the pore-fluid stage is not "
      "connected to the World yet)");
}

}  // namespace liqcrit::sim
