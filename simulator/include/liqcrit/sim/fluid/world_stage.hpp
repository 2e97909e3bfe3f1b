// The pore fluid as the World's fluid stage (world.hpp FluidCoupling), and its outputs in the
// run file.
//
// Per step (World::step, after the contact forces are gathered, positions at t + dt):
//   deposit   solid fraction and velocity of every grain (free and wall grains; a grain that
//             straddles a wall centre line counts with the part of its disc inside the layer)
//   solve     the chosen model advances P to t + dt (grid: implicit step; lumped: exact update)
//   forces    F_i = -V_i grad P / (1 - Phi) added to the free grains; the top wall feels the
//             fluid on its plate (lx * P of the top row) plus the fluid force on its glued grains
// A dry scene (fluid.model = none) builds no stage and allocates nothing. The stage's files, one
// per concern, are listed in src/fluid/world_fluid_stage.hpp.
#pragma once

#include <memory>

#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim::fluid {

// The scene's fluid options and their checks are the description layer's (scene_fluid.hpp).

// Checks the coupling stability against the world's time step, lightest grain and porosity,
// chooses the model and builds the stage (nullptr for fluid.model = none). `scene` must be
// valid (requireValid): its fluid options are not validated again. Throws InputError.
std::unique_ptr<FluidCoupling> makeWorldFluidStage(const SceneDef& scene, World& world);

}  // namespace liqcrit::sim::fluid
