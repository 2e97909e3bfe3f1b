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
#include <cstddef>

#include "liqcrit/sim/fluid/fluid_grid.hpp"

namespace liqcrit::sim::fluid {

struct TentStencil {
  std::array<std::size_t, 4> cell{};
  std::array<double, 4> weight{};
};

TentStencil tentStencil(const FluidGrid& grid, double x, double z);

}  // namespace liqcrit::sim::fluid
