// Face transmissibilities of the Darcy flux q = -(k/eta) grad P with harmonic face
// permeabilities (darcy_flux.hpp). Units: m^2/(Pa s) per metre of thickness.
#include "liqcrit/sim/fluid/darcy_flux.hpp"

namespace liqcrit::sim::fluid {

void computeTransmissibilities(const FluidGrid& grid, const std::vector<double>& k,
                               double viscosity, bool drainedBottom, bool drainedTop,
                               FaceTransmissibilities& out) {
  const std::size_t n = grid.cells();
  out.east.assign(n, 0.0);
  out.north.assign(n, 0.0);
  out.bottomWall.assign(static_cast<std::size_t>(grid.nx), 0.0);
  out.topWall.assign(static_cast<std::size_t>(grid.nx), 0.0);
  const double dx = grid.dx(), dz = grid.dz();
  const double geomX = dz / dx;  // face length / centre distance, x faces
  const double geomZ = dx / dz;
  for (int kz = 0; kz < grid.nz; ++kz) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.index(kz, i);
      // nx == 1: the east face wraps onto the same cell and carries no flux.
      if (grid.nx > 1) {
        const std::size_t e = grid.index(kz, (i + 1) % grid.nx);
        out.east[c] = harmonicMean(k[c], k[e]) / viscosity * geomX;
      }
      if (kz + 1 < grid.nz) {
        out.north[c] = harmonicMean(k[c], k[grid.index(kz + 1, i)]) / viscosity * geomZ;
      }
    }
  }
  for (int i = 0; i < grid.nx; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (drainedBottom) out.bottomWall[ui] = k[grid.index(0, i)] / viscosity * dx / (0.5 * dz);
    if (drainedTop) out.topWall[ui] = k[grid.index(grid.nz - 1, i)] / viscosity * dx / (0.5 * dz);
  }
}

}  // namespace liqcrit::sim::fluid
