// The pore fluid as the World's fluid stage (world.hpp FluidCoupling), and its outputs in the
// run file.
//
// Per step (World::step, after the contact forces are gathered, positions at t + dt):
//   deposit   solid fraction and velocity of every grain (free and wall grains; a grain that
//             straddles a wall centre line counts with the part of its disc inside the layer)
//   solve     the chosen model advances P to t + dt (grid: implicit step; lumped: exact update)
//   forces    F_i = -V_i grad P / (1 - Phi) added to the free grains; the top wall feels the
//             fluid on its plate (lx * P of the top row) plus the fluid force on its glued grains
// A dry scene (fluid.model = none) builds no stage and allocates nothing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "liqcrit/sim/fluid/fluid_options.hpp"
#include "liqcrit/sim/run_file.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim::fluid {

// The fluid options a scene describes (d for Carman-Kozeny = grains.diameter_mean).
FluidOptions fluidOptionsFromScene(const SceneDef& scene);

// The fluid's problems with the scene, named by scene keys: its values (FluidOptions::problems)
// and, when they and the contact scales are valid, the stability of the coupling at the packed
// porosity. sim::validate(SceneDef) includes them, so loadScene reports them with the rest.
std::vector<std::string> sceneFluidProblems(const SceneDef& scene, bool scalesValid);

// Validates, checks the coupling stability against the world's time step and lightest grain,
// chooses the model and builds the stage (nullptr for fluid.model = none). Throws InputError.
std::unique_ptr<FluidCoupling> makeWorldFluidStage(const SceneDef& scene, World& world);

}  // namespace liqcrit::sim::fluid
