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
  gz.resize(grid.cells());
  const double dx = grid.dx(), dz = grid.dz();
  const double halfPerDx = 0.5 / dx, halfPerDz = 0.5 / dz;
  for (int kz = 0; kz < grid.nz; ++kz) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.index(kz, i);
      if (grid.nx > 1) {
        // Periodic neighbours without a modulo per cell.
        const double pe = p[i + 1 < grid.nx ? c + 1 : grid.index(kz, 0)];
        const double pw = p[i > 0 ? c - 1 : grid.index(kz, grid.nx - 1)];
        gx[c] = (pe - pw) * halfPerDx;
      }
      // Ghost = boundary cell (adjoint of the divergence with wall face velocities).
      const double pn = kz + 1 < grid.nz ? p[grid.index(kz + 1, i)] : p[c];
      const double ps = kz > 0 ? p[grid.index(kz - 1, i)] : p[c];
      gz[c] = (pn - ps) * halfPerDz;
    }
  }
}

void addFluidForces(const FluidGrid& grid, const std::vector<double>& gx,
                    const std::vector<double>& gz, const std::vector<double>& solidFraction,
                    const GrainsView& grains, GrainForcesOut out, const StencilArrays* stencils) {
  // Per cell grad P / rho once, x and z interleaved; a cell a grain deposits on has
  // rho >= w V / A > 0 unless w = 0, so an empty cell (rho = 0) never receives weight and its
  // value is irrelevant.
  thread_local std::vector<double> acc;
  thread_local StencilArrays scratch;
  const std::size_t n = grid.cells();
  acc.resize(2 * n);
  double* a = acc.data();
  for (std::size_t c = 0; c < n; ++c) {
    const double rho = solidFraction[c];
    const double inv = rho > 0.0 ? 1.0 / rho : 0.0;
    a[2 * c] = gx[c] * inv;
    a[2 * c + 1] = gz[c] * inv;
  }
  if (!stencils) {
    const TentKernel kernel(grid);
    kernel(grains.count, grains.x, grains.z, scratch);
    stencils = &scratch;
  }
  const StencilArrays& s = *stencils;
  const std::uint32_t* c0 = s.col0.data();
  const std::uint32_t* c1 = s.col1.data();
  const std::uint32_t* r0 = s.row0.data();
  const std::uint32_t* r1 = s.row1.data();
  for (std::size_t p = 0; p < grains.count; ++p) {
    const double fx = s.fx[p], fz = s.fz[p];
    const double* a00 = a + 2 * (r0[p] + c0[p]);
    const double* a01 = a + 2 * (r0[p] + c1[p]);
    const double* a10 = a + 2 * (r1[p] + c0[p]);
    const double* a11 = a + 2 * (r1[p] + c1[p]);
    // Bilinear in x within each row, then in z: the same weights as the deposit.
    const double lowX = (1.0 - fx) * a00[0] + fx * a01[0];
    const double lowZ = (1.0 - fx) * a00[1] + fx * a01[1];
    const double highX = (1.0 - fx) * a10[0] + fx * a11[0];
    const double highZ = (1.0 - fx) * a10[1] + fx * a11[1];
    const double v = std::numbers::pi * grains.radius[p] * grains.radius[p];
    out.fx[p] -= v * ((1.0 - fz) * lowX + fz * highX);
    out.fz[p] -= v * ((1.0 - fz) * lowZ + fz * highZ);
  }
}

}  // namespace liqcrit::sim::fluid
