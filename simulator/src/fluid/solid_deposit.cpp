// Solid fraction and solid velocity deposited with the tent kernel:
//   rho_c = sum_p w_c V_p / A_c,  u_s,c = sum_p w_c V_p v_p / sum_p w_c V_p   (solid_fields.hpp)
// Units: rho dimensionless (2D), u in m/s. Reference: McNamara et al. (2000).
#include <numbers>

#include "liqcrit/sim/fluid/solid_fields.hpp"

namespace liqcrit::sim::fluid {

double solidArea(const GrainsView& grains) {
  double a = 0.0;
  for (std::size_t p = 0; p < grains.count; ++p) a += grains.radius[p] * grains.radius[p];
  return std::numbers::pi * a;
}

void depositSolid(const FluidGrid& grid, const GrainsView& grains, SolidFields& out,
                  StencilArrays* stencils) {
  thread_local StencilArrays scratch;
  StencilArrays& s = stencils ? *stencils : scratch;
  const TentKernel kernel(grid);
  kernel(grains.count, grains.x, grains.z, s);
  depositSolid(grid, grains, s, out);
}

void depositSolid(const FluidGrid& grid, const GrainsView& grains, const StencilArrays& s,
                  SolidFields& out) {
  const std::size_t n = grid.cells();
  // Accumulate sum w V, sum w V vx, sum w V vz interleaved per cell (one cache line touched per
  // cell and grain), then normalise.
  thread_local std::vector<double> acc;
  acc.assign(4 * n, 0.0);
  double* a = acc.data();
  const std::uint32_t* c0 = s.col0.data();
  const std::uint32_t* c1 = s.col1.data();
  const std::uint32_t* r0 = s.row0.data();
  const std::uint32_t* r1 = s.row1.data();
  const double* fxs = s.fx.data();
  const double* fzs = s.fz.data();
  const auto add = [a](std::size_t cell, double wv, double vx, double vz) {
    double* q = a + 4 * cell;
    q[0] += wv;
    q[1] += wv * vx;
    q[2] += wv * vz;
  };
  for (std::size_t p = 0; p < grains.count; ++p) {
    const double v = std::numbers::pi * grains.radius[p] * grains.radius[p];
    const double fx = fxs[p], fz = fzs[p];
    const double vLow = v * (1.0 - fz), vHigh = v * fz;
    const double vx = grains.vx[p], vz = grains.vz[p];
    add(r0[p] + c0[p], vLow * (1.0 - fx), vx, vz);
    add(r0[p] + c1[p], vLow * fx, vx, vz);
    add(r1[p] + c0[p], vHigh * (1.0 - fx), vx, vz);
    add(r1[p] + c1[p], vHigh * fx, vx, vz);
  }
  out.solidFraction.resize(n);
  out.ux.resize(n);
  out.uz.resize(n);
  const double inverseArea = 1.0 / grid.cellArea();
  for (std::size_t c = 0; c < n; ++c) {
    const double wv = a[4 * c];
    const double inv = wv > 0.0 ? 1.0 / wv : 0.0;
    out.ux[c] = a[4 * c + 1] * inv;
    out.uz[c] = a[4 * c + 2] * inv;
    out.solidFraction[c] = wv * inverseArea;
  }
}

}  // namespace liqcrit::sim::fluid
