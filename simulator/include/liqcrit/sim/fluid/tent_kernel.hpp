// The grain <-> grid kernel: bilinear tent ("cloud in cell") weights on cell centres.
//
//   w_c(x_p) = (1 - |x_p - X_c| / dx) (1 - |z_p - Z_c| / dz)   for |x_p - X_c| < dx, |z_p - Z_c| <
//   dz
//
// Periodic in x. In z the weight that would fall on a ghost cell beyond a wall is folded back
// onto the boundary cell, so the four weights always sum to 1 (partition of unity: deposited
// solid area and the total fluid force are exact sums), and they are continuous in the grain
// position (no jump when a grain crosses a cell boundary, hence a solid fraction continuous in
// time). Centres outside [zBottom, zTop] are clamped to the wall for the kernel.
// Reference: McNamara, Flekkoy & Maloy (2000); Damsgaard's sphere (findDarcyPorositiesLinear);
// docs/physics.md section 1.4.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "liqcrit/sim/fluid/fluid_grid.hpp"

namespace liqcrit::sim::fluid {

struct TentStencil {
  std::array<std::size_t, 4> cell{};
  std::array<double, 4> weight{};
};

// The padded grid of the batched kernel: one ghost column on each side (the periodic images of
// the last and first columns) and one ghost row beyond each wall, (nx + 2) x (nz + 2) cells,
// row-major. Padded cell (k + 1, i + 1) is real cell (k, i). On it every stencil is the four
// cells base, base + 1, base + width, base + width + 1: no wrap and no wall fold per grain. A
// deposit onto the padded grid is folded back onto the real cells afterwards (ghost columns onto
// their periodic images, ghost rows onto the boundary rows: the fold of the scalar kernel), and
// values interpolated from it see the periodic image or the boundary row in the ghosts.
struct PaddedGrid {
  explicit PaddedGrid(const FluidGrid& g) : nx(g.nx), nz(g.nz) {}
  std::size_t nx, nz;
  std::size_t width() const { return nx + 2; }
  std::size_t cells() const { return (nx + 2) * (nz + 2); }
  std::size_t index(std::size_t k, std::size_t i) const { return (k + 1) * width() + i + 1; }
};

// The stencils of many grains on the padded grid, structure of arrays (index = grain): the
// padded index of the lower-left cell and the fractional offsets fx, fz in [0, 1]. The weights of
// base, base + 1, base + width, base + width + 1 are (1-fx)(1-fz), fx(1-fz), (1-fx)fz, fx fz.
// Computed once per fluid step and shared by the deposit and the force interpolation.
// `area` is the grain's V as deposited (pi r^2, or the part inside the walls when clipped), for
// the forces.
struct StencilArrays {
  std::vector<std::uint32_t> base;
  std::vector<double> fx, fz, area;
  std::size_t size() const { return fx.size(); }
  void resize(std::size_t n) {
    base.resize(n);
    fx.resize(n);
    fz.resize(n);
    area.resize(n);
  }
};

// The kernel for one grid state: spacings inverted once, no division or modulo per grain (this
// runs once per grain per fluid step).
class TentKernel {
 public:
  explicit TentKernel(const FluidGrid& grid)
      : nx_(grid.nx),
        nz_(grid.nz),
        lx_(grid.lx),
        invDx_(1.0 / grid.dx()),
        invDz_(1.0 / grid.dz()),
        zBottom_(grid.zBottom),
        zTop_(grid.zTop) {}

  TentStencil operator()(double x, double z) const {
    Corners r;
    corners(x, z, r);
    TentStencil s;
    const auto nx = static_cast<std::size_t>(nx_);
    s.cell = {static_cast<std::size_t>(r.kz0) * nx + static_cast<std::size_t>(r.ix0),
              static_cast<std::size_t>(r.kz0) * nx + static_cast<std::size_t>(r.ix1),
              static_cast<std::size_t>(r.kz1) * nx + static_cast<std::size_t>(r.ix0),
              static_cast<std::size_t>(r.kz1) * nx + static_cast<std::size_t>(r.ix1)};
    s.weight = {(1.0 - r.fx) * (1.0 - r.fz), r.fx * (1.0 - r.fz), (1.0 - r.fx) * r.fz, r.fx * r.fz};
    return s;
  }

  // Stencils of n grains at (x[p], z[p]) on the padded grid into out (resized to n), in a loop
  // without branches (vectorised; tent_kernel.cpp). In padded coordinates s = x / dx + 1/2 the
  // centre of padded column j is at s = j + 1/2, so the lower-left column is floor(s), with s
  // brought into [0, nx] by one period; z is clamped to the walls, s_z in [1/2, nz + 1/2], so the
  // stencil never leaves the ghost rows. Positions more than a period outside the box (the
  // World's leave it by less than the skin) are wrapped into it first.
  void operator()(std::size_t n, const double* x, const double* z, StencilArrays& out) const;

  // One grain's stencil in index form: columns ix0, ix1, rows kz0, kz1 (after the wall fold) and
  // the fractional offsets.
  struct Corners {
    long ix0, ix1, kz0, kz1;
    double fx, fz;
  };
  // floor(s) by truncation of s + 1, corrected where s + 1 rounded up to the next integer: the
  // same value as std::floor for s >= -1 (every clamped z, every x inside the box) without the
  // call; x further outside takes std::floor.
  static long floorAbove(double s) {
    long i = static_cast<long>(s + 1.0) - 1;
    if (s - static_cast<double>(i) < 0.0) --i;
    return i;
  }

  void corners(double x, double z, Corners& r) const {
    const double sx = x * invDx_ - 0.5;
    long ix0 = sx >= -1.0 ? floorAbove(sx) : static_cast<long>(std::floor(sx));
    r.fx = sx - static_cast<double>(ix0);
    if (ix0 == -1) {
      ix0 = nx_ - 1;
    } else if (ix0 >= nx_ || ix0 < 0) {  // outside the box: wrap (x is wrapped at rebuilds)
      ix0 %= nx_;
      if (ix0 < 0) ix0 += nx_;
    }
    r.ix0 = ix0;
    r.ix1 = ix0 + 1 == nx_ ? 0 : ix0 + 1;
    const double zc = z < zBottom_ ? zBottom_ : (z > zTop_ ? zTop_ : z);
    const double sz = (zc - zBottom_) * invDz_ - 0.5;  // >= -0.5
    const long k = floorAbove(sz);
    r.fz = sz - static_cast<double>(k);
    r.kz0 = k < 0 ? 0 : (k > nz_ - 1 ? nz_ - 1 : k);  // fold ghost rows onto walls
    r.kz1 = k + 1 < 0 ? 0 : (k + 1 > nz_ - 1 ? nz_ - 1 : k + 1);
  }

 private:
  long nx_, nz_;
  double lx_, invDx_, invDz_, zBottom_, zTop_;
};

// Convenience for one position (tests, diagnostics).
inline TentStencil tentStencil(const FluidGrid& grid, double x, double z) {
  return TentKernel(grid)(x, z);
}

}  // namespace liqcrit::sim::fluid
