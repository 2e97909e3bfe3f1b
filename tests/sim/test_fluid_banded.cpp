// The fast paths of the grid pore-fluid model against their references: the banded Cholesky
// solve (banded_pressure.hpp) against Eigen's SimplicialLDLT, the auto (banded) model against
// the direct-reuse model step by step, and the batched kernel stencils and deposit against the
// per-grain kernel.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "liqcrit/rng.hpp"
#include "liqcrit/sim/fluid/banded_pressure.hpp"
#include "liqcrit/sim/fluid/fluid_force.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/jacobi_pressure.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/pressure_step.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"
#include "liqcrit/sim/fluid/tent_kernel.hpp"
#include "test_fluid_support.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim::fluid {
namespace {

using test::kExactRel;
using test::relClose;

// Two direct factorisations of the same SPD system in different orderings: round-off times the
// condition number (up to ~1e4 here, k spanning two decades at the largest dt).
constexpr double kDirectRel = 1e-10;
// Kernel weights from the scalar and the padded batch stencil (weights <= 1; positions up to
// five periods out, so a few ulps of 11 nx).
constexpr double kKernelAbs = 1e-13;

FluidGrid layer(int nx, int nz) {
  FluidGrid g;
  g.nx = nx;
  g.nz = nz;
  g.lx = nx * 2e-3;
  g.zBottom = 1e-3;
  g.zTop = 1e-3 + nz * 2e-3;
  return g;
}

// A seeded random pressure system: k over two decades around Carman-Kozeny, random source, P^n.
PressureSystem randomSystem(const FluidGrid& grid, std::uint64_t seed, bool drainedBottom,
                            bool drainedTop, double dt, double kScale = 1.0) {
  Rng rng(seed, 5);
  FluidOptions o;
  const std::size_t n = grid.cells();
  std::vector<double> k(n), storage(n), source(n), pOld(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double solid = 0.6 + 0.3 * rng.uniform();
    k[c] = kScale * cellPermeability(o, 1.0 - solid) * std::pow(10.0, 2.0 * rng.uniform() - 1.0);
    storage[c] = o.compressibility * storagePorosity(o, solid);
    source[c] = 100.0 * rng.normal();
    pOld[c] = 1e6 * rng.normal();
  }
  FaceTransmissibilities t;
  computeTransmissibilities(grid, k, o.viscosity, drainedBottom, drainedTop, t);
  PressureSystem s;
  s.assemble(grid, storage, t, source, WallPressures{drainedBottom, drainedTop, 1e5, -2e5}, dt,
             pOld);
  return s;
}

TEST(FluidBanded, MatchesTheSparseDirectSolverOnRandomSystems) {
  struct Shape {
    int nx, nz;
  };
  int cases = 0;
  for (const Shape shape :
       {Shape{1, 6}, Shape{2, 5}, Shape{3, 7}, Shape{9, 20}, Shape{35, 12}, Shape{40, 3}}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      for (const double dt : {1e-9, 1e-7, 1e-5}) {
        const FluidGrid g = layer(shape.nx, shape.nz);
        const PressureSystem s = randomSystem(g, seed, seed % 2 == 0, seed >= 3, dt);
        PressureLinearSolver reference(FluidSolver::kDirect, 1e-12, 1000);
        Eigen::VectorXd xr = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(g.cells()));
        reference.solve(s, xr);
        BandedPressureSolver banded;
        banded.factorise(g, s.storageDiagonal(), s.faces());
        Eigen::VectorXd x(xr.size());
        banded.solve(s.rhs().data(), x.data());
        EXPECT_LT((x - xr).norm(), kDirectRel * xr.norm())
            << shape.nx << " x " << shape.nz << " seed " << seed << " dt " << dt;
        // It really solves the system.
        EXPECT_LT((s.matrix() * x - s.rhs()).norm(), kDirectRel * s.rhs().norm());
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 72);
}

TEST(FluidBanded, TakesTheNarrowerOrdering) {
  BandedPressureSolver paper, tall;
  const FluidGrid a = layer(35, 12), b = layer(9, 20);
  paper.factorise(a, randomSystem(a, 7, true, true, 1e-7).storageDiagonal(),
                  randomSystem(a, 7, true, true, 1e-7).faces());
  tall.factorise(b, randomSystem(b, 7, true, true, 1e-7).storageDiagonal(),
                 randomSystem(b, 7, true, true, 1e-7).faces());
  EXPECT_TRUE(paper.columnOrdered());
  EXPECT_EQ(paper.halfBandwidth(), 24);  // 2 nz, against nx = 35 row-major
  EXPECT_FALSE(tall.columnOrdered());
  EXPECT_EQ(tall.halfBandwidth(), 9);  // nx, against 2 nz = 40
}

TEST(FluidJacobi, MatchesTheSparseDirectSolverWhereStorageDominates) {
  int iterated = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const double dt : {1e-8, 1e-7, 1e-6, 1e-5}) {
      // k around 1e-14 m^2, the paper's drained layer.
      const FluidGrid g = layer(9 + static_cast<int>(seed), 6);
      const PressureSystem s = randomSystem(g, seed, seed % 2 == 0, seed >= 3, dt, 2e-5);
      JacobiPressureSolver jacobi;
      const double r = jacobi.setup(g, s.storageDiagonal(), s.faces());
      // r is the largest off-diagonal row sum over the diagonal of the assembled matrix.
      double expected = 0.0;
      const SparseMatrix& a = s.matrix();
      for (int c = 0; c < a.outerSize(); ++c) {
        double off = 0.0, diagonal = 0.0;
        for (SparseMatrix::InnerIterator it(a, c); it; ++it)
          (it.row() == c ? diagonal : off) += std::abs(it.value());
        expected = std::max(expected, off / diagonal);
      }
      EXPECT_TRUE(relClose(r, expected, kExactRel)) << "seed " << seed << " dt " << dt;
      if (r > kJacobiMaxRatio) continue;
      PressureLinearSolver reference(FluidSolver::kDirect, 1e-12, 1000);
      Eigen::VectorXd xr = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(g.cells()));
      reference.solve(s, xr);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(xr.size());  // a cold start
      const int sweeps = jacobi.solve(s.rhs().data(), x.data(), 1e-13);
      EXPECT_LT(sweeps, 60);
      EXPECT_TRUE(jacobi.lastConverged());
      Eigen::VectorXd once = Eigen::VectorXd::Zero(xr.size());
      jacobi.solve(s.rhs().data(), once.data(), 1e-13, 1);  // one sweep from a cold start
      EXPECT_FALSE(jacobi.lastConverged()) << "seed " << seed << " dt " << dt;
      EXPECT_LE((x - xr).lpNorm<Eigen::Infinity>(), kDirectRel * xr.lpNorm<Eigen::Infinity>())
          << "seed " << seed << " dt " << dt << " r " << r;
      ++iterated;
    }
  }
  EXPECT_GE(iterated, 8);  // the small steps are dominated by storage
}

// The vectorised sweeps (padded rows, four cells at a time) against the cell-by-cell reference:
// the same sweeps and the same bits, for row widths around the vector's (1 to 13 columns, so
// whole vectors, tails and the periodic ends of one- and two-column rows), cold and warm
// starts, capped sweeps and the cavitation floor.
TEST(FluidJacobi, VectorisedSweepsGiveTheReferenceBits) {
  int compared = 0;
  for (int nx = 1; nx <= 13; ++nx) {
    for (const int nz : {1, 3, 7}) {
      const FluidGrid g = layer(nx, nz);
      const auto seed = static_cast<std::uint64_t>(100 * nx + nz);
      const PressureSystem s = randomSystem(g, seed, nx % 2 == 0, nz != 3, 1e-7, 2e-5);
      JacobiPressureSolver fast, reference;
      if (fast.setup(g, s.storageDiagonal(), s.faces()) > kJacobiMaxRatio) continue;
      reference.setup(g, s.storageDiagonal(), s.faces());
      Rng rng(seed, 9);
      std::vector<double> start(g.cells());
      for (double& v : start) v = 1e5 * rng.normal();
      const double floor = -0.5e5;
      const std::vector<const double*> floors = {nullptr, &floor};
      for (const double* f : floors) {
        for (const int maxSweeps : {1, 3, 200}) {
          for (const bool warm : {false, true}) {
            std::vector<double> a(g.cells(), 0.0), b(g.cells(), 0.0);
            if (warm) a = b = start;
            const int na = fast.solve(s.rhs().data(), a.data(), 1e-13, maxSweeps, f);
            const bool ca = fast.lastConverged();
            const int nb = reference.solveReference(s.rhs().data(), b.data(), 1e-13, maxSweeps, f);
            EXPECT_EQ(na, nb) << "nx " << nx << " nz " << nz;
            EXPECT_EQ(ca, reference.lastConverged()) << "nx " << nx << " nz " << nz;
            for (std::size_t c = 0; c < a.size(); ++c)
              ASSERT_EQ(a[c], b[c]) << "nx " << nx << " nz " << nz << " cell " << c;
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GE(compared, 200);
}

// A sheared, compacting layer: grains with random velocities, the top wall moving down.
struct MovingLayer {
  FluidGrid grid = layer(12, 8);
  test::TestGrains grains;
  MovingLayer() {
    grains = test::jitteredPacking(91, grid.lx, grid.zBottom, grid.zTop, 1.7e-3, 0.8e-3, 0.9);
    Rng rng(92);
    for (std::size_t p = 0; p < grains.x.size(); ++p) {
      grains.vx[p] = 0.05 * rng.normal();
      grains.vz[p] = 0.01 * rng.normal() - 0.02 * (grains.z[p] - grid.zBottom) / grid.height();
    }
  }
  WallsState step(double dt) {
    for (std::size_t p = 0; p < grains.x.size(); ++p) {
      grains.x[p] += grains.vx[p] * dt;
      grains.z[p] += grains.vz[p] * dt;
    }
    grid.zTop -= 0.02 * dt;
    return WallsState{grid.zBottom, grid.zTop, 0.0, -0.02};
  }
};

TEST(FluidBanded, AutoModelFollowsTheDirectReuseModelStepByStep) {
  for (const bool drained : {true, false}) {
    for (const bool carmanKozeny : {true, false}) {
      FluidOptions o;
      o.bottom = o.top = drained ? FluidBoundary::kDrained : FluidBoundary::kUndrained;
      if (!carmanKozeny) {
        o.permeability.model = PermeabilityModel::kImposed;
        o.permeability.imposed = 1e-14;
      }
      FluidOptions reference = o;
      reference.solver = FluidSolver::kDirectReuse;
      MovingLayer layerA, layerB;
      GridPressureModel fast(o, layerA.grid), slow(reference, layerB.grid);
      ASSERT_TRUE(fast.bandedPath());
      ASSERT_FALSE(slow.bandedPath());
      const double dt = 2e-6;
      double scale = 0.0, worst = 0.0;
      for (int s = 0; s < 300; ++s) {
        fast.advance(layerA.grains.view(), layerA.step(dt), dt);
        slow.advance(layerB.grains.view(), layerB.step(dt), dt);
        for (std::size_t c = 0; c < fast.pressure().size(); ++c) {
          scale = std::max(scale, std::abs(slow.pressure()[c]));
          worst = std::max(worst, std::abs(fast.pressure()[c] - slow.pressure()[c]));
        }
      }
      EXPECT_GT(scale, 0.0);
      EXPECT_LE(worst, kDirectRel * scale) << "drained " << drained << " CK " << carmanKozeny;
      // The same refresh policy: as many factorisations, and fewer than one per step.
      EXPECT_EQ(fast.coefficientRefreshes(), slow.coefficientRefreshes());
      // Imposed k = 1e-14 at this step: storage dominates, so Jacobi; Carman-Kozeny: banded.
      EXPECT_EQ(fast.iterating(), !carmanKozeny);
      EXPECT_EQ(fast.jacobiSolver().setups(), fast.coefficientRefreshes());
      EXPECT_EQ(fast.bandedSolver().factorisations(),
                carmanKozeny ? fast.coefficientRefreshes() : 0);
      EXPECT_LT(fast.coefficientRefreshes(), 300);
      EXPECT_TRUE(relClose(fast.lastBalanceResidual() + fast.lastBalanceScale(),
                           slow.lastBalanceResidual() + slow.lastBalanceScale(), 1e-6));
      // The grain forces follow the pressure.
      GrainForcesOut fa = layerA.grains.forces(), fb = layerB.grains.forces();
      fast.addGrainForcesAtDeposit(layerA.grains.view(), fa);
      slow.addGrainForcesAtDeposit(layerB.grains.view(), fb);
      for (std::size_t p = 0; p < layerA.grains.fx.size(); ++p)
        EXPECT_NEAR(
            layerA.grains.fz[p], layerB.grains.fz[p],
            1e-8 * (std::abs(layerB.grains.fz[p]) + std::abs(layerB.grains.fx[p])) + 1e-300);
    }
  }
}

TEST(FluidKernelBatch, StencilArraysEqualThePerGrainKernel) {
  const FluidGrid g = layer(7, 5);
  Rng rng(93);
  // Positions also beyond the walls and outside the box: up to 0.9 periods out (the branch-free
  // batch path) and up to five (one grain that far sends the batch to the scalar path).
  for (double periods : {0.9, 5.0}) {
    std::vector<double> x(500), z(500);
    for (std::size_t p = 0; p < x.size(); ++p) {
      x[p] = ((2.0 * periods + 1.0) * rng.uniform() - periods) * g.lx;
      z[p] = g.zBottom + (1.4 * rng.uniform() - 0.2) * g.height();
    }
    StencilArrays s;
    const TentKernel kernel(g);
    kernel(x.size(), x.data(), z.data(), s);
    // The padded stencil, mapped back to real cells (ghost columns -> periodic images, ghost rows
    // -> boundary rows), gives each real cell the weight of the scalar kernel.
    const PaddedGrid pad(g);
    const auto realCell = [&](std::size_t q) {
      const std::size_t row = q / pad.width(), col = q % pad.width();
      const std::size_t k = row == 0 ? 0 : (row > pad.nz ? pad.nz - 1 : row - 1);
      const std::size_t i = col == 0 ? pad.nx - 1 : (col > pad.nx ? 0 : col - 1);
      return g.index(static_cast<int>(k), static_cast<int>(i));
    };
    for (std::size_t p = 0; p < x.size(); ++p) {
      const TentStencil t = tentStencil(g, x[p], z[p]);
      std::vector<double> scalar(g.cells(), 0.0), batch(g.cells(), 0.0);
      for (int j = 0; j < 4; ++j) scalar[t.cell[j]] += t.weight[j];
      const double fx = s.fx[p], fz = s.fz[p];
      ASSERT_GE(fx, 0.0);
      ASSERT_LE(fx, 1.0);
      ASSERT_GE(fz, 0.0);
      ASSERT_LE(fz, 1.0);
      const std::size_t b = s.base[p];
      ASSERT_LT(b + pad.width() + 1, pad.cells());
      batch[realCell(b)] += (1 - fx) * (1 - fz);
      batch[realCell(b + 1)] += fx * (1 - fz);
      batch[realCell(b + pad.width())] += (1 - fx) * fz;
      batch[realCell(b + pad.width() + 1)] += fx * fz;
      // Both weights come from the same position by a different rounding: equal to a few ulps of
      // the scaled coordinate (|x| / dx up to 6 nx here).
      for (std::size_t c = 0; c < g.cells(); ++c)
        EXPECT_NEAR(batch[c], scalar[c], kKernelAbs) << periods;
    }
  }
}

TEST(FluidKernelBatch, DepositEqualsThePerGrainSum) {
  const FluidGrid g = layer(7, 5);
  test::TestGrains grains = test::jitteredPacking(94, g.lx, g.zBottom, g.zTop, 1.7e-3, 0.8e-3, 0.9);
  Rng rng(95);
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    grains.vx[p] = rng.normal();
    grains.vz[p] = rng.normal();
  }
  SolidFields fast;
  depositSolid(g, grains.view(), fast);
  // The obvious sum, grain by grain with the scalar kernel.
  std::vector<double> wv(g.cells(), 0.0), wvx(g.cells(), 0.0), wvz(g.cells(), 0.0);
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    const TentStencil t = tentStencil(g, grains.x[p], grains.z[p]);
    const double v = std::numbers::pi * grains.r[p] * grains.r[p];
    for (int j = 0; j < 4; ++j) {
      wv[t.cell[j]] += t.weight[j] * v;
      wvx[t.cell[j]] += t.weight[j] * v * grains.vx[p];
      wvz[t.cell[j]] += t.weight[j] * v * grains.vz[p];
    }
  }
  // The deposit from kept stencils is the same sum.
  StencilArrays stencils;
  SolidFields kept, again;
  depositSolid(g, grains.view(), kept, &stencils);
  depositSolid(g, grains.view(), stencils, again);
  for (std::size_t c = 0; c < g.cells(); ++c) {
    EXPECT_EQ(kept.solidFraction[c], fast.solidFraction[c]);
    EXPECT_EQ(again.solidFraction[c], fast.solidFraction[c]);
    EXPECT_EQ(again.ux[c], fast.ux[c]);
    EXPECT_EQ(again.uz[c], fast.uz[c]);
  }
  for (std::size_t c = 0; c < g.cells(); ++c) {
    ASSERT_GT(wv[c], 0.0);
    EXPECT_TRUE(relClose(fast.solidFraction[c], wv[c] / g.cellArea(), kExactRel));
    EXPECT_NEAR(fast.ux[c], wvx[c] / wv[c], kExactRel * 10.0);  // |u| ~ 1, mean of O(10) terms
    EXPECT_NEAR(fast.uz[c], wvz[c] / wv[c], kExactRel * 10.0);
  }
}

TEST(FluidKernelBatch, DiscAreaInsideAWallLine) {
  const double r = 0.5e-3, full = std::numbers::pi * r * r;
  EXPECT_EQ(discAreaInside(r, r), full);
  EXPECT_EQ(discAreaInside(r, -r), 0.0);
  EXPECT_TRUE(relClose(discAreaInside(r, 0.0), 0.5 * full, kExactRel));
  // Against the midpoint sum of the chord lengths 2 sqrt(r^2 - y^2) over y in [-h, r].
  for (double h : {-0.7 * r, -0.2 * r, 0.3 * r, 0.9 * r}) {
    const int n = 200000;
    double a = 0.0;
    const double dy = (r + h) / n;
    for (int i = 0; i < n; ++i) {
      const double y = -h + (i + 0.5) * dy;
      a += 2.0 * std::sqrt(r * r - y * y) * dy;
    }
    EXPECT_TRUE(relClose(discAreaInside(r, h), a, 1e-6)) << h;  // midpoint rule, 2e5 slices
  }
}

// The World hands its grains over with clipToWalls: the deposit counts the part of each disc
// inside the walls. Reference: the same grains with the radius of a disc of that area.
TEST(FluidKernelBatch, ClippedDepositEqualsReducedRadii) {
  const FluidGrid g = layer(9, 4);
  test::TestGrains grains = test::jitteredPacking(96, g.lx, g.zBottom, g.zTop, 1.0e-3, 0.5e-3, 0.9);
  // Wall grains centred on both wall lines, and a few pushed through them.
  Rng rng(97);
  for (int i = 0; i < 18; ++i) {
    grains.add((i + 0.5) * g.lx / 18, g.zBottom + (i % 3 == 0 ? -0.3e-3 : 0.0), 0.5e-3);
    grains.add((i + 0.25) * g.lx / 18, g.zTop + (i % 4 == 0 ? 0.2e-3 : 0.0), 0.45e-3);
  }
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    grains.vx[p] = rng.normal();
    grains.vz[p] = rng.normal();
  }
  test::TestGrains reduced = grains;
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    const double inside = std::min(grains.z[p] - g.zBottom, g.zTop - grains.z[p]);
    reduced.r[p] = std::sqrt(discAreaInside(grains.r[p], inside) / std::numbers::pi);
  }
  GrainsView clipped = grains.view();
  clipped.clipToWalls = true;
  SolidFields a, b;
  StencilArrays sa, sb;
  depositSolid(g, clipped, a, &sa);
  depositSolid(g, reduced.view(), b, &sb);
  for (std::size_t c = 0; c < g.cells(); ++c) {
    EXPECT_TRUE(relClose(a.solidFraction[c], b.solidFraction[c], kExactRel)) << c;
    EXPECT_NEAR(a.ux[c], b.ux[c], 10.0 * kExactRel);
    EXPECT_NEAR(a.uz[c], b.uz[c], 10.0 * kExactRel);
  }
  double total = 0.0;
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    EXPECT_TRUE(relClose(sa.area[p], sb.area[p], kExactRel)) << p;
    total += sa.area[p];
  }
  // Partition of unity: the deposited area is the clipped solid area.
  double deposited = 0.0;
  for (std::size_t c = 0; c < g.cells(); ++c) deposited += a.solidFraction[c] * g.cellArea();
  EXPECT_TRUE(relClose(deposited, total, kExactRel));
}

// Forces over grain ranges (the World's free grains, then its wall grains) are those of the
// whole set, bit for bit.
TEST(FluidKernelBatch, ForceRangesEqualTheWholeSet) {
  const FluidGrid g = layer(7, 5);
  test::TestGrains grains = test::jitteredPacking(98, g.lx, g.zBottom, g.zTop, 1.1e-3, 0.5e-3, 0.9);
  SolidFields solid;
  StencilArrays stencils;
  depositSolid(g, grains.view(), solid, &stencils);
  Rng rng(99);
  std::vector<double> p(g.cells()), gx, gz, scaled;
  for (double& v : p) v = 1e5 * rng.normal();
  computePressureGradient(g, p, gx, gz);
  scaledPressureGradient(g, gx, gz, solid.solidFraction, scaled);
  const GrainForcesOut whole = grains.forces();
  addFluidForces(g, gx, gz, solid.solidFraction, grains.view(), whole, &stencils);
  const std::vector<double> fx = grains.fx, fz = grains.fz;
  const std::size_t n = grains.x.size(), split = n / 3;
  std::vector<double> ax(split, 0.0), az(split, 0.0), bx(n - split, 0.0), bz(n - split, 0.0);
  addFluidForcesRange(g, scaled, stencils, 0, split, {ax.data(), az.data()});
  addFluidForcesRange(g, scaled, stencils, split, n, {bx.data(), bz.data()});
  for (std::size_t q = 0; q < n; ++q) {
    EXPECT_EQ(q < split ? ax[q] : bx[q - split], fx[q]);
    EXPECT_EQ(q < split ? az[q] : bz[q - split], fz[q]);
  }
}

}  // namespace
}  // namespace liqcrit::sim::fluid
