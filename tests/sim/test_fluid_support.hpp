// Grain packings for the pore-fluid tests: seeded (liqcrit::Rng), owning arrays with a view.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "liqcrit/rng.hpp"
#include "liqcrit/sim/fluid/fluid_grid.hpp"
#include "liqcrit/sim/fluid/grains_view.hpp"

namespace liqcrit::test {

struct TestGrains {
  std::vector<double> x, z, r, vx, vz, fx, fz;
  sim::fluid::GrainsView view() const {
    return {x.size(), x.data(), z.data(), r.data(), vx.data(), vz.data()};
  }
  sim::fluid::GrainForcesOut forces() {
    fx.assign(x.size(), 0.0);
    fz.assign(x.size(), 0.0);
    return {fx.data(), fz.data()};
  }
  void add(double xi, double zi, double ri) {
    x.push_back(xi);
    z.push_back(zi);
    r.push_back(ri);
    vx.push_back(0.0);
    vz.push_back(0.0);
  }
};

// One grain at every cell centre with 2D solid fraction `solid` (rho = pi r^2 / A exactly).
inline TestGrains cellCentredGrains(const sim::fluid::FluidGrid& g, double solid) {
  TestGrains t;
  const double r = std::sqrt(solid * g.cellArea() / std::numbers::pi);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) t.add(g.xCentre(i), g.zCentre(k), r);
  return t;
}

// A jittered square lattice of spacing `spacing` filling [0, lx) x [zBottom, zTop], radii
// 0.8-1.2 x `radius`, positions jittered by up to `jitter` x spacing. Seeded.
inline TestGrains jitteredPacking(std::uint64_t seed, double lx, double zBottom, double zTop,
                                  double spacing, double radius, double jitter) {
  Rng rng(seed, 7);
  TestGrains t;
  const int nx = static_cast<int>(std::floor(lx / spacing));
  const int nz = static_cast<int>(std::floor((zTop - zBottom) / spacing));
  const double sx = lx / nx, sz = (zTop - zBottom) / nz;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i)
      t.add((i + 0.5 + jitter * (rng.uniform() - 0.5)) * sx,
            zBottom + (k + 0.5 + jitter * (rng.uniform() - 0.5)) * sz,
            radius * (0.8 + 0.4 * rng.uniform()));
  return t;
}

}  // namespace liqcrit::test
