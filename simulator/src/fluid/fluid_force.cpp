// Fluid force on grains F_i = -V_i grad(P)(x_i) / (1 - Phi), N per metre, interpolated with the
// tent kernel of the deposit; cell-centred gradient with wall ghost values (fluid_force.hpp).
// Reference: McNamara et al. (2000); Goren et al. (2011).
#include "liqcrit/sim/fluid/fluid_force.hpp"

#include <cstring>
#include <numbers>

#include "liqcrit/sim/fluid/solid_fields.hpp"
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

void scaledPressureGradient(const FluidGrid& grid, const std::vector<double>& gx,
                            const std::vector<double>& gz, const std::vector<double>& solidFraction,
                            std::vector<double>& out) {
  const PaddedGrid pad(grid);
  const std::size_t nx = pad.nx, nz = pad.nz, w = pad.width();
  out.resize(2 * pad.cells());
  double* a = out.data();
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t c = k * nx + i, q = pad.index(k, i);
      const double rho = solidFraction[c];
      const double inv = rho > 0.0 ? 1.0 / rho : 0.0;
      a[2 * q] = gx[c] * inv;
      a[2 * q + 1] = gz[c] * inv;
    }
  }
  // Ghosts: the periodic images in x, then the boundary rows beyond the walls (the fold).
  for (std::size_t row = 1; row <= nz; ++row) {
    const std::size_t r = row * w;
    for (std::size_t m = 0; m < 2; ++m) {
      a[2 * r + m] = a[2 * (r + nx) + m];
      a[2 * (r + nx + 1) + m] = a[2 * (r + 1) + m];
    }
  }
  for (std::size_t col = 0; col < w; ++col) {
    for (std::size_t m = 0; m < 2; ++m) {
      a[2 * col + m] = a[2 * (w + col) + m];
      a[2 * ((nz + 1) * w + col) + m] = a[2 * (nz * w + col) + m];
    }
  }
}

namespace {

// (grad_x P / rho, grad_z P / rho) of one padded cell as a two-double vector (lane-wise IEEE
// arithmetic, as in the deposit).
typedef double Double2 __attribute__((vector_size(16)));

inline Double2 load2(const double* p) {
  Double2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

}  // namespace

void addFluidForcesRange(const FluidGrid& grid, const std::vector<double>& scaledGradient,
                         const StencilArrays& s, std::size_t first, std::size_t last,
                         GrainForcesOut out) {
  const double* a = scaledGradient.data();
  const std::size_t row = 2 * PaddedGrid(grid).width();
  const std::uint32_t* base = s.base.data();
  const double* sfx = s.fx.data();
  const double* sfz = s.fz.data();
  const double* area = s.area.data();
  double* ox = out.fx;
  double* oz = out.fz;
  for (std::size_t p = first; p < last; ++p) {
    const double fx = sfx[p], fz = sfz[p];
    const double* lo = a + 2 * static_cast<std::size_t>(base[p]);
    const double* hi = lo + row;
    // Bilinear in x within each row, then in z: the same weights as the deposit.
    const Double2 low = load2(lo) * (1.0 - fx) + load2(lo + 2) * fx;
    const Double2 high = load2(hi) * (1.0 - fx) + load2(hi + 2) * fx;
    const Double2 f = (low * (1.0 - fz) + high * fz) * area[p];
    ox[p - first] -= f[0];
    oz[p - first] -= f[1];
  }
}

void addFluidForces(const FluidGrid& grid, const std::vector<double>& gx,
                    const std::vector<double>& gz, const std::vector<double>& solidFraction,
                    const GrainsView& grains, GrainForcesOut out, const StencilArrays* stencils) {
  thread_local std::vector<double> scaled;
  thread_local StencilArrays scratch;
  scaledPressureGradient(grid, gx, gz, solidFraction, scaled);
  if (!stencils) {
    const TentKernel kernel(grid);
    kernel(grains.count, grains.x, grains.z, scratch);
    grainAreas(grid, grains, scratch.area.data());
    stencils = &scratch;
  }
  addFluidForcesRange(grid, scaled, *stencils, 0, grains.count, out);
}

}  // namespace liqcrit::sim::fluid
