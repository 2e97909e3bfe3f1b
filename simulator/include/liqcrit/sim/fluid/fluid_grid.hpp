// The pressure grid: nx x nz cells of uniform size, periodic in x over [0, lx), spanning the
// current layer in z from the bottom wall to the (moving) top wall. The cell count stays fixed
// for a run; when the top wall moves the cells stretch (dz = height / nz). Values are stored
// row-major [z][x], cell-centred, as everywhere in liqcrit (docs/physics.md section 2).
#pragma once

#include <cmath>
#include <cstddef>

namespace liqcrit::sim::fluid {

struct FluidGrid {
  int nx = 1;
  int nz = 1;
  double lx = 1.0;       // periodic length, m
  double zBottom = 0.0;  // m
  double zTop = 1.0;     // m

  double dx() const { return lx / nx; }
  double height() const { return zTop - zBottom; }
  double dz() const { return height() / nz; }
  double cellArea() const { return dx() * dz(); }
  std::size_t cells() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz); }
  std::size_t index(int k, int i) const {
    return static_cast<std::size_t>(k) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  }
  double xCentre(int i) const { return (i + 0.5) * dx(); }
  double zCentre(int k) const { return zBottom + (k + 0.5) * dz(); }

  // Cells of about `cellSize` (the paper: two grain diameters): nx = round(lx / cellSize),
  // nz = round(height / cellSize), each at least 1.
  static FluidGrid forLayer(double lx, double zBottom, double zTop, double cellSize);
};

// Whether a grid read from a checkpoint has the shape of the one built for the scene: the same
// cells and period, and walls at finite heights in order (they follow the layer, so may move).
inline bool sameGridShape(const FluidGrid& loaded, const FluidGrid& built) {
  return loaded.nx == built.nx && loaded.nz == built.nz && loaded.lx == built.lx &&
         std::isfinite(loaded.zBottom) && std::isfinite(loaded.zTop) &&
         loaded.zTop > loaded.zBottom;
}

}  // namespace liqcrit::sim::fluid
