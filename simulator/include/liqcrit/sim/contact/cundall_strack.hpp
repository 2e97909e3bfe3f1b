// The Cundall-Strack tangential spring with a dashpot and the Coulomb limit, shared by the
// pair laws (linear_spring_dashpot.hpp, hertz_tsuji.hpp). With the tangential relative velocity
// v_t of the contact points (contact_law.hpp), stiffness k_t, damping gamma_t and normal force
// f_n:
//
//   xi <- xi + v_t dt ;  f_t* = -k_t xi - gamma_t v_t           spring + dashpot
//   if |f_t*| > mu f_n:  f_t = mu f_n sgn(f_t*),  xi = -(f_t + gamma_t v_t) / k_t   (sliding)
//
// Units (per unit depth): k_t in N/m^2, gamma_t in N s/m^2, xi in m, forces in N/m.
// References: Cundall & Strack 1979 (Geotechnique 29, 47); Luding 2008 (Granular Matter 10,
// 235) for the reset of the spring on sliding, which keeps |f_t| = mu f_n while sliding and
// lets the spring unload elastically when the sliding stops.
#pragma once

#include <cmath>

namespace liqcrit::sim {

// Advances the elongation `xi` over dt and returns f_t (N/m); fmax = mu f_n.
inline double tangentialSpringForce(double& xi, double kt, double gammaT, double vt, double dt,
                                    double fmax) {
  double xiNew = xi + vt * dt;
  double ft = -kt * xiNew - gammaT * vt;
  if (std::abs(ft) > fmax) {
    ft = std::copysign(fmax, ft);
    xiNew = -(ft + gammaT * vt) / kt;
  }
  xi = xiNew;
  return ft;
}

}  // namespace liqcrit::sim
