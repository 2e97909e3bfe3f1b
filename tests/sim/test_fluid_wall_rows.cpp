// The rows next to a drained wall (issue 21 item 4; docs/fluid.md "The rows next to a drained
// wall"). What the project's discrete operator does with a source next to a drained wall:
//
// - a steady dilation source in the wall row: the discrete P against the continuum solution
//   (k/eta) P'' = s, P(0) = P(H) = 0, with no zig-zag from row to row;
// - the same source switched on at t = 0: the backward-Euler steps against the continuum
//   series, monotone in z at every step;
// - the kernel's fold at the wall: the source of a linear velocity field u_z = a z deposited from
//   a fine lattice, against the analytic fold bias (49/48, 47/48 on the two wall rows);
// - white (unresolved) velocity noise from row to row: the wall closure of the divergence makes
//   the first two rows' sources anti-correlated (-1/2), so their second differences of P change
//   sign 2/3 of the time against 1/2 inside, at the same rms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "liqcrit/rng.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/solid_divergence.hpp"
#include "test_fluid_support.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim::fluid {
namespace {

// Direct solves of SPD systems with condition numbers below 1e4 (as test_fluid_pressure.cpp).
constexpr double kSolverRel = 1e-8;

FluidGrid wallColumn(int nx, int nz, double dz) {
  FluidGrid g;
  g.nx = nx;
  g.nz = nz;
  g.lx = nx * dz;
  g.zBottom = 0.0;
  g.zTop = nz * dz;
  return g;
}

FluidOptions drainedOptions() {
  FluidOptions o;
  o.bottom = o.top = FluidBoundary::kDrained;
  o.permeability.model = PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-14;  // the drained scene's
  o.storage = FluidStorage::k2D;
  o.solver = FluidSolver::kDirect;
  return o;
}

std::vector<double> rowMeans(const FluidGrid& g, const std::vector<double>& p) {
  std::vector<double> m(static_cast<std::size_t>(g.nz), 0.0);
  for (int k = 0; k < g.nz; ++k) {
    for (int i = 0; i < g.nx; ++i) m[static_cast<std::size_t>(k)] += p[g.index(k, i)];
    m[static_cast<std::size_t>(k)] /= g.nx;
  }
  return m;
}

// Second differences of the row means, with the drained ghost m_{-1} = -m_0 (P_wall = 0) on the
// wall rows, as scripts/wall_rows.py computes them.
std::vector<double> secondDifferences(const std::vector<double>& m) {
  const std::size_t n = m.size();
  std::vector<double> d(n);
  d[0] = m[1] - 3.0 * m[0];
  d[n - 1] = m[n - 2] - 3.0 * m[n - 1];
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = m[k - 1] - 2.0 * m[k] + m[k + 1];
  return d;
}

// Every grain moves up at c; the bottom wall is fixed and the top wall moves with the grains:
// the source s = div u_s is c / dz in the bottom row (the gap opening at the wall) and 0
// elsewhere.
struct WallRowSource {
  FluidGrid grid;
  test::TestGrains grains;
  WallsState walls;
  double c = 1e-3;  // m/s
};

WallRowSource wallRowSource(int nz) {
  WallRowSource w;
  w.grid = wallColumn(2, nz, 0.032 / nz);
  w.grains = test::cellCentredGrains(w.grid, 0.8);
  for (double& v : w.grains.vz) v = w.c;
  w.walls = WallsState{w.grid.zBottom, w.grid.zTop, 0.0, w.c};
  return w;
}

TEST(FluidWallRows, SteadySourceInTheWallRowIsTheContinuumSolutionWithoutZigZag) {
  const FluidOptions o = drainedOptions();
  const WallRowSource w = wallRowSource(16);
  const FluidGrid& g = w.grid;
  GridPressureModel m(o, g);
  m.deposit(w.grains.view(), w.walls);
  const double dz = g.dz(), h = g.height(), s0 = w.c / dz;
  for (int k = 0; k < g.nz; ++k)
    EXPECT_NEAR(m.divergence()[g.index(k, 0)], k == 0 ? s0 : 0.0, test::kExactRel * s0) << k;
  for (int step = 0; step < 3; ++step) m.solve(w.walls, 10.0);  // 10 s >> H^2 / D (~0.1 s)
  // Continuum, source s0 on [0, dz]: P = -(eta/k) s0 dz^2 (H - z) / (2H) for z >= dz. The
  // discrete rows k >= 1 lie there and must match it; row 0 matches the same line at its
  // centre, which is the continuum solution of the same net source as a sheet at z = dz/2; the
  // continuum with the source spread over the cell is (1/8)(eta/k) s0 dz^2 away from it.
  const double scale = o.viscosity / o.permeability.imposed * s0 * dz * dz;
  const std::vector<double> p = rowMeans(g, m.pressure());
  for (int k = 0; k < g.nz; ++k) {
    const double line = -scale * (h - g.zCentre(k)) / (2.0 * h);
    EXPECT_NEAR(p[static_cast<std::size_t>(k)], line, kSolverRel * scale) << "row " << k;
  }
  const double zc = g.zCentre(0);
  const double spread = scale / (dz * dz) * (0.5 * zc * zc + (dz * dz / (2.0 * h) - dz) * zc);
  EXPECT_NEAR(p[0], spread, (0.125 + kSolverRel) * scale);
  EXPECT_GT(std::abs(p[0] - spread), 0.12 * scale);  // the 1/8 is the whole difference
  // No row-to-row oscillation: |P| falls monotonically from the wall row, the second
  // differences vanish away from the source row.
  const std::vector<double> d = secondDifferences(p);
  for (int k = 1; k + 1 < g.nz; ++k) {
    EXPECT_LT(std::abs(p[static_cast<std::size_t>(k)]),
              std::abs(p[static_cast<std::size_t>(k - 1)]));
    EXPECT_LT(std::abs(d[static_cast<std::size_t>(k)]), kSolverRel * scale) << "row " << k;
  }
}

// Continuum transient of the source s0 on [0, a], P(0) = P(H) = 0, P(z, 0) = 0:
// P = sum_n A_n(t) sin(n pi z / H), A_n = -(2 s0 (1 - cos(n pi a / H)) eta / (n pi k lambda_n))
// (1 - exp(-D lambda_n t)), lambda_n = (n pi / H)^2, D = k / (eta beta Phi).
double continuumTransient(double z, double t, double a, double h, double s0, double etaOverK,
                          double diffusivity) {
  double sum = 0.0;
  for (int n = 1; n < 20000; ++n) {
    const double kn = n * std::numbers::pi / h, lambda = kn * kn;
    const double an = -2.0 * s0 * (1.0 - std::cos(kn * a)) * etaOverK / (n * std::numbers::pi) /
                      lambda * (1.0 - std::exp(-diffusivity * lambda * t));
    sum += an * std::sin(kn * z);
  }
  return sum;
}

TEST(FluidWallRows, TransientSourceNextToTheWallFollowsTheContinuumAndStaysMonotone) {
  // Errors at D t / H^2 = 0.002, 0.01 and 0.05 against the continuum with the same source, on
  // 16 and 32 rows (2 and 1 mm): the backward-Euler steps are second order in space, so halving
  // dz must cut the largest error over rows k >= 1 by at least 2.5x, and on the 2 mm grid it
  // stays below 10% of the steady wall-row value; at every step |P| falls monotonically away
  // from the wall row (the M-matrix keeps the sign pattern).
  const FluidOptions o = drainedOptions();
  double previousError = 0.0;
  for (int nz : {16, 32}) {
    const WallRowSource w = wallRowSource(nz);
    const FluidGrid& g = w.grid;
    GridPressureModel m(o, g);
    m.deposit(w.grains.view(), w.walls);
    const double dz = g.dz(), h = g.height(), s0 = w.c / dz;
    const double etaOverK = o.viscosity / o.permeability.imposed;
    const double diffusivity = 1.0 / (etaOverK * o.compressibility * 0.2);  // Phi_2D = 0.2
    // The scale: the steady wall-row value on the 2 mm grid (the net source c is the same on
    // both grids; only its spread, one cell, halves).
    const double scale = etaOverK * w.c * 2e-3 * 0.5;
    double error = 0.0, t = 0.0;
    const double dt = 1e-5 * h * h / diffusivity;
    int step = 0;
    for (double tf : {0.002, 0.01, 0.05}) {
      for (; t < tf * h * h / diffusivity - 0.5 * dt; t += dt, ++step) {
        m.solve(w.walls, dt);
        const std::vector<double> p = rowMeans(g, m.pressure());
        for (int k = 1; k < g.nz; ++k)
          ASSERT_LE(std::abs(p[static_cast<std::size_t>(k)]),
                    std::abs(p[static_cast<std::size_t>(k - 1)]))
              << "nz " << nz << " step " << step << " row " << k;
      }
      const std::vector<double> p = rowMeans(g, m.pressure());
      for (int k = 1; k < g.nz; ++k) {
        const double exact =
            continuumTransient(g.zCentre(k), t + 0.5 * dt, dz, h, s0, etaOverK, diffusivity);
        error = std::max(error, std::abs(p[static_cast<std::size_t>(k)] - exact) / scale);
      }
    }
    if (nz == 16) {
      EXPECT_LT(error, 0.1);
    }
    if (previousError > 0.0) {
      EXPECT_GT(previousError / error, 2.5) << previousError << " " << error;
    }
    previousError = error;
  }
}

TEST(FluidWallRows, KernelFoldBiasesTheWallRowSourceOfALinearFieldByOneFortyEighth) {
  // u_z = a (z - zBottom) carried by a fine uniform lattice (40 x 40 grains per cell). Inside,
  // the tent's mean is the cell centre, so s = a. The fold gives the wall row the half cell next
  // to the wall at full weight: its mean height is (13/24) dz instead of dz / 2, so
  // s_0 = a (13/24 + 3/2) / 2 = (49/48) a and s_1 = a (5/2 - 13/24) / 2 = (47/48) a.
  const FluidGrid g = wallColumn(2, 8, 2e-3);
  const int per = 40;
  const double h = g.dz() / per, a = 10.0;  // 1/s
  test::TestGrains t;
  for (int k = 0; k < g.nz * per; ++k)
    for (int i = 0; i < g.nx * per; ++i) {
      t.add((i + 0.5) * h, (k + 0.5) * h, 0.3 * h);
      t.vz.back() = a * (k + 0.5) * h;
    }
  SolidFields solid;
  depositSolid(g, t.view(), solid);
  const WallsState walls{g.zBottom, g.zTop, 0.0, a * g.height()};
  std::vector<double> s;
  computeSolidDivergence(g, solid, walls, s);
  // The lattice's sums approximate the integrals to O((h / dz)^2) = 6e-4.
  constexpr double kLatticeRel = 2e-3;
  const int nz = g.nz;
  for (int k = 0; k < nz; ++k) {
    const double expected = k == 0 || k == nz - 1   ? 49.0 / 48.0
                            : k == 1 || k == nz - 2 ? 47.0 / 48.0
                                                    : 1.0;
    EXPECT_NEAR(s[g.index(k, 0)] / a, expected, kLatticeRel) << "row " << k;
  }
}

TEST(FluidWallRows, WhiteVelocityNoiseMakesTheWallPairChangeSignTwoThirdsOfTheTime) {
  // One grain per cell with an independent N(0, 1) vertical velocity (noise the grid does not
  // resolve), walls fixed, the steady P of the project's deposit, divergence and solve. The
  // divergence with the wall face velocity gives s_0 = (u_0 + u_1) / (2 dz) and
  // s_1 = (u_2 - u_0) / (2 dz): correlation -1/2, so the second differences (with the drained
  // ghost) of the first pair change sign with probability 1/2 + asin(1/2) / pi = 2/3. Inside,
  // s_k and s_{k+1} share no cell (probability 1/2), and every row has the same rms.
  const FluidOptions o = drainedOptions();
  const FluidGrid g = wallColumn(4, 16, 2e-3);
  test::TestGrains grains = test::cellCentredGrains(g, 0.8);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  GridPressureModel m(o, g);
  Rng rng(21, 4);
  const int samples = 3000;
  int wallChanges = 0, topChanges = 0, innerChanges = 0, innerPairs = 0;
  double wallSq = 0.0, innerSq = 0.0;
  for (int n = 0; n < samples; ++n) {
    for (double& v : grains.vz) v = rng.normal();
    m.deposit(grains.view(), walls);
    m.solve(walls, 10.0);
    const std::vector<double> d = secondDifferences(rowMeans(g, m.pressure()));
    wallChanges += d[0] * d[1] < 0.0;
    topChanges += d[14] * d[15] < 0.0;
    wallSq += d[0] * d[0] + d[15] * d[15];
    for (std::size_t k = 3; k + 1 < 13; ++k) {
      innerChanges += d[k] * d[k + 1] < 0.0;
      innerSq += d[k] * d[k];
      ++innerPairs;
    }
  }
  // Standard errors: 0.009 for a share over 3000 samples, 0.003 pooled over 9 pairs (the
  // pairs overlap, so less independent); 1.3% on an rms.
  EXPECT_NEAR(wallChanges / double(samples), 2.0 / 3.0, 0.04);
  EXPECT_NEAR(topChanges / double(samples), 2.0 / 3.0, 0.04);
  EXPECT_NEAR(innerChanges / double(innerPairs), 0.5, 0.03);
  const double rmsRatio = std::sqrt((wallSq / (2.0 * samples)) / (innerSq / innerPairs));
  EXPECT_NEAR(rmsRatio, 1.0, 0.08);
}

}  // namespace
}  // namespace liqcrit::sim::fluid
