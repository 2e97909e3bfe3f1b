// The fluid's part of scene validation (scene_fluid.hpp): the scene's [fluid] keys as
// FluidOptions, their problems, and the coupling's stability at a packed porosity.
#include "liqcrit/sim/fluid/scene_fluid.hpp"

#include <algorithm>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/stability.hpp"

namespace liqcrit::sim::fluid {

FluidOptions fluidOptionsFromScene(const SceneDef& scene) {
  const FluidDef& f = scene.fluid;
  FluidOptions o;
  o.model = f.model;
  o.bottom = o.top = f.boundary;
  o.compressibility = f.compressibility;
  o.viscosity = f.viscosity;
  o.storage = f.storage_porosity;
  o.permeability.model =
      f.permeability_carman_kozeny ? PermeabilityModel::kCarmanKozeny : PermeabilityModel::kImposed;
  if (!f.permeability_carman_kozeny) o.permeability.imposed = f.permeability;
  o.permeability.grainDiameter = scene.grains.diameter_mean;
  o.permeability.kozenyConstant = f.kozeny_constant;
  o.cellSize = f.grid_spacing;
  o.lumpedRatioMax = f.lumped_ratio_max;
  o.substeps = f.substeps;
  o.coefficientTolerance = f.coefficient_tolerance;
  o.solver = f.solver;
  o.ambientPressure = f.ambient_pressure;
  o.cavitation = f.cavitation;
  o.cavitationPressure = f.cavitation_pressure;
  return o;
}

bool couplingStable(const SceneDef& scene, const FluidOptions& o, const ContactScales& scales,
                    double porosity, double dtFluid, std::string* message) {
  CouplingCheck check;
  check.dt = dtFluid;
  check.minGrainMass = scales.massMin;
  check.minGrainRadius = 0.5 * scene.grains.diameter_min;
  check.cellSize = o.cellSize;
  check.porosity = std::clamp(porosity, o.porosityMin, o.porosityMax);
  // The top wall's glued grains: walls.grain_diameter, else drawn like the free grains.
  const double wallRadius = 0.5 * (scene.walls.grain_diameter > 0.0 ? scene.walls.grain_diameter
                                                                    : scene.grains.diameter_min);
  check.wallMass = topWallMassBound(scene.grains.density, wallRadius, scene.walls.top_mass_scale);
  try {
    checkStability(o, check);
    return true;
  } catch (const InputError& e) {
    if (message) *message = std::string("scene [fluid]: ") + e.what();
    return false;
  }
}

std::string antiDampedSubsteps(int substeps, const std::string& message) {
  return "fluid.substeps = " + std::to_string(substeps) + ": held fluid forces would be " +
         "anti-damped (" + message + " at 10 x substeps x dt); use fluid.substeps = 1";
}

std::vector<std::string> sceneFluidProblems(const SceneDef& scene, const ContactScales* scales) {
  const FluidOptions o = fluidOptionsFromScene(scene);
  if (o.model == FluidModel::kNone) return {};
  std::vector<std::string> bad = o.problems();
  if (!bad.empty() || !scales) return bad;
  // Before compaction: a dense 2D packing has a porosity of about 0.16-0.2.
  std::string message;
  if (!couplingStable(scene, o, *scales, 0.18, scales->timeStep, &message)) {
    bad.push_back(message);
  } else if (o.substeps > 1 && !couplingStable(scene, o, *scales, 0.18,
                                               10.0 * o.substeps * scales->timeStep, &message)) {
    bad.push_back(antiDampedSubsteps(o.substeps, message));
  }
  return bad;
}

}  // namespace liqcrit::sim::fluid
