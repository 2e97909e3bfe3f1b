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
// notes/physics.md section 1.4.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "liqcrit/sim/fluid/fluid_grid.hpp"

namespace liqcrit::sim::fluid {

struct TentStencil {
  std::array<std::size_t, 4> cell{};
  std::array<double, 4> weight{};
};

// The kernel for one grid state: spacings inverted once, no division or modulo per grain (this
// runs twice per grain per fluid step).
class TentKernel {
 public:
  explicit TentKernel(const FluidGrid& grid)
      : nx_(grid.nx),
        nz_(grid.nz),
        invDx_(1.0 / grid.dx()),
        invDz_(1.0 / grid.dz()),
        zBottom_(grid.zBottom),
        zTop_(grid.zTop) {}

  TentStencil operator()(double x, double z) const {
    const double sx = x * invDx_ - 0.5;
    const double fx0 = std::floor(sx);
    const double fx = sx - fx0;
    long ix0 = static_cast<long>(fx0);
    if (ix0 < 0 || ix0 >= nx_) {  // outside the box: wrap (rare: x is wrapped at rebuilds)
      ix0 %= nx_;
      if (ix0 < 0) ix0 += nx_;
    }
    const long ix1 = ix0 + 1 == nx_ ? 0 : ix0 + 1;
    const double zc = z < zBottom_ ? zBottom_ : (z > zTop_ ? zTop_ : z);
    const double sz = (zc - zBottom_) * invDz_ - 0.5;
    const double fz0 = std::floor(sz);
    const double fz = sz - fz0;
    const long k = static_cast<long>(fz0);
    const long kz0 = k < 0 ? 0 : (k > nz_ - 1 ? nz_ - 1 : k);  // fold ghost rows onto walls
    const long kz1 = k + 1 < 0 ? 0 : (k + 1 > nz_ - 1 ? nz_ - 1 : k + 1);
    TentStencil s;
    s.cell = {static_cast<std::size_t>(kz0 * nx_ + ix0), static_cast<std::size_t>(kz0 * nx_ + ix1),
              static_cast<std::size_t>(kz1 * nx_ + ix0), static_cast<std::size_t>(kz1 * nx_ + ix1)};
    s.weight = {(1.0 - fx) * (1.0 - fz), fx * (1.0 - fz), (1.0 - fx) * fz, fx * fz};
    return s;
  }

 private:
  long nx_, nz_;
  double invDx_, invDz_, zBottom_, zTop_;
};

// Convenience for one position (tests, diagnostics).
inline TentStencil tentStencil(const FluidGrid& grid, double x, double z) {
  return TentKernel(grid)(x, z);
}

}  // namespace liqcrit::sim::fluid
