// Solid fraction and solid velocity deposited with the tent kernel:
//   rho_c = sum_p w_c V_p / A_c,  u_s,c = sum_p w_c V_p v_p / sum_p w_c V_p   (solid_fields.hpp)
// Units: rho dimensionless (2D), u in m/s. Reference: McNamara et al. (2000).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "liqcrit/sim/fluid/solid_fields.hpp"

namespace liqcrit::sim::fluid {

double discAreaInside(double r, double h) {
  if (h >= r) return std::numbers::pi * r * r;
  if (h <= -r) return 0.0;
  return r * r * std::acos(-h / r) + h * std::sqrt(r * r - h * h);
}

double solidArea(const GrainsView& grains) {
  double a = 0.0;
  for (std::size_t p = 0; p < grains.count; ++p) a += grains.radius[p] * grains.radius[p];
  return std::numbers::pi * a;
}

void grainAreas(const FluidGrid& grid, const GrainsView& grains, double* area) {
  const double* r = grains.radius;
  for (std::size_t p = 0; p < grains.count; ++p) area[p] = std::numbers::pi * r[p] * r[p];
  if (!grains.clipToWalls) return;
  for (std::size_t p = 0; p < grains.count; ++p) {
    const double z = grains.z[p];
    const double inside = std::min(z - grid.zBottom, grid.zTop - z);
    if (inside < r[p]) area[p] = discAreaInside(r[p], inside);
  }
}

namespace {

// The deposit accumulates (sum w V, sum w V vx | sum w V vz, 0) per padded cell, four doubles,
// the first two as one two-double vector (GCC/Clang vector extension: lane-wise IEEE arithmetic,
// the same bits as scalar code; two doubles are what every x86-64 has), four cells per grain,
// no wrap or fold per grain.
typedef double Double2 __attribute__((vector_size(16)));
constexpr std::size_t kPerCell = 4;

// p[0, 1] += v, p[2] += w.
inline void addTo(double* p, Double2 v, double w) {
  Double2 q;
  std::memcpy(&q, p, sizeof q);
  q += v;
  std::memcpy(p, &q, sizeof q);
  p[2] += w;
}

inline void accumulate(double* a, std::size_t width, std::uint32_t base, double fx, double fz,
                       double v, double vx, double vz) {
  const Double2 u = {v, v * vx};
  const double uz = v * vz;
  const Double2 lo = u * (1.0 - fz), hi = u * fz;  // the two rows, then the two columns
  const double loZ = uz * (1.0 - fz), hiZ = uz * fz;
  double* q = a + kPerCell * base;
  double* r = q + kPerCell * width;
  const double gx = 1.0 - fx;
  addTo(q, lo * gx, loZ * gx);
  addTo(q + kPerCell, lo * fx, loZ * fx);
  addTo(r, hi * gx, hiZ * gx);
  addTo(r + kPerCell, hi * fx, hiZ * fx);
}

// All grains, in two interleaved streams (grains p and p + n/2: far apart in the spatially sorted
// order, so their cells differ and one grain's additions need not wait for the other's). The
// order of the additions into each cell is fixed, so the result is deterministic.
void accumulateAll(double* a, std::size_t width, const StencilArrays& s, const GrainsView& g) {
  const std::uint32_t* base = s.base.data();
  const double *fx = s.fx.data(), *fz = s.fz.data(), *area = s.area.data();
  const std::size_t n = g.count, half = n / 2;
  for (std::size_t p = 0; p < half; ++p) {
    accumulate(a, width, base[p], fx[p], fz[p], area[p], g.vx[p], g.vz[p]);
    const std::size_t q = p + half;
    accumulate(a, width, base[q], fx[q], fz[q], area[q], g.vx[q], g.vz[q]);
  }
  for (std::size_t p = 2 * half; p < n; ++p)
    accumulate(a, width, base[p], fx[p], fz[p], area[p], g.vx[p], g.vz[p]);
}

using Acc = std::vector<double>;

// Folds the padded sums onto the real cells (ghost columns onto their periodic images, then
// ghost rows onto the boundary rows) and normalises: rho, ux, uz.
void foldAndNormalise(const FluidGrid& grid, Acc& acc, SolidFields& out) {
  const PaddedGrid pad(grid);
  const std::size_t w = pad.width(), nx = pad.nx, nz = pad.nz;
  auto cell = [&](std::size_t row, std::size_t col) {
    return acc.data() + kPerCell * (row * w + col);
  };
  auto addInto = [](double* to, const double* from) {
    for (std::size_t m = 0; m < 3; ++m) to[m] += from[m];
  };
  for (std::size_t row = 0; row < nz + 2; ++row) {
    addInto(cell(row, 1), cell(row, nx + 1));  // right ghost = column 0
    addInto(cell(row, nx), cell(row, 0));      // left ghost = column nx - 1
  }
  for (std::size_t col = 1; col <= nx; ++col) {
    addInto(cell(1, col), cell(0, col));        // below the bottom wall -> row 0
    addInto(cell(nz, col), cell(nz + 1, col));  // above the top wall -> row nz - 1
  }
  const std::size_t n = grid.cells();
  out.solidFraction.resize(n);
  out.ux.resize(n);
  out.uz.resize(n);
  const double inverseArea = 1.0 / grid.cellArea();
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double* q = cell(k + 1, i + 1);
      const std::size_t c = k * nx + i;
      const double inv = q[0] > 0.0 ? 1.0 / q[0] : 0.0;
      out.ux[c] = q[1] * inv;
      out.uz[c] = q[2] * inv;
      out.solidFraction[c] = q[0] * inverseArea;
    }
  }
}

}  // namespace

void depositSolid(const FluidGrid& grid, const GrainsView& grains, SolidFields& out,
                  StencilArrays* stencils) {
  thread_local StencilArrays scratch;
  thread_local Acc acc;
  StencilArrays& s = stencils ? *stencils : scratch;
  s.resize(grains.count);
  const PaddedGrid pad(grid);
  acc.assign(kPerCell * pad.cells(), 0.0);
  // Two passes: the stencils and areas (independent per grain), then the accumulation.
  const TentKernel kernel(grid);
  kernel(grains.count, grains.x, grains.z, s);
  grainAreas(grid, grains, s.area.data());
  accumulateAll(acc.data(), pad.width(), s, grains);
  foldAndNormalise(grid, acc, out);
}

void depositSolid(const FluidGrid& grid, const GrainsView& grains, const StencilArrays& s,
                  SolidFields& out) {
  thread_local Acc acc;
  const PaddedGrid pad(grid);
  acc.assign(kPerCell * pad.cells(), 0.0);
  accumulateAll(acc.data(), pad.width(), s, grains);
  foldAndNormalise(grid, acc, out);
}

}  // namespace liqcrit::sim::fluid
