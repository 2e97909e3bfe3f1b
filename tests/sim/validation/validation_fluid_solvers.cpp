// Pressure solvers against grid size (docs/fluid.md "Solvers"): time per implicit step when the
// matrix changes every step (heterogeneous Carman-Kozeny k from a random packing, refreshed
// every step), for the direct reference, the analyse-once direct solver, incomplete-Cholesky
// CG and FFT-preconditioned CG, all from the same seeded systems; every solution is compared
// with the direct one. Opt-in (label validation); prints a markdown table.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "liqcrit/rng.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/pressure_step.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"

namespace liqcrit::sim::fluid {
namespace {

TEST(FluidValidationSolvers, TimePerStepAgainstGridSize) {
  std::printf(
      "\n| grid (nz x nx) | cells | Direct (us) | DirectReuse | CG (IC) | FftPcg | "
      "FftPcg iterations | max rel. diff to Direct |\n|---|---|---|---|---|---|---|---|\n");
  const std::pair<int, int> sizes[] = {{12, 35}, {35, 70}, {64, 256}, {128, 512}};
  for (const auto& [nz, nx] : sizes) {
    FluidGrid g;
    g.nx = nx;
    g.nz = nz;
    g.lx = nx * 2e-3;
    g.zTop = nz * 2e-3;
    FluidOptions o;
    o.bottom = o.top = FluidBoundary::kDrained;
    const std::size_t n = g.cells();
    const int steps = n > 20000 ? 5 : 40;
    Rng rng(7, 1);
    std::vector<double> rho(n), k, storage(n), source(n), p(n, 0.0);
    for (auto& r : rho) r = 0.78 + 0.08 * rng.uniform();
    PressureSystem system;
    const FluidSolver kinds[] = {FluidSolver::kDirect, FluidSolver::kDirectReuse, FluidSolver::kCg,
                                 FluidSolver::kFftPcg};
    double seconds[4] = {0, 0, 0, 0}, maxDiff = 0.0;
    int fftIterations = 0;
    PressureLinearSolver solvers[4] = {{kinds[0], 1e-12, 5000},
                                       {kinds[1], 1e-12, 5000},
                                       {kinds[2], 1e-12, 5000},
                                       {kinds[3], 1e-12, 5000}};
    Eigen::VectorXd x[4];
    for (auto& v : x) v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    for (int s = 0; s < steps; ++s) {
      // Grains move: every cell's solid fraction drifts a little, so k and beta Phi change.
      for (auto& r : rho) r = std::clamp(r + 1e-4 * rng.normal(), 0.7, 0.9);
      computePermeability(o, rho, k);
      for (std::size_t c = 0; c < n; ++c) {
        storage[c] = o.compressibility * storagePorosity(o, rho[c]);
        source[c] = 50.0 * rng.normal();
      }
      FaceTransmissibilities t;
      computeTransmissibilities(g, k, o.viscosity, true, true, t);
      WallPressures w{true, true, 0.0, 0.0};
      system.assemble(g, storage, t, source, w, 2.26e-7, p);
      for (int j = 0; j < 4; ++j) {
        const auto t0 = std::chrono::steady_clock::now();
        solvers[j].solve(system, x[j]);
        seconds[j] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      fftIterations += solvers[3].lastIterations();
      for (int j = 1; j < 4; ++j) maxDiff = std::max(maxDiff, (x[j] - x[0]).norm() / x[0].norm());
      for (std::size_t c = 0; c < n; ++c) p[c] = x[0][static_cast<Eigen::Index>(c)];
    }
    std::printf("| %d x %d | %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %.1e |\n", nz, nx, n,
                seconds[0] / steps * 1e6, seconds[1] / steps * 1e6, seconds[2] / steps * 1e6,
                seconds[3] / steps * 1e6, static_cast<double>(fftIterations) / steps, maxDiff);
    EXPECT_LT(maxDiff, 1e-8);
  }
}

}  // namespace
}  // namespace liqcrit::sim::fluid
