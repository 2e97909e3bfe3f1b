// Linear spring-dashpot contact with a Cundall-Strack tangential spring and Coulomb limit, and
// an optional rolling resistance (below).
// This is the exemplar pair law: copy its layout (equation, units, reference, then a small
// evaluator used by the one pair loop in src/contact/compute_contacts.cpp) for a new law.
//
// For a pair i, j with unit normal n from i to j, tangent t = (-n_z, n_x), overlap
// delta = r_i + r_j - |x_j - x_i| > 0, lever arms l_i = r_i - delta/2 (contact point at the
// middle of the overlap, which keeps angular momentum exact), relative velocity of i's contact
// point with respect to j's: v_n = (v_i - v_j).n, v_t = (v_i - v_j).t + w_i l_i + w_j l_j:
//
//   f_n = max(0, k_n delta + gamma_n v_n)                       normal, repulsive only
//   xi <- xi + v_t dt ;  f_t* = -k_t xi - gamma_t v_t           tangential spring + dashpot
//   if |f_t*| > mu f_n:  f_t = mu f_n sgn(f_t*),  xi = -(f_t + gamma_t v_t) / k_t   (sliding)
//   F_i = -f_n n + f_t t,  F_j = -F_i,  torque_i = l_i f_t,  torque_j = l_j f_t
//
// Units (per unit depth, see scene_def.hpp): k in N/m^2, gamma in N s/m^2, forces in N/m.
// gamma_n = 2 zeta sqrt(m* k_n) with m* = m_i m_j / (m_i + m_j) (m* = m_i against a wall grain).
// References: Cundall & Strack 1979 (Geotechnique 29, 47); Luding 2008 (Granular Matter 10,
// 235) for the reset on sliding; Schwager & Poeschel 2007 (Phys Rev E 75, 051304) for the
// collision with the force clamped at zero, used for the damping below.
#pragma once

#include <cmath>

namespace liqcrit::sim {

// Analytic single-collision results for m* x'' + c x' + k x = 0 with the force clamped at zero
// (the contact ends when k x + c x' first reaches 0), zeta = c / (2 sqrt(m* k)) < 1.
// omega0 * t_c = [pi - atan2(2 zeta sqrt(1 - zeta^2), 1 - 2 zeta^2)] / sqrt(1 - zeta^2).
inline double clampedContactPhase(double zeta) {
  const double s = std::sqrt(1.0 - zeta * zeta);
  return (M_PI - std::atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta)) / s;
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

// The pair law: its parameters, what it keeps per pair, and its evaluation.
//
// The shape every pair law has (the pair loop, src/contact/compute_contacts.cpp, is a template
// over it; the neighbour rebuild copies PairState from the old list to the new one without
// looking inside):
//   struct PairState      carried from step to step and across rebuilds; PairState{} for a new
//                         contact, and evaluate() resets it when the discs separate
//   struct PairConstants  set once per pair when the list is built (pairConstants())
//   evaluate()            the force and torques of one pair, updating its state
//   energy()              the elastic energy stored in one pair (J/m), for the energy checks
//
// Rolling resistance (contact.rolling_friction = mu_r; the usual stand-in for grain angularity in
// 2D, Estrada, Taboada & Radjai 2008, Phys Rev E 78, 021301): an elastic-plastic rolling spring
// ("model C" of Ai, Chen, Rotter & Ooi 2011, Powder Technol 206, 269). With the relative rolling
// rate w_i - w_j, the rolling radius R = r_i r_j / (r_i + r_j) and k_r = 2.25 k_n mu_r^2 R^2 (N):
//
//   M <- M - k_r (w_i - w_j) dt ;  |M| <= mu_r R f_n   (clamped: the contact rolls)
//   torque_i += M,  torque_j -= M                         (a couple: momentum is unchanged)
//
// M is in N (N m per metre of depth). A disc rolling on a flat support under gravity then
// decelerates at (2/3) mu_r g (R / r) (I = m r^2 / 2; tested). mu_r = 0 runs the law without it.
struct LinearSpringDashpot {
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
    double gammaN = 0.0;  // normal damping of this pair (N s/m^2)
  };

  double gammaN(double reducedMass) const { return 2.0 * zeta * std::sqrt(reducedMass * kn); }
  PairConstants pairConstants(double reducedMass) const { return {gammaN(reducedMass)}; }
  // Elastic energy of one pair with overlap delta > 0: normal and tangential springs.
  double energy(const PairState& st, double delta, double /*ri*/, double /*rj*/) const {
    return 0.5 * kn * delta * delta + 0.5 * kt * st.xi * st.xi;
  }
};

// The same law with rolling resistance (a separate type, so that the pair loop of a scene
// without it runs the plain law's code and memory layout: measured 8% faster on the dry layer
// than one law with a run-time switch).
struct RollingSpringDashpot {
  LinearSpringDashpot base;
  double rollingFriction = 0.0;  // mu_r (dimensionless), > 0

  struct PairState {
    LinearSpringDashpot::PairState base;
    double rollingTorque = 0.0;  // M (N)
    bool operator==(const PairState& o) const {
      return base == o.base && rollingTorque == o.rollingTorque;
    }
  };
  using PairConstants = LinearSpringDashpot::PairConstants;

  PairConstants pairConstants(double reducedMass) const { return base.pairConstants(reducedMass); }
  double rollingStiffness(double ri, double rj) const {
    const double rr = ri * rj / (ri + rj);
    return 2.25 * base.kn * rollingFriction * rollingFriction * rr * rr;
  }
  double energy(const PairState& st, double delta, double ri, double rj) const {
    return base.energy(st.base, delta, ri, rj) +
           0.5 * st.rollingTorque * st.rollingTorque / rollingStiffness(ri, rj);
  }
};

// One contact evaluation (see the equations above). Returns false when the discs do not touch;
// then the pair's state is cleared. Inputs are the pair geometry and relative velocities.
struct ContactForce {
  double fx, fz;  // force on i (N/m)
  double ti, tj;  // torques on i and j (N)
};

// The spring-dashpot part; `fn` receives the normal force (for the rolling limit).
inline bool evaluateContact(const LinearSpringDashpot& law,
                            const LinearSpringDashpot::PairConstants& pc, double dt, double dx,
                            double dz, double ri, double rj, double dvx, double dvz, double wi,
                            double wj, LinearSpringDashpot::PairState& st, ContactForce& out,
                            double* normalForce = nullptr) {
  const double rsum = ri + rj;
  const double d2 = dx * dx + dz * dz;
  if (d2 >= rsum * rsum) {
    st = {};
    out = {0.0, 0.0, 0.0, 0.0};
    return false;
  }
  const double gammaN = pc.gammaN;
  const double d = std::sqrt(d2);
  const double inv = 1.0 / d;
  const double nx = dx * inv, nz = dz * inv;
  const double tx = -nz, tz = nx;
  const double delta = rsum - d;
  const double li = ri - 0.5 * delta, lj = rj - 0.5 * delta;
  const double vn = dvx * nx + dvz * nz;
  const double vt = dvx * tx + dvz * tz + wi * li + wj * lj;
  double fn = law.kn * delta + gammaN * vn;
  fn = fn > 0.0 ? fn : 0.0;
  const double gammaT = law.gammaTRatio * gammaN;
  double xiNew = st.xi + vt * dt;
  double ft = -law.kt * xiNew - gammaT * vt;
  const double fmax = law.friction * fn;
  if (std::abs(ft) > fmax) {
    ft = std::copysign(fmax, ft);
    xiNew = -(ft + gammaT * vt) / law.kt;
  }
  st.xi = xiNew;
  out.fx = -fn * nx + ft * tx;
  out.fz = -fn * nz + ft * tz;
  out.ti = li * ft;
  out.tj = lj * ft;
  if (normalForce) *normalForce = fn;
  return true;
}

inline bool evaluateContact(const RollingSpringDashpot& law,
                            const RollingSpringDashpot::PairConstants& pc, double dt, double dx,
                            double dz, double ri, double rj, double dvx, double dvz, double wi,
                            double wj, RollingSpringDashpot::PairState& st, ContactForce& out) {
  double fn = 0.0;
  if (!evaluateContact(law.base, pc, dt, dx, dz, ri, rj, dvx, dvz, wi, wj, st.base, out, &fn)) {
    st = {};
    return false;
  }
  const double rr = ri * rj / (ri + rj);
  double m = st.rollingTorque - law.rollingStiffness(ri, rj) * (wi - wj) * dt;
  const double mmax = law.rollingFriction * rr * fn;
  if (std::abs(m) > mmax) m = std::copysign(mmax, m);
  st.rollingTorque = m;
  out.ti += m;
  out.tj -= m;
  return true;
}

}  // namespace liqcrit::sim
