// The force of the pore fluid on each grain and on the walls.
//
//   F_i = -V_i grad(P)(x_i) / (1 - Phi)                N per metre (V_i = pi r_i^2)
//
// interpolated with the tent kernel of the deposit: F_i = -V_i sum_c w_c(x_i) g_c / rho_c with
// g_c the cell-centred pressure gradient and rho_c = 1 - Phi_c the raw deposited 2D solid
// fraction. Since sum_i w_c(x_i) V_i = rho_c A_c, the forces sum to -sum_c g_c A_c = -integral of
// grad P over the domain, exactly (force balance; the z component telescopes to
// -lx (P_top row - P_bottom row)). This includes buoyancy and Darcy drag (fluid inertia and
// viscous stress neglected). Reference: McNamara et al. (2000); Goren et al. (2011);
// docs/physics.md section 1.2.
//
// The discrete gradient is the negative adjoint of the discrete divergence of
// solid_divergence.hpp (sum_c P_c (div u)_c A_c = -sum_c u_c . g_c A_c - wall terms): central
// differences, and at both walls the ghost value is the boundary cell's own pressure, drained or
// not. This makes the work of the fluid forces equal the change of the stored fluid energy
// sum 1/2 beta Phi A P^2, so the explicit coupling cannot create energy. A Dirichlet ghost
// (2 P_wall - P_c) at a drained wall gives a force ~ P_c / dz on the boundary grains that the
// pressure equation never "pays" for; with k <= 1e-14 m^2 the stability stress test blew up
// with it (docs/fluid.md). The unresolved pressure drop from the boundary cell to a drained
// wall acts on the wall plate instead: the walls feel lx * P of their boundary row.
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/fluid_grid.hpp"
#include "liqcrit/sim/fluid/grains_view.hpp"
#include "liqcrit/sim/fluid/tent_kernel.hpp"

namespace liqcrit::sim::fluid {

// Wall pressures of drained walls (used by the Darcy flux, not by the force).
struct WallPressures {
  bool drainedBottom = false, drainedTop = false;
  double bottom = 0.0, top = 0.0;  // wall values when drained
};
// Pressure gradient at cell centres (central differences, ghost = boundary cell at the walls).
void computePressureGradient(const FluidGrid& grid, const std::vector<double>& p,
                             std::vector<double>& gx, std::vector<double>& gz);

// Vertical fluid force on the top wall plate (+z, N per metre): lx * mean of the top row.
double topWallFluidForce(const FluidGrid& grid, const std::vector<double>& p);
// On the bottom wall plate (-z when P > 0; returned as the +z component).
double bottomWallFluidForce(const FluidGrid& grid, const std::vector<double>& p);

// Adds F_i to out for every grain. With `stencils` (from depositSolid of the same grains at the
// same positions) the kernel is not evaluated again.
void addFluidForces(const FluidGrid& grid, const std::vector<double>& gx,
                    const std::vector<double>& gz, const std::vector<double>& solidFraction,
                    const GrainsView& grains, GrainForcesOut out,
                    const StencilArrays* stencils = nullptr);

// grad P / rho per cell of the padded grid (tent_kernel.hpp), x and z interleaved (2 per cell),
// as the interpolation reads it; the ghosts hold the periodic images and, beyond the walls, the
// boundary rows. A cell a grain deposits on has rho >= w V / A > 0 unless w = 0, so an empty cell
// (rho = 0) never receives weight and its value (0) is irrelevant.
void scaledPressureGradient(const FluidGrid& grid, const std::vector<double>& gx,
                            const std::vector<double>& gz, const std::vector<double>& solidFraction,
                            std::vector<double>& out);

// Adds F_p to out[p - first] for the grains p in [first, last), from the stencils (and areas)
// of their deposit and the grad P / rho of scaledPressureGradient.
void addFluidForcesRange(const FluidGrid& grid, const std::vector<double>& scaledGradient,
                         const StencilArrays& stencils, std::size_t first, std::size_t last,
                         GrainForcesOut out);

}  // namespace liqcrit::sim::fluid
