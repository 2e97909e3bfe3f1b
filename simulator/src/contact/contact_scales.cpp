// deriveScales (contact_scales.hpp): the law's parameters from the scene's keys, and the
// collision time of two of the lightest grains that sets the time step.
#include "liqcrit/sim/contact_scales.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace liqcrit::sim {

ContactScales deriveScales(const SceneDef& scene) {
  ContactScales c;
  const ContactDef& k = scene.contact;
  c.law.kn = k.stiffness_number * scene.shear.normal_stress;
  c.law.kt = k.stiffness_ratio * c.law.kn;
  c.law.friction = k.friction;
  c.law.zeta = dampingRatioForRestitution(k.restitution);
  c.law.gammaTRatio = k.tangential_damping_ratio;
  c.rollingFriction = k.rolling_friction;
  const double rmin = 0.5 * scene.grains.diameter_min;
  c.massMin = scene.grains.density * std::numbers::pi * rmin * rmin;
  const double omega0 = std::sqrt(c.law.kn / (0.5 * c.massMin));
  c.contactTime = clampedContactPhase(c.law.zeta) / omega0;
  c.timeStep = k.time_step > 0.0 ? k.time_step : c.contactTime / k.steps_per_contact;
  c.stabilityLimit = std::sqrt(c.massMin / std::max(c.law.kn, 3.0 * c.law.kt));
  return c;
}

}  // namespace liqcrit::sim
