// Solid fraction and solid velocity on the pressure grid, deposited from the grains with the
// tent kernel (tent_kernel.hpp).
//
//   rho_c   = sum_p w_c(x_p) V_p / A_c            2D solid fraction, dimensionless
//   u_s,c   = sum_p w_c(x_p) V_p v_p / sum_p w_c(x_p) V_p     m/s (0 in an empty cell)
//
// with V_p = pi r_p^2 (m^2 per metre) and A_c = dx dz. Because the weights sum to 1,
// sum_c rho_c A_c = sum_p V_p exactly. rho is not clamped here (the fluid force needs the raw
// value); the clamps live where porosity enters k and beta*Phi.
// Reference: McNamara et al. (2000); docs/physics.md section 1.4.
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/fluid_grid.hpp"
#include "liqcrit/sim/fluid/grains_view.hpp"
#include "liqcrit/sim/fluid/tent_kernel.hpp"

namespace liqcrit::sim::fluid {

struct SolidFields {
  std::vector<double> solidFraction;  // rho_c, 2D, [z][x]
  std::vector<double> ux, uz;         // u_s,c, m/s
};

// When `stencils` is given, the grains' kernel stencils are kept there (index = grain), so the
// force interpolation of the same step can reuse them (fluid_force.hpp).
void depositSolid(const FluidGrid& grid, const GrainsView& grains, SolidFields& out,
                  StencilArrays* stencils = nullptr);

// The deposit from stencils already computed for these grains on this grid.
void depositSolid(const FluidGrid& grid, const GrainsView& grains, const StencilArrays& stencils,
                  SolidFields& out);

// Total solid area of the grains, sum_p pi r_p^2 (m^2 per metre).
double solidArea(const GrainsView& grains);

// V_p as deposited, for every grain into area[0, grains.count): pi r^2, or with
// grains.clipToWalls the part of the disc between the grid's walls (discAreaInside of the
// distance to the nearer wall).
void grainAreas(const FluidGrid& grid, const GrainsView& grains, double* area);

}  // namespace liqcrit::sim::fluid
