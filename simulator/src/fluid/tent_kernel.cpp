// Tent (bilinear) kernel with periodic x and folded walls in z: see tent_kernel.hpp for the
// equation and the reason for folding.
#include "liqcrit/sim/fluid/tent_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace liqcrit::sim::fluid {

TentStencil tentStencil(const FluidGrid& grid, double x, double z) {
  // x: position in cell-centre units, wrapped into [0, nx).
  const double sx = x / grid.dx() - 0.5;
  const double fx0 = std::floor(sx);
  const double fx = sx - fx0;
  long ix0 = static_cast<long>(fx0) % grid.nx;
  if (ix0 < 0) ix0 += grid.nx;
  const long ix1 = (ix0 + 1) % grid.nx;

  // z: clamp the centre to the domain, then fold ghost rows onto the boundary rows.
  const double zc = std::clamp(z, grid.zBottom, grid.zTop);
  const double sz = (zc - grid.zBottom) / grid.dz() - 0.5;
  const double fz0 = std::floor(sz);
  const double fz = sz - fz0;
  const long kz0 = std::clamp(static_cast<long>(fz0), 0L, static_cast<long>(grid.nz - 1));
  const long kz1 = std::clamp(static_cast<long>(fz0) + 1, 0L, static_cast<long>(grid.nz - 1));

  const auto idx = [&](long k, long i) {
    return static_cast<std::size_t>(k) * static_cast<std::size_t>(grid.nx) +
           static_cast<std::size_t>(i);
  };
  TentStencil s;
  s.cell = {idx(kz0, ix0), idx(kz0, ix1), idx(kz1, ix0), idx(kz1, ix1)};
  s.weight = {(1.0 - fx) * (1.0 - fz), fx * (1.0 - fz), (1.0 - fx) * fz, fx * fz};
  return s;
}

}  // namespace liqcrit::sim::fluid
