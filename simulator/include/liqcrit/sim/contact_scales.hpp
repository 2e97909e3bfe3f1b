// The contact scales a scene implies (stiffnesses, damping, the lightest grain, the collision
// time and the time step), derived from the description alone. The description layer
// (scene validation) reads them to check the time step and the fluid coupling before any
// engine exists; the World reads the same values when it is built.
#pragma once

#include "liqcrit/sim/contact_laws.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim {

// Contact scales derived from a scene (all per unit depth).
struct ContactScales {
  AnyContactLaw law;         // the law the scene runs, with its parameters (contact_laws.hpp)
  double massMin = 0.0;      // lightest free grain (kg/m)
  double contactTime = 0.0;  // t_c of a collision of two lightest grains (s), the law's
  double timeStep = 0.0;     // dt used (s)
  // Stability limit of the explicit integration, dt_max = sqrt(m_min / k_max) with the law's
  // k_max (maxStiffness()): 2 / omega at the band edge omega = 2 sqrt(k/m) of a chain of the
  // lightest grains.
  double stabilityLimit = 0.0;
};
// Requires the scene's contact and grain values to be valid.
ContactScales deriveScales(const SceneDef& scene);

}  // namespace liqcrit::sim
