// The source term of the pressure equation: the divergence of the solid velocity.
//
//   s_c = (div u_s)_c = (u_e - u_w) / dx + (w_n - w_s) / dz          1/s
//
// Face velocities are the mean of the two adjacent cell velocities; at the bottom and top walls
// the normal face velocity is the wall velocity, so sum_c s_c A_c = lx (vzTop - vzBottom) exactly
// (the rate of change of the domain area, which for incompressible grains is the rate of change
// of the pore area). A uniform translation of the grains gives s = 0 to round-off (Galilean
// invariance). Reference: Goren et al. (2010); docs/physics.md section 1.1 eq. (1).
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/fluid_grid.hpp"
#include "liqcrit/sim/fluid/grains_view.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"

namespace liqcrit::sim::fluid {

void computeSolidDivergence(const FluidGrid& grid, const SolidFields& solid,
                            const WallsState& walls, std::vector<double>& divergence);

}  // namespace liqcrit::sim::fluid
