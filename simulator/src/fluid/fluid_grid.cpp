// Pressure-grid geometry (fluid_grid.hpp).
#include "liqcrit/sim/fluid/fluid_grid.hpp"

#include <algorithm>
#include <cmath>

namespace liqcrit::sim::fluid {

FluidGrid FluidGrid::forLayer(double lx, double zBottom, double zTop, double cellSize) {
  FluidGrid g;
  g.lx = lx;
  g.zBottom = zBottom;
  g.zTop = zTop;
  g.nx = std::max(1, static_cast<int>(std::lround(lx / cellSize)));
  g.nz = std::max(1, static_cast<int>(std::lround((zTop - zBottom) / cellSize)));
  return g;
}

}  // namespace liqcrit::sim::fluid
