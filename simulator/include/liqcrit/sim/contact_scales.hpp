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
  // Stability limit of the explicit integration, dt_max = sqrt(2 m_min / (z k_max)) with the
  // law's k_max (maxStiffness()) and z = kMaxContacts: velocity Verlet is stable for
  // dt omega_max <= 2, and Gershgorin's bound on a grain of mass m with z springs k to grains of
  // its own mass gives omega_max^2 <= 2 z k / m. A chain (z = 2) gives sqrt(m_min / k_max),
  // the limit before the work-precision atlas, which found it too loose in the sheared drained
  // layer (docs/work-precision.md "Stability edge"): at 0.77 of it the grains fly apart, at
  // 0.64 of it (1.11 x this limit) they heat up from the first record and mu_a collapses, at
  // 0.48 of it (0.83 x this limit) the run agrees with finer steps.
  double stabilityLimit = 0.0;
};
// The most contacts one lightest grain has with grains of its own size in 2D (six discs around
// one), the z of stabilityLimit.
inline constexpr double kMaxContacts = 6.0;
// Requires the scene's contact and grain values to be valid.
ContactScales deriveScales(const SceneDef& scene);

}  // namespace liqcrit::sim
