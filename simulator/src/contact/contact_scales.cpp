// deriveScales (contact_scales.hpp): the scene's law with its parameters, and the collision time
// of two of the lightest grains that sets the time step.
#include "liqcrit/sim/contact_scales.hpp"

#include <cmath>
#include <numbers>
#include <variant>

namespace liqcrit::sim {

ContactScales deriveScales(const SceneDef& scene) {
  ContactScales c;
  const ContactDef& k = scene.contact;
  c.law = selectContactLaw(scene);
  const double rmin = 0.5 * scene.grains.diameter_min;
  c.massMin = scene.grains.density * std::numbers::pi * rmin * rmin;
  // Two of the lightest grains: reduced mass m_min / 2.
  c.contactTime =
      std::visit([&](const auto& law) { return law.collisionTime(0.5 * c.massMin); }, c.law);
  c.timeStep = k.time_step > 0.0 ? k.time_step : c.contactTime / k.steps_per_contact;
  const double kMax = std::visit([](const auto& law) { return law.maxStiffness(); }, c.law);
  c.stabilityLimit = std::sqrt(2.0 * c.massMin / (kMaxContacts * kMax));
  return c;
}

}  // namespace liqcrit::sim
