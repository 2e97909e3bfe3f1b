// Darcy flux between cells, as face transmissibilities of the finite-volume Laplacian.
//
//   q = -(k/eta) grad P                      m/s (Darcy velocity relative to the solid)
//   flux through a face = T_f (P_i - P_j),   T_f = (k_f / eta) * (face length / centre distance)
//   k_f = 2 k_i k_j / (k_i + k_j)            harmonic mean: exact for two layers in series
//
// Units of T_f: m^2/(Pa s) per metre of thickness. A drained wall is a ghost value at half a
// cell beyond the boundary cell: T_wall = (k_c / eta) dx / (dz / 2), flux T_wall (P_c - P_wall).
// An undrained wall has no flux. x is periodic. Reference: docs/physics.md sections 1.7, 5.3.
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/fluid_grid.hpp"

namespace liqcrit::sim::fluid {

inline double harmonicMean(double a, double b) {
  return (a + b) > 0.0 ? 2.0 * a * b / (a + b) : 0.0;
}

struct FaceTransmissibilities {
  std::vector<double> east;   // face between (k, i) and (k, i+1 mod nx), per cell
  std::vector<double> north;  // face between (k, i) and (k+1, i), per cell (unused at k = nz-1)
  std::vector<double> bottomWall, topWall;  // per column, wall ghost conductance (0 if undrained)
};

void computeTransmissibilities(const FluidGrid& grid, const std::vector<double>& k,
                               double viscosity, bool drainedBottom, bool drainedTop,
                               FaceTransmissibilities& out);

}  // namespace liqcrit::sim::fluid
