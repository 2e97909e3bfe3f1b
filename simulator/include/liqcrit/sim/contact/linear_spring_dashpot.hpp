// Linear spring-dashpot contact with a Cundall-Strack tangential spring and Coulomb limit
// (contact.law = linear, the default).
// This is the exemplar pair law: copy its layout (equation, units, reference, then a small
// value type with the members contact_law.hpp lists) for a new law.
//
// For a pair i, j in the contact frame of contact_law.hpp (normal n from i to j, tangent t,
// overlap delta > 0, lever arms l_i, l_j, relative velocities v_n, v_t):
//
//   f_n = max(0, k_n delta + gamma_n v_n)                       normal, repulsive only
//   f_t: the tangential spring of cundall_strack.hpp with k_t, gamma_t = r_gamma gamma_n, mu
//   F_i = -f_n n + f_t t,  F_j = -F_i,  torque_i = l_i f_t,  torque_j = l_j f_t
//
// Units (per unit depth, see scene_def.hpp): k in N/m^2, gamma in N s/m^2, forces in N/m.
// gamma_n = 2 zeta sqrt(m* k_n) with m* = m_i m_j / (m_i + m_j) (m* = m_i against a wall grain),
// and zeta set by contact.restitution through the collision with the force clamped at zero.
// From the scene: k_n = contact.stiffness_number * shear.normal_stress,
// k_t = contact.stiffness_ratio * k_n, mu = contact.friction (walls.friction between a free grain
// and a glued one: the pair's constant, set at each neighbour rebuild),
// r_gamma = contact.tangential_damping_ratio.
// References: Cundall & Strack 1979 (Geotechnique 29, 47); Schwager & Poeschel 2007 (Phys Rev E
// 75, 051304) for the collision with the force clamped at zero, used for the damping below.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "liqcrit/sim/contact/cundall_strack.hpp"
#include "liqcrit/sim/contact_law.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim {

// Analytic single-collision results for m* x'' + c x' + k x = 0 with the force clamped at zero
// (the contact ends when k x + c x' first reaches 0), zeta = c / (2 sqrt(m* k)) < 1.
// omega0 * t_c = [pi - atan2(2 zeta sqrt(1 - zeta^2), 1 - 2 zeta^2)] / sqrt(1 - zeta^2).
inline double clampedContactPhase(double zeta) {
  const double s = std::sqrt(1.0 - zeta * zeta);
  return (std::numbers::pi - std::atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta)) / s;
}
// e = -v_out / v_in. The velocity at separation is x'(t_c) = -v0 exp(-zeta omega0 t_c).
inline double clampedRestitution(double zeta) {
  return std::exp(-zeta * clampedContactPhase(zeta));
}
// Inverse of clampedRestitution, by bisection (e is monotone decreasing in zeta on [0, 1)).
// Defined for e in [clampedRestitution(0.999), 1].
inline double dampingRatioForRestitution(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 0.999;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (clampedRestitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct LinearSpringDashpot {
  static constexpr std::string_view kName = "linear";
  double kn = 0.0;           // N/m^2
  double kt = 0.0;           // N/m^2
  double friction = 0.0;     // mu_p
  double zeta = 0.0;         // normal damping ratio
  double gammaTRatio = 0.0;  // gamma_t / gamma_n

  struct PairState {
    double xi = 0.0;  // tangential spring elongation (m)
    bool operator==(const PairState& o) const { return xi == o.xi; }
  };
  struct PairConstants {
    double gammaN = 0.0;    // normal damping of this pair (N s/m^2)
    double friction = 0.0;  // mu of this pair: contact.friction, or walls.friction at a wall
  };

  // Without rolling resistance (with it, RollingSpringDashpot runs).
  static bool selectedBy(const ContactDef& c) {
    return c.law == kName && !(c.rolling_friction > 0.0);
  }
  static void check(const ContactDef& c, std::vector<std::string>& problems) {
    const double eMin = clampedRestitution(0.999);
    if (!(c.restitution >= eMin && c.restitution <= 1.0))
      problems.push_back("contact.restitution = " + shownValue(c.restitution) +
                         ": must lie in [0.21, 1] (the clamped spring-dashpot cannot give less)");
  }
  static LinearSpringDashpot fromScene(const SceneDef& scene) {
    const ContactDef& k = scene.contact;
    LinearSpringDashpot law;
    law.kn = k.stiffness_number * scene.shear.normal_stress;
    law.kt = k.stiffness_ratio * law.kn;
    law.friction = k.friction;
    law.zeta = dampingRatioForRestitution(k.restitution);
    law.gammaTRatio = k.tangential_damping_ratio;
    return law;
  }

  // t_c = phase(zeta) / omega0, omega0 = sqrt(k_n / m*).
  double collisionTime(double reducedMass) const {
    return clampedContactPhase(zeta) / std::sqrt(kn / reducedMass);
  }
  // k_max = max(k_n, 3 k_t): the factor 3 is the tangential mode of a disc
  // (1/m + r^2/I = 3/m).
  double maxStiffness() const { return std::max(kn, 3.0 * kt); }

  double gammaN(double reducedMass) const { return 2.0 * zeta * std::sqrt(reducedMass * kn); }
  PairConstants pairConstants(double reducedMass) const { return {gammaN(reducedMass), friction}; }

  ContactForce evaluate(const ContactPair<LinearSpringDashpot>& pair) const {
    ContactFrame f;
    if (!contactFrame(pair.geometry, f)) {
      pair.state = {};
      return {};
    }
    const double gammaN = pair.constants.gammaN;
    double fn = kn * f.delta + gammaN * f.vn;
    fn = fn > 0.0 ? fn : 0.0;
    const double ft = tangentialSpringForce(pair.state.xi, kt, gammaTRatio * gammaN, f.vt,
                                            pair.geometry.dt, pair.constants.friction * fn);
    return frameForce(f, fn, ft);
  }

  // Elastic energy of one pair with overlap delta > 0: normal and tangential springs.
  double energy(const PairState& st, double delta, double /*ri*/, double /*rj*/) const {
    return 0.5 * kn * delta * delta + 0.5 * kt * st.xi * st.xi;
  }
};

}  // namespace liqcrit::sim
