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

namespace {

// sum w V, sum w V vx, sum w V vz interleaved per cell (one cache line touched per cell and
// grain) -> rho, ux, uz.
void normalise(const FluidGrid& grid, const std::vector<double>& acc, SolidFields& out) {
  const std::size_t n = grid.cells();
  out.solidFraction.resize(n);
  out.ux.resize(n);
  out.uz.resize(n);
  const double inverseArea = 1.0 / grid.cellArea();
  for (std::size_t c = 0; c < n; ++c) {
    const double wv = acc[4 * c];
    const double inv = wv > 0.0 ? 1.0 / wv : 0.0;
    out.ux[c] = acc[4 * c + 1] * inv;
    out.uz[c] = acc[4 * c + 2] * inv;
    out.solidFraction[c] = wv * inverseArea;
  }
}

inline void accumulate(double* a, std::size_t row0, std::size_t row1, std::size_t col0,
                       std::size_t col1, double fx, double fz, double v, double vx, double vz) {
  const auto add = [a, vx, vz](std::size_t cell, double wv) {
    double* q = a + 4 * cell;
    q[0] += wv;
    q[1] += wv * vx;
    q[2] += wv * vz;
  };
  const double vLow = v * (1.0 - fz), vHigh = v * fz;
  add(row0 + col0, vLow * (1.0 - fx));
  add(row0 + col1, vLow * fx);
  add(row1 + col0, vHigh * (1.0 - fx));
  add(row1 + col1, vHigh * fx);
}

}  // namespace

void depositSolid(const FluidGrid& grid, const GrainsView& grains, SolidFields& out,
                  StencilArrays* stencils) {
  thread_local StencilArrays scratch;
  thread_local std::vector<double> acc;
  StencilArrays& s = stencils ? *stencils : scratch;
  s.resize(grains.count);
  acc.assign(4 * grid.cells(), 0.0);
  const TentKernel kernel(grid);
  const long nx = kernel.nx();
  // One pass: each grain's stencil is computed, kept for the forces and deposited.
  for (std::size_t p = 0; p < grains.count; ++p) {
    TentKernel::Corners r;
    kernel.corners(grains.x[p], grains.z[p], r);
    const auto c0 = static_cast<std::uint32_t>(r.ix0), c1 = static_cast<std::uint32_t>(r.ix1);
    const auto r0 = static_cast<std::uint32_t>(r.kz0 * nx),
               r1 = static_cast<std::uint32_t>(r.kz1 * nx);
    s.col0[p] = c0;
    s.col1[p] = c1;
    s.row0[p] = r0;
    s.row1[p] = r1;
    s.fx[p] = r.fx;
    s.fz[p] = r.fz;
    accumulate(acc.data(), r0, r1, c0, c1, r.fx, r.fz,
               std::numbers::pi * grains.radius[p] * grains.radius[p], grains.vx[p], grains.vz[p]);
  }
  normalise(grid, acc, out);
}

void depositSolid(const FluidGrid& grid, const GrainsView& grains, const StencilArrays& s,
                  SolidFields& out) {
  thread_local std::vector<double> acc;
  acc.assign(4 * grid.cells(), 0.0);
  for (std::size_t p = 0; p < grains.count; ++p)
    accumulate(acc.data(), s.row0[p], s.row1[p], s.col0[p], s.col1[p], s.fx[p], s.fz[p],
               std::numbers::pi * grains.radius[p] * grains.radius[p], grains.vx[p], grains.vz[p]);
  normalise(grid, acc, out);
}

}  // namespace liqcrit::sim::fluid
