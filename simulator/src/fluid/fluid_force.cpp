// Fluid force on grains F_i = -V_i grad(P)(x_i) / (1 - Phi), N per metre, interpolated with the
// tent kernel of the deposit; cell-centred gradient with wall ghost values (fluid_force.hpp).
// Reference: McNamara et al. (2000); Goren et al. (2011).
#include "liqcrit/sim/fluid/fluid_force.hpp"

#include <numbers>

#include "liqcrit/sim/fluid/tent_kernel.hpp"

namespace liqcrit::sim::fluid {

double topWallFluidForce(const FluidGrid& grid, const std::vector<double>& p) {
  double f = 0.0;
  for (int i = 0; i < grid.nx; ++i) f += p[grid.index(grid.nz - 1, i)];
  return f * grid.dx();
}

double bottomWallFluidForce(const FluidGrid& grid, const std::vector<double>& p) {
  double f = 0.0;
  for (int i = 0; i < grid.nx; ++i) f += p[grid.index(0, i)];
  return -f * grid.dx();
}

void computePressureGradient(const FluidGrid& grid, const std::vector<double>& p,
                             std::vector<double>& gx, std::vector<double>& gz) {
  gx.assign(grid.cells(), 0.0);
  gz.assign(grid.cells(), 0.0);
  const double dx = grid.dx(), dz = grid.dz();
  for (int kz = 0; kz < grid.nz; ++kz) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.index(kz, i);
      if (grid.nx > 1) {
        const double pe = p[grid.index(kz, (i + 1) % grid.nx)];
        const double pw = p[grid.index(kz, (i + grid.nx - 1) % grid.nx)];
        gx[c] = (pe - pw) / (2.0 * dx);
      }
      // Ghost = boundary cell (adjoint of the divergence with wall face velocities).
      const double pn = kz + 1 < grid.nz ? p[grid.index(kz + 1, i)] : p[c];
      const double ps = kz > 0 ? p[grid.index(kz - 1, i)] : p[c];
      gz[c] = (pn - ps) / (2.0 * dz);
    }
  }
}

void addFluidForces(const FluidGrid& grid, const std::vector<double>& gx,
                    const std::vector<double>& gz, const std::vector<double>& solidFraction,
                    const GrainsView& grains, GrainForcesOut out,
                    const std::vector<TentStencil>* stencils) {
  // Per cell grad P / rho once; a cell a grain deposits on has rho >= w V / A > 0 unless w = 0,
  // so an empty cell (rho = 0) never receives weight and its value is irrelevant.
  thread_local std::vector<double> ax, az;
  ax.resize(grid.cells());
  az.resize(grid.cells());
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    const double rho = solidFraction[c];
    ax[c] = rho > 0.0 ? gx[c] / rho : 0.0;
    az[c] = rho > 0.0 ? gz[c] / rho : 0.0;
  }
  const TentKernel kernel(grid);
  for (std::size_t p = 0; p < grains.count; ++p) {
    const double v = std::numbers::pi * grains.radius[p] * grains.radius[p];
    const TentStencil s = stencils ? (*stencils)[p] : kernel(grains.x[p], grains.z[p]);
    double fx = 0.0, fz = 0.0;
    for (int j = 0; j < 4; ++j) {
      fx -= s.weight[j] * ax[s.cell[j]];
      fz -= s.weight[j] * az[s.cell[j]];
    }
    out.fx[p] += v * fx;
    out.fz[p] += v * fz;
  }
}

}  // namespace liqcrit::sim::fluid
