// Source term s = div(u_s), 1/s, from face-averaged deposited solid velocities with the wall
// velocities on the wall faces (solid_divergence.hpp). Reference: Goren et al. (2010).
#include "liqcrit/sim/fluid/solid_divergence.hpp"

namespace liqcrit::sim::fluid {

void computeSolidDivergence(const FluidGrid& grid, const SolidFields& solid,
                            const WallsState& walls, std::vector<double>& divergence) {
  divergence.assign(grid.cells(), 0.0);
  const double dx = grid.dx(), dz = grid.dz();
  for (int kz = 0; kz < grid.nz; ++kz) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.index(kz, i);
      // Periodic neighbours without a modulo per cell.
      const std::size_t e = i + 1 < grid.nx ? c + 1 : grid.index(kz, 0);
      const std::size_t w = i > 0 ? c - 1 : grid.index(kz, grid.nx - 1);
      const double uEast = 0.5 * (solid.ux[c] + solid.ux[e]);
      const double uWest = 0.5 * (solid.ux[c] + solid.ux[w]);
      const double wNorth =
          kz + 1 < grid.nz ? 0.5 * (solid.uz[c] + solid.uz[grid.index(kz + 1, i)]) : walls.vzTop;
      const double wSouth =
          kz > 0 ? 0.5 * (solid.uz[c] + solid.uz[grid.index(kz - 1, i)]) : walls.vzBottom;
      divergence[c] = (uEast - uWest) / dx + (wNorth - wSouth) / dz;
    }
  }
}

}  // namespace liqcrit::sim::fluid
