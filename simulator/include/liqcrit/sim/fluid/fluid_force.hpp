// The force of the pore fluid on each grain and on the top wall.
//
//   F_i = -V_i grad(P)(x_i) / (1 - Phi)                N per metre (V_i = pi r_i^2)
//
// interpolated with the tent kernel of the deposit: F_i = -V_i sum_c w_c(x_i) g_c / rho_c with
// g_c the cell-centred pressure gradient and rho_c = 1 - Phi_c the raw deposited 2D solid
// fraction. Since sum_i w_c(x_i) V_i = rho_c A_c, the forces sum to -sum_c g_c A_c = -integral of
// grad P over the domain, exactly (force balance; also = -lx (P_top face - P_bottom face) for
// the z component). This includes buoyancy and Darcy drag (fluid inertia and viscous stress
// neglected). The fluid pushes the top wall with +lx P_top face (the wall's glued grains get
// their share through F_i). Reference: McNamara et al. (2000); Goren et al. (2011);
// notes/physics.md section 1.2.
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/fluid_grid.hpp"
#include "liqcrit/sim/fluid/grains_view.hpp"

namespace liqcrit::sim::fluid {

// Pressure gradient at cell centres (central differences; ghost values at the walls: drained
// P_ghost = 2 P_wall - P_c, undrained P_ghost = P_c).
struct WallPressures {
  bool drainedBottom = false, drainedTop = false;
  double bottom = 0.0, top = 0.0;  // wall values when drained
};
void computePressureGradient(const FluidGrid& grid, const std::vector<double>& p,
                             const WallPressures& walls, std::vector<double>& gx,
                             std::vector<double>& gz);

// Pressure on the bottom and top faces of column i (wall value if drained, else the cell value).
double bottomFacePressure(const FluidGrid& grid, const std::vector<double>& p,
                          const WallPressures& walls, int i);
double topFacePressure(const FluidGrid& grid, const std::vector<double>& p,
                       const WallPressures& walls, int i);

// Adds F_i to out for every grain.
void addFluidForces(const FluidGrid& grid, const std::vector<double>& gx,
                    const std::vector<double>& gz, const std::vector<double>& solidFraction,
                    const GrainsView& grains, GrainForcesOut out);

}  // namespace liqcrit::sim::fluid
