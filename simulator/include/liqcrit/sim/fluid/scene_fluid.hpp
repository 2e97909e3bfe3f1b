// The fluid's part of scene validation: the options a scene describes and every problem with
// them, named by scene keys. This is the check the fluid module hands the description layer
// (sim::validate(SceneDef) calls it): it depends only on the description types (SceneDef,
// FluidOptions, ContactScales), never on the engine. A scene that passes is the only place the
// fluid options are validated; the stage built from it (world_stage.hpp) trusts them.
#pragma once

#include <string>
#include <vector>

#include "liqcrit/sim/contact_scales.hpp"
#include "liqcrit/sim/fluid/fluid_options.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim::fluid {

// The fluid options a scene describes (d for Carman-Kozeny = grains.diameter_mean).
FluidOptions fluidOptionsFromScene(const SceneDef& scene);

// The fluid's problems with the scene: its values (FluidOptions::problems) and, when they are
// valid and `scales` is given (the contact values are valid), the stability of the coupling at
// a packed porosity. Empty for fluid.model = none.
std::vector<std::string> sceneFluidProblems(const SceneDef& scene, const ContactScales* scales);

// Coupling stability (stability.hpp) at the scene's lightest grain and `porosity`, with fluid
// step dtFluid; on failure `message` (if given) gets the one-line reason, prefixed
// "scene [fluid]: ". `o` must be valid.
bool couplingStable(const SceneDef& scene, const FluidOptions& o, const ContactScales& scales,
                    double porosity, double dtFluid, std::string* message);

// The message for held fluid forces (fluid.substeps = N > 1) that fail the check at 10 N dt.
std::string antiDampedSubsteps(int substeps, const std::string& message);

}  // namespace liqcrit::sim::fluid
