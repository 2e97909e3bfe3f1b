// Hertzian normal contact with Tsuji damping and a Mindlin-style tangential spring with the
// Coulomb limit (contact.law = hertz).
//
// In the contact frame of contact_law.hpp (overlap delta > 0, approach velocity v_n, tangential
// velocity v_t of the contact points, lever arms l_i, l_j):
//
//   f_n = max(0, k_h delta^(3/2) + gamma_n delta^(1/4) v_n),  gamma_n = alpha sqrt(m* k_h)
//   k_t(delta) = r_k (3/2) k_h delta^(1/2)         r_k times the tangent normal stiffness
//   f_t: the tangential spring of cundall_strack.hpp with k_t(delta),
//        gamma_t = r_gamma gamma_n delta^(1/4) and mu
//   F_i = -f_n n + f_t t,  F_j = -F_i,  torque_i = l_i f_t,  torque_j = l_j f_t
//
// Units (per unit depth, as every law here): k_h in N/m^(5/2) (f_n in N/m), gamma_n in
// kg/(s m^(5/4)), alpha dimensionless, m* = m_i m_j / (m_i + m_j) in kg/m (m_i against a wall
// grain). The elastic energy is (2/5) k_h delta^(5/2) + (1/2) k_t(delta) xi^2 (J/m).
//
// Why this law for 2D discs: the discs stand for grains that are spheres in 3D, whose contact
// stiffens as the contact area grows; the exponent 3/2 of two elastic spheres (Hertz 1882) is
// the usual choice for discs that model them, e.g. the "Hertzian" discs of the 2D and 3D
// jamming studies of O'Hern, Silbert, Liu & Nagel 2003 (Phys Rev E 68, 011306; pair energy
// with exponent 5/2). (A true cylinder's line contact is close to linear, which is the linear
// law's case.) The damping is that of Tsuji, Tanaka & Ishida 1992 (Powder Technol 71, 239):
// with the delta^(1/4) factor the restitution depends on alpha alone, not on the impact speed.
// The tangential stiffness grows with the contact width, delta^(1/2), as Mindlin's no-slip
// stiffness (Mindlin 1949, J Appl Mech 16, 259); Di Renzo & Di Maio 2004 (Chem Eng Sci 59, 525)
// compare this family of models.
//
// From the scene: k_h is set so that at the overlap under sigma_n of the linear law,
// delta_ref = d / kappa (d = grains.diameter_mean, kappa = contact.stiffness_number), both laws
// give the same force: k_h delta_ref^(3/2) = k_n delta_ref with k_n = kappa sigma_n, so
// k_h = k_n / sqrt(delta_ref). r_k = contact.stiffness_ratio, mu = contact.friction (walls.friction
// at a wall), r_gamma = contact.tangential_damping_ratio, and alpha from contact.restitution
// through the scaled collision below (the force clamped at zero, as in the linear law).
//
// Time step: collisionTime() is the duration of a collision at the speed that, undamped, would
// reach delta_ref; maxStiffness() the tangent stiffness at delta_ref, (3/2) k_h delta_ref^(1/2)
// = 1.5 k_n (times 3 r_k for the tangential mode of a disc, as the linear law). Contacts
// pressed further stiffen as delta^(1/2) (2x at 4 delta_ref), within the margin that
// contact.steps_per_contact leaves below the stability limit.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "liqcrit/sim/contact/cundall_strack.hpp"
#include "liqcrit/sim/contact_law.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim {

// The collision in scaled units: with x = delta / L, tau = t / T, L = v0 T and
// T = (m* / k_h)^(2/5) v0^(-1/5), m* x'' = -k_h x^(3/2) - alpha sqrt(m* k_h) x^(1/4) x' becomes
// X'' = -X^(3/2) - alpha X^(1/4) X', X(0) = 0, X'(0) = 1, free of v0. The contact ends when
// the force first falls to zero. Integrated by RK4 with step 5e-4 (restitution to about 1e-6;
// undamped, the duration 2 X_max int_0^1 (1 - u^(5/2))^(-1/2) du = 3.2181 to 1e-10; tested).
struct ScaledCollision {
  double restitution = 1.0;  // -X'(end)
  double duration = 0.0;     // tau at the end
};

inline ScaledCollision tsujiCollision(double alpha) {
  const double h = 5e-4;
  auto force = [alpha](double x, double v) {  // unclamped, 0 for x <= 0
    return x > 0.0 ? x * std::sqrt(x) + alpha * std::sqrt(std::sqrt(x)) * v : 0.0;
  };
  auto acc = [&](double x, double v) { return -std::max(0.0, force(x, v)); };
  double x = 0.0, v = 1.0, t = 0.0;
  for (int it = 0; it < 10000000; ++it) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    const double f0 = force(x, v), f1 = force(xn, vn);
    double s = -1.0;  // where in the step the contact ended (linear interpolation)
    if (xn <= 0.0)
      s = x / (x - xn);
    else if (t > 0.0 && f1 <= 0.0)
      s = f0 / (f0 - f1);
    if (s >= 0.0) return {-(v + s * (vn - v)), t + s * h};
    x = xn;
    v = vn;
    t += h;
  }
  return {0.0, t};
}

// The smallest restitution the law accepts (alpha about 2.6).
constexpr double kHertzRestitutionMin = 0.1;

// alpha with tsujiCollision(alpha).restitution = e, by bisection (monotone decreasing).
inline double tsujiDampingForRestitution(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 5.0;
  while (hi - lo > 1e-9) {
    const double mid = 0.5 * (lo + hi);
    (tsujiCollision(mid).restitution > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct HertzTsuji {
  static constexpr std::string_view kName = "hertz";
  double kh = 0.0;              // N/m^(5/2)
  double deltaRef = 0.0;        // m, the overlap where k_h delta^(3/2) = k_n delta
  double stiffnessRatio = 0.0;  // r_k = k_t / ((3/2) k_h delta^(1/2))
  double friction = 0.0;        // mu_p
  double alpha = 0.0;           // Tsuji damping coefficient
  double gammaTRatio = 0.0;     // gamma_t / gamma_n

  struct PairState {
    double xi = 0.0;  // tangential spring elongation (m)
    bool operator==(const PairState& o) const { return xi == o.xi; }
  };
  struct PairConstants {
    double gammaN = 0.0;    // alpha sqrt(m* k_h) of this pair
    double friction = 0.0;  // mu of this pair: contact.friction, or walls.friction at a wall
  };

  static bool selectedBy(const ContactDef& c) { return c.law == kName; }
  static void check(const ContactDef& c, std::vector<std::string>& problems) {
    if (!(c.restitution >= kHertzRestitutionMin && c.restitution <= 1.0))
      problems.push_back("contact.restitution = " + shownValue(c.restitution) +
                         ": must lie in [0.1, 1] with contact.law = hertz");
    if (c.rolling_friction != 0.0)
      problems.push_back("contact.rolling_friction = " + shownValue(c.rolling_friction) +
                         ": must be 0 with contact.law = hertz (rolling resistance is the "
                         "linear law's)");
  }
  static HertzTsuji fromScene(const SceneDef& scene) {
    const ContactDef& c = scene.contact;
    HertzTsuji law;
    const double kn = c.stiffness_number * scene.shear.normal_stress;
    law.deltaRef = scene.grains.diameter_mean / c.stiffness_number;
    law.kh = kn / std::sqrt(law.deltaRef);
    law.stiffnessRatio = c.stiffness_ratio;
    law.friction = c.friction;
    law.alpha = tsujiDampingForRestitution(c.restitution);
    law.gammaTRatio = c.tangential_damping_ratio;
    return law;
  }

  // t_c = tau_c(alpha) T at v0 = sqrt((4/5) k_h delta_ref^(5/2) / m*) (undamped peak delta_ref).
  double collisionTime(double reducedMass) const {
    const double v0 = std::sqrt(0.8 * kh * std::pow(deltaRef, 2.5) / reducedMass);
    const double scale = std::pow(reducedMass / kh, 0.4) * std::pow(v0, -0.2);
    return tsujiCollision(alpha).duration * scale;
  }
  double maxStiffness() const {
    const double tangent = 1.5 * kh * std::sqrt(deltaRef);
    return std::max(tangent, 3.0 * stiffnessRatio * tangent);
  }
  PairConstants pairConstants(double reducedMass) const {
    return {alpha * std::sqrt(reducedMass * kh), friction};
  }

  ContactForce evaluate(const ContactPair<HertzTsuji>& pair) const {
    ContactFrame f;
    if (!contactFrame(pair.geometry, f)) {
      pair.state = {};
      return {};
    }
    const double root = std::sqrt(f.delta);
    const double damping = pair.constants.gammaN * std::sqrt(root);  // gamma_n delta^(1/4)
    double fn = kh * f.delta * root + damping * f.vn;
    fn = fn > 0.0 ? fn : 0.0;
    const double kt = stiffnessRatio * 1.5 * kh * root;
    const double ft = tangentialSpringForce(pair.state.xi, kt, gammaTRatio * damping, f.vt,
                                            pair.geometry.dt, pair.constants.friction * fn);
    return frameForce(f, fn, ft);
  }

  double energy(const PairState& st, double delta, double /*ri*/, double /*rj*/) const {
    const double root = std::sqrt(delta);
    return 0.4 * kh * delta * delta * root + 0.5 * stiffnessRatio * 1.5 * kh * root * st.xi * st.xi;
  }
};

}  // namespace liqcrit::sim
