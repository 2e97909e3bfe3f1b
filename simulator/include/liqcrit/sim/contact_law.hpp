// The shape of a pair law, and what the one pair loop (src/contact/compute_contacts.cpp) hands
// it. Every law is a small value type, its parameters, with:
//
//   static constexpr std::string_view kName   its contact.law value (scene_def.hpp)
//   static bool selectedBy(const ContactDef&)  whether it runs the scene: the first law of
//                                              ContactLaws (contact_laws.hpp) that says yes
//   static void check(const ContactDef&, std::vector<std::string>& problems)
//                                              its own parameters' problems, one line each
//                                              naming the scene key (scene validation)
//   static Law fromScene(const SceneDef&)      its parameters (the scene must be valid)
//   double collisionTime(double reducedMass)   duration of the binary collision that sets the
//                                              time step (s); see ContactScales
//   double maxStiffness()                      k_max of the stability limit
//                                              sqrt(2 m_min / (6 k_max)) (N/m^2)
//   struct PairState      carried from step to step and across neighbour rebuilds (trivially
//                         copyable); PairState{} for a new contact, and evaluate() resets it
//                         when the discs separate
//   struct PairConstants  set once per pair when the list is built (pairConstants())
//   PairConstants pairConstants(double reducedMass) const
//   ContactForce evaluate(const ContactPair<Law>&) const
//                         the force and torques of one pair, updating its state
//   double energy(const PairState&, double delta, double ri, double rj) const
//                         the elastic energy stored in one pair (J/m), for the energy checks
//
// The pair list stores each pair's PairConstants and PairState for whichever law runs, and the
// neighbour rebuild carries PairState over without looking inside (src/contact/pair_law_data.hpp).
// contact/linear_spring_dashpot.hpp is the example to copy; ARCHITECTURE.md "Adding a contact
// law" lists the steps.
#pragma once

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace liqcrit::sim {

// One pair as the law sees it: i's and j's positions, sizes and motion, and the step.
struct PairGeometry {
  double dx, dz;    // x_j - x_i, z_j - z_i with j in i's periodic image (m)
  double ri, rj;    // radii (m)
  double dvx, dvz;  // v_i - v_j (m/s)
  double wi, wj;    // spins (rad/s, counter-clockwise)
  double dt;        // time step (s)
};

// What a law evaluates: the pair, its constants and its state (updated by evaluate()).
template <class Law>
struct ContactPair {
  PairGeometry geometry;
  const typename Law::PairConstants& constants;
  typename Law::PairState& state;
};

// The result of one evaluation; all zero when the discs do not touch.
struct ContactForce {
  double fx = 0.0, fz = 0.0;  // force on i (N/m); j feels the opposite
  double ti = 0.0, tj = 0.0;  // torques on i and j (N)
  double fn = 0.0;            // normal force (N/m), for laws built on another (rolling)
  bool touching = false;
};

// The contact frame of a touching pair (unit normal n from i to j, tangent t = (-n_z, n_x)),
// shared by the laws: overlap delta = r_i + r_j - |x_j - x_i| > 0, lever arms
// l_i = r_i - delta/2 (the contact point at the middle of the overlap, which keeps angular
// momentum exact), and the relative velocity of i's contact point with respect to j's:
// v_n = (v_i - v_j).n (> 0 approaching), v_t = (v_i - v_j).t + w_i l_i + w_j l_j.
struct ContactFrame {
  double nx, nz, tx, tz;
  double delta;   // m
  double li, lj;  // m
  double vn, vt;  // m/s
};

// False (and `f` untouched) when the discs do not touch.
inline bool contactFrame(const PairGeometry& g, ContactFrame& f) {
  const double rsum = g.ri + g.rj;
  const double d2 = g.dx * g.dx + g.dz * g.dz;
  if (d2 >= rsum * rsum) return false;
  const double d = std::sqrt(d2);
  const double inv = 1.0 / d;
  f.nx = g.dx * inv;
  f.nz = g.dz * inv;
  f.tx = -f.nz;
  f.tz = f.nx;
  f.delta = rsum - d;
  f.li = g.ri - 0.5 * f.delta;
  f.lj = g.rj - 0.5 * f.delta;
  f.vn = g.dvx * f.nx + g.dvz * f.nz;
  f.vt = g.dvx * f.tx + g.dvz * f.tz + g.wi * f.li + g.wj * f.lj;
  return true;
}

// F_i = -f_n n + f_t t, F_j = -F_i, torque_i = l_i f_t, torque_j = l_j f_t.
inline ContactForce frameForce(const ContactFrame& f, double fn, double ft) {
  return {-fn * f.nx + ft * f.tx, -fn * f.nz + ft * f.tz, f.li * ft, f.lj * ft, fn, true};
}

// A value as the validation messages show it (6 significant digits).
inline std::string shownValue(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

}  // namespace liqcrit::sim
