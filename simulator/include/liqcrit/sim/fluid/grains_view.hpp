// Non-owning views of the grain state the pore-fluid model reads and the forces it writes.
//
// The fluid never owns grain data: the DEM world (or a test) keeps its arrays and hands the
// fluid a light view each step. Discs in 2D: the solid "volume" of grain i is its area
// V_i = pi r_i^2 (m^2 per metre of thickness), consistently with the 2D solid fraction.
#pragma once

#include <cstddef>

namespace liqcrit::sim::fluid {

struct GrainsView {
  std::size_t count = 0;
  const double* x = nullptr;       // centre, m (any value; wrapped into the periodic box)
  const double* z = nullptr;       // centre, m
  const double* radius = nullptr;  // m
  const double* vx = nullptr;      // m/s
  const double* vz = nullptr;      // m/s
  // false: every grain counts with V = pi r^2. true: the deposit counts only the part of each
  // disc inside the grid's walls, V = discAreaInside(r, distance to the nearer wall), which is
  // how the World hands over its wall grains (centred on the wall lines: half inside).
  bool clipToWalls = false;
};

// The part of a disc of radius r inside a wall line at signed distance h (inside > 0):
//   A(h) = r^2 acos(-h / r) + h sqrt(r^2 - h^2)   for |h| < r, pi r^2 for h >= r, 0 for h <= -r
// Units: m, m^2.
double discAreaInside(double r, double h);

// Where fluid forces are added (+=), N per metre of thickness.
struct GrainForcesOut {
  double* fx = nullptr;
  double* fz = nullptr;
};

// The two walls that bound the fluid domain in z, at the current step.
struct WallsState {
  double zBottom = 0.0;   // m
  double zTop = 0.0;      // m
  double vzBottom = 0.0;  // m/s
  double vzTop = 0.0;     // m/s
};

}  // namespace liqcrit::sim::fluid
