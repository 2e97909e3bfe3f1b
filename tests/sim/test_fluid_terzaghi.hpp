// Terzaghi 1D consolidation with frozen grains, shared by the unit test and the error table.
//
// Single drainage: impervious bottom, drained top (P = 0), thickness H, uniform initial P0.
// With z' the distance from the drained face, T = D t / H^2, D = k / (eta beta Phi) and
// M_m = (2m + 1) pi / 2:   P(z', t) / P0 = sum_m (2 / M_m) sin(M_m z' / H) exp(-M_m^2 T).
// Reference: Terzaghi (1925); docs/physics.md section 4.1.
#pragma once

#include <chrono>
#include <cmath>
#include <numbers>

#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "test_fluid_support.hpp"

namespace liqcrit::test {

inline double terzaghiPressureRatio(double zFromDrained, double height, double timeFactor) {
  double sum = 0.0;
  for (int m = 0; m < 400; ++m) {
    const double mm = (2 * m + 1) * std::numbers::pi / 2.0;
    const double term = std::exp(-mm * mm * timeFactor);
    sum += 2.0 / mm * std::sin(mm * zFromDrained / height) * term;
    if (term < 1e-300) break;
  }
  return sum;
}

struct TerzaghiRun {
  double maxError = 0.0;  // max over cells |P - P_exact| / P0 at T = timeFactorEnd
  double seconds = 0.0;   // wall time of the stepping (validation table only)
  int steps = 0;
};

inline TerzaghiRun runTerzaghi(int nz, int steps, double timeFactorEnd,
                               sim::FluidSolver solver = sim::FluidSolver::kDirectReuse) {
  using namespace sim;
  using namespace sim::fluid;
  FluidOptions o;
  o.bottom = FluidBoundary::kUndrained;
  o.top = FluidBoundary::kDrained;
  o.permeability.model = PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-14;  // the paper's drained run
  o.storage = FluidStorage::k2D;
  o.solver = solver;
  const double height = 0.012, p0 = 1e6, solid = 0.8;
  FluidGrid g;
  g.nx = 3;
  g.nz = nz;
  g.lx = 3.0 * height / nz;
  g.zBottom = 0.0;
  g.zTop = height;
  const TestGrains grains = cellCentredGrains(g, solid);
  GridPressureModel model(o, g);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  model.deposit(grains.view(), walls);
  for (double& p : model.pressure()) p = p0;
  const double diffusivity =
      o.permeability.imposed / (o.viscosity * o.compressibility * (1 - solid));
  const double tEnd = timeFactorEnd * height * height / diffusivity;
  const double dt = tEnd / steps;
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) model.solve(walls, dt);
  const auto stop = std::chrono::steady_clock::now();
  TerzaghiRun run;
  run.steps = steps;
  run.seconds = std::chrono::duration<double>(stop - start).count();
  for (int k = 0; k < g.nz; ++k) {
    const double exact = p0 * terzaghiPressureRatio(height - g.zCentre(k), height, timeFactorEnd);
    for (int i = 0; i < g.nx; ++i)
      run.maxError = std::max(run.maxError, std::abs(model.pressure()[g.index(k, i)] - exact) / p0);
  }
  return run;
}

}  // namespace liqcrit::test
