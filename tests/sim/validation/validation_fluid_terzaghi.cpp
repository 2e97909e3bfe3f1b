// Terzaghi consolidation error table (docs/fluid.md): error against the analytic series for a
// sweep of resolutions and time steps, the run time of each, and the observed orders of
// convergence in space and time. Opt-in (label validation); prints the table as markdown.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "../test_fluid_terzaghi.hpp"

namespace liqcrit::sim::fluid {
namespace {

constexpr double kTimeFactor = 0.2;  // T = D t / H^2 at which P is compared (U ~ 0.5)

TEST(FluidValidationTerzaghi, ErrorTableAndObservedOrders) {
  std::printf("\nSpace: time steps fine enough that the time error is negligible\n\n");
  std::printf("| nz | dz/H | steps | max error / P0 | observed order | run time (s) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::vector<int> nzs = {6, 12, 24, 48};
  double previous = 0.0;
  std::vector<double> spaceOrders;
  for (int nz : nzs) {
    // dT ~ (dz/H)^2 / 200 keeps the first-order time error well below the space error.
    const int steps = 200 * nz * nz / 36 * 4;
    const test::TerzaghiRun r = test::runTerzaghi(nz, steps, kTimeFactor);
    const double order = previous > 0.0 ? std::log2(previous / r.maxError) : 0.0;
    if (previous > 0.0) spaceOrders.push_back(order);
    std::printf("| %d | %.4f | %d | %.3e | %s | %.4f |\n", nz, 1.0 / nz, steps, r.maxError,
                previous > 0.0 ? std::to_string(order).substr(0, 4).c_str() : "-", r.seconds);
    previous = r.maxError;
  }
  std::printf("\nTime: nz = 192 (space error ~1e-5)\n\n");
  std::printf("| steps | dT | max error / P0 | observed order | run time (s) |\n");
  std::printf("|---|---|---|---|---|\n");
  previous = 0.0;
  std::vector<double> timeOrders;
  for (int steps : {10, 20, 40, 80, 160}) {
    const test::TerzaghiRun r = test::runTerzaghi(192, steps, kTimeFactor);
    const double order = previous > 0.0 ? std::log2(previous / r.maxError) : 0.0;
    if (previous > 0.0) timeOrders.push_back(order);
    std::printf("| %d | %.4f | %.3e | %s | %.4f |\n", steps, kTimeFactor / steps, r.maxError,
                previous > 0.0 ? std::to_string(order).substr(0, 4).c_str() : "-", r.seconds);
    previous = r.maxError;
  }
  std::printf("\nSolvers on nz = 96, 400 steps (same error expected)\n\n");
  std::printf("| solver | max error / P0 | run time (s) | time / direct |\n|---|---|---|---|\n");
  double direct = 0.0;
  const std::pair<const char*, FluidSolver> solvers[] = {
      {"Direct (LDLT each step)", FluidSolver::kDirect},
      {"DirectReuse", FluidSolver::kDirectReuse},
      {"ConjugateGradient (IC, warm)", FluidSolver::kCg},
      {"FftPcg", FluidSolver::kFftPcg}};
  for (const auto& [name, kind] : solvers) {
    const test::TerzaghiRun r = test::runTerzaghi(96, 400, kTimeFactor, kind);
    if (kind == FluidSolver::kDirect) direct = r.seconds;
    std::printf("| %s | %.3e | %.4f | %.2f |\n", name, r.maxError, r.seconds, r.seconds / direct);
  }
  // Backward Euler is first order in time; the cell-centred scheme second order in space.
  for (double o : spaceOrders) EXPECT_NEAR(o, 2.0, 0.3);
  for (double o : timeOrders) EXPECT_NEAR(o, 1.0, 0.25);
}

}  // namespace
}  // namespace liqcrit::sim::fluid
