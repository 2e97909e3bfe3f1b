// The linear law with rolling resistance (contact.law = linear with contact.rolling_friction =
// mu_r > 0; the usual stand-in for grain angularity in 2D, Estrada, Taboada & Radjai 2008, Phys
// Rev E 78, 021301): an elastic-plastic rolling spring ("model C" of Ai, Chen, Rotter & Ooi
// 2011, Powder Technol 206, 269) on top of linear_spring_dashpot.hpp. With the relative rolling
// rate w_i - w_j, the rolling radius R = r_i r_j / (r_i + r_j) and k_r = 2.25 k_n mu_r^2 R^2 (N):
//
//   M <- M - k_r (w_i - w_j) dt ;  |M| <= mu_r R f_n   (clamped: the contact rolls)
//   torque_i += M,  torque_j -= M                         (a couple: momentum is unchanged)
//
// M is in N (N m per metre of depth). A disc rolling on a flat support under gravity then
// decelerates at (2/3) mu_r g (R / r) (I = m r^2 / 2; tested).
//
// A separate law rather than a run-time switch in the linear one, so that the pair loop of a
// scene without it runs the plain law's code and memory layout (measured 8% faster on the dry
// layer than one law with a switch).
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "liqcrit/sim/contact/linear_spring_dashpot.hpp"

namespace liqcrit::sim {

struct RollingSpringDashpot {
  static constexpr std::string_view kName = LinearSpringDashpot::kName;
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

  static bool selectedBy(const ContactDef& c) { return c.law == kName && c.rolling_friction > 0.0; }
  static void check(const ContactDef& c, std::vector<std::string>& problems) {
    LinearSpringDashpot::check(c, problems);
  }
  static RollingSpringDashpot fromScene(const SceneDef& scene) {
    return {LinearSpringDashpot::fromScene(scene), scene.contact.rolling_friction};
  }
  double collisionTime(double reducedMass) const { return base.collisionTime(reducedMass); }
  double maxStiffness() const { return base.maxStiffness(); }
  PairConstants pairConstants(double reducedMass) const { return base.pairConstants(reducedMass); }

  double rollingStiffness(double ri, double rj) const {
    const double rr = ri * rj / (ri + rj);
    return 2.25 * base.kn * rollingFriction * rollingFriction * rr * rr;
  }

  ContactForce evaluate(const ContactPair<RollingSpringDashpot>& pair) const {
    ContactForce out = base.evaluate(
        ContactPair<LinearSpringDashpot>{pair.geometry, pair.constants, pair.state.base});
    if (!out.touching) {
      pair.state = {};
      return out;
    }
    const PairGeometry& g = pair.geometry;
    const double rr = g.ri * g.rj / (g.ri + g.rj);
    double m = pair.state.rollingTorque - rollingStiffness(g.ri, g.rj) * (g.wi - g.wj) * g.dt;
    const double mmax = rollingFriction * rr * out.fn;
    if (std::abs(m) > mmax) m = std::copysign(mmax, m);
    pair.state.rollingTorque = m;
    out.ti += m;
    out.tj -= m;
    return out;
  }

  double energy(const PairState& st, double delta, double ri, double rj) const {
    return base.energy(st.base, delta, ri, rj) +
           0.5 * st.rollingTorque * st.rollingTorque / rollingStiffness(ri, rj);
  }
};

}  // namespace liqcrit::sim
