// What crosses a separating surface of the layer, for validating the criterion in a run
// (docs/validation.md "Tractions"). The surface is z = h(x), given at the pressure columns'
// centres x_c = (c + 1/2) dx and linear between them (across x = 0 too: x is periodic).
// The grains above it form the upper block.
//
//   contact traction   t = (1/L) sum over pairs with one grain on each side of F(lower -> upper)
//                      t_n = t_z  (compressive positive, as normal_stress on the top wall)
//                      t_s = -t_x (positive when it resists the top wall's +x motion, as
//                              shear_stress)                                        Pa
//   pressure form drag D = (1/L) integral of P dh along the surface, trapezoids between the
//                      column centres (the closing segment only for a periodic surface)  Pa
//
// L is the periodic length. In equilibrium, with the fluid force on grains -V grad P / (1 - Phi)
// (fluid_force.cpp), the upper block's vertical balance on a horizontal plane is
// sigma_n = t_n + <P>_plane (Terzaghi's effective stress); on an inclined surface the pressure
// also pushes sideways, by D, so that <P> >= sigma_n along it is necessary for the block to
// slide freely but not sufficient.
#pragma once

#include <vector>

#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {

struct SurfaceLine {
  double dx = 0.0;        // column spacing (m); the periodic length is dx * h.size()
  std::vector<double> h;  // height at each column centre (m)
  bool periodic = true;   // the surface closes across x = 0 (false: it ends at both edges)
};

struct ContactTraction {
  double normal = 0.0, shear = 0.0;  // t_n, t_s (Pa)
  std::size_t pairs = 0;             // touching pairs across the surface
};

// Height of `s` at x (any x: wrapped into [0, L)).
double surfaceHeight(const SurfaceLine& s, double x);
ContactTraction contactTraction(const SurfaceLine& s, const ContactForcesView& c);
// `p`: the pressure at each column's surface cell (Pa).
double formDrag(const SurfaceLine& s, const std::vector<double>& p);

}  // namespace liqcrit::sim
