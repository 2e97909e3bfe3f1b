// The factory that turns a scene's [fluid] section into the World's fluid stage.
// fluid.model = none gives no stage (nullptr); the pore-fluid models (simulator/src/fluid/)
// connect here. Called once after compaction, when the packing is saturated at P = 0.
#pragma once

#include <memory>

#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {

std::unique_ptr<FluidCoupling> makeFluidStage(const SceneDef& scene, World& world);

}  // namespace liqcrit::sim
