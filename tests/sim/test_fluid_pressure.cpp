// The implicit pressure step and the models: Terzaghi consolidation, steady seepage, undrained
// compaction, Galilean invariance, solvers against the direct reference, lumped against grid,
// automatic model choice, option validation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/lumped_pressure.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/stability.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"
#include "test_fluid_support.hpp"
#include "test_fluid_terzaghi.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim::fluid {
namespace {

using test::kExactRel;
using test::relClose;

// Iterative solvers stop at relative residual 1e-12 (FluidOptions::cgRelTolerance); with the
// condition numbers of these cases (<= 1e4) the solution agrees with the direct one to 1e-8.
constexpr double kSolverRel = 1e-8;

TEST(FluidTerzaghi, ErrorIsSmallAndConvergesAtSecondOrderInSpaceFirstInTime) {
  // dt ~ dz^2: halving dz and quartering dt should cut the error about 4x.
  const test::TerzaghiRun coarse = test::runTerzaghi(12, 50, 0.2);
  const test::TerzaghiRun fine = test::runTerzaghi(24, 200, 0.2);
  EXPECT_LT(fine.maxError, 5e-3);
  EXPECT_GT(coarse.maxError / fine.maxError, 3.0);
  EXPECT_LT(coarse.maxError / fine.maxError, 5.0);
}

TEST(FluidTerzaghi, AllSolversAgree) {
  const double ref = test::runTerzaghi(16, 40, 0.2, FluidSolver::kDirect).maxError;
  for (auto kind : {FluidSolver::kDirectReuse, FluidSolver::kCg, FluidSolver::kFftPcg})
    EXPECT_NEAR(test::runTerzaghi(16, 40, 0.2, kind).maxError, ref, 1e-9);
}

FluidGrid column(int nx, int nz) {
  FluidGrid g;
  g.nx = nx;
  g.nz = nz;
  g.lx = nx * 4e-3;
  g.zBottom = 0.0;
  g.zTop = nz * 4e-3;
  return g;
}

TEST(FluidSeepage, ConstantKGivesLinearPressureAndDarcyFlux) {
  FluidOptions o;
  o.bottom = o.top = FluidBoundary::kDrained;
  o.bottomPressure = 2e5;
  o.topPressure = 0.0;
  o.permeability.model = PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-12;
  const FluidGrid g = column(3, 10);
  const test::TestGrains grains = test::cellCentredGrains(g, 0.8);
  GridPressureModel m(o, g);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  m.deposit(grains.view(), walls);
  for (int s = 0; s < 5; ++s) m.solve(walls, 10.0);  // 10 s >> diffusion time (~1e-5 s)
  const double h = g.height();
  for (int k = 0; k < g.nz; ++k) {
    const double exact = o.bottomPressure * (1.0 - (g.zCentre(k) - g.zBottom) / h);
    for (int i = 0; i < g.nx; ++i)
      EXPECT_NEAR(m.pressure()[g.index(k, i)], exact, 1e-9 * o.bottomPressure);
  }
  // Darcy flux q = -(k/eta) dP/dz through every horizontal face, m/s.
  const double q = o.permeability.imposed / o.viscosity * o.bottomPressure / h;
  for (int k = 0; k + 1 < g.nz; ++k) {
    const double dpdz = (m.pressure()[g.index(k + 1, 0)] - m.pressure()[g.index(k, 0)]) / g.dz();
    EXPECT_NEAR(-o.permeability.imposed / o.viscosity * dpdz, q, 1e-9 * q);
  }
}

TEST(FluidSeepage, LayeredKGivesHarmonicSeriesFlux) {
  FluidOptions o;
  o.bottom = o.top = FluidBoundary::kDrained;
  o.bottomPressure = 1e5;
  o.permeability.grainDiameter = 2e-3;
  const FluidGrid g = column(2, 12);
  // Rows of different solid fraction -> Carman-Kozeny k varying by row.
  test::TestGrains grains;
  Rng rng(31);
  for (int k = 0; k < g.nz; ++k) {
    const double solid = 0.6 + 0.25 * rng.uniform();
    const double r = std::sqrt(solid * g.cellArea() / std::numbers::pi);
    for (int i = 0; i < g.nx; ++i) grains.add(g.xCentre(i), g.zCentre(k), r);
  }
  GridPressureModel m(o, g);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  m.deposit(grains.view(), walls);
  for (int s = 0; s < 5; ++s) m.solve(walls, 10.0);
  double resistance = 0.0;  // sum dz / k over the column
  for (int k = 0; k < g.nz; ++k) resistance += g.dz() / m.permeability()[g.index(k, 0)];
  const double q = o.bottomPressure / (o.viscosity * resistance);  // k_eff / eta * dP / H
  // Flux through the bottom wall ghost and through every interior face equals q.
  const double pb = m.pressure()[g.index(0, 0)];
  EXPECT_NEAR(m.permeability()[0] / o.viscosity * (o.bottomPressure - pb) / (0.5 * g.dz()), q,
              1e-9 * q);
  for (int k = 0; k + 1 < g.nz; ++k) {
    const double kf = 2.0 * m.permeability()[g.index(k, 0)] * m.permeability()[g.index(k + 1, 0)] /
                      (m.permeability()[g.index(k, 0)] + m.permeability()[g.index(k + 1, 0)]);
    const double flux =
        kf / o.viscosity * (m.pressure()[g.index(k, 0)] - m.pressure()[g.index(k + 1, 0)]) / g.dz();
    EXPECT_NEAR(flux, q, 1e-9 * q);
  }
}

// Affine uniform compaction of a sealed layer: z_p(t) = zb + (z_p0 - zb) H(t) / H0.
struct Compaction {
  FluidGrid grid;
  test::TestGrains grains, initial;
  double h0 = 0.0;
  Compaction(int nx, int nz, double solid, bool jitter) {
    grid = column(nx, nz);
    grains = jitter ? test::jitteredPacking(41, grid.lx, grid.zBottom, grid.zTop, 2e-3,
                                            std::sqrt(solid * 4e-6 / std::numbers::pi) / 1.0, 0.6)
                    : test::cellCentredGrains(grid, solid);
    initial = grains;
    h0 = grid.height();
  }
  // Moves grains and walls to height h at rate hdot; returns the walls.
  WallsState at(double h, double hdot) {
    for (std::size_t p = 0; p < grains.z.size(); ++p) {
      grains.z[p] = grid.zBottom + (initial.z[p] - grid.zBottom) * h / h0;
      grains.vz[p] = (grains.z[p] - grid.zBottom) * hdot / h;
    }
    return WallsState{grid.zBottom, grid.zBottom + h, 0.0, hdot};
  }
  double porosity2D(double h) const {
    return 1.0 - fluid::solidArea(grains.view()) / (grid.lx * h);
  }
};

double undrainedFormula(double beta, double phi0, double phi) {
  return -std::log(phi * (1.0 - phi0) / (phi0 * (1.0 - phi))) / beta;
}

TEST(FluidUndrained, GridCompactionFollowsTheLogFormulaAtFirstOrder) {
  for (const bool jitter : {false, true}) {
    double previousError = 0.0;
    for (const int steps : {100, 200}) {
      FluidOptions o;
      o.storage = FluidStorage::k2D;
      o.porosityMin = 0.01;
      o.coefficientTolerance = 0.0;  // refresh every step: the first-order check below
      o.permeability.model = PermeabilityModel::kImposed;
      o.permeability.imposed = jitter ? 1e-9 : 1e-14;  // uniform source: any k gives uniform P
      Compaction c(4, 6, 0.78, jitter);
      const double h1 = 0.99 * c.h0, tEnd = 1e-3, hdot = (h1 - c.h0) / tEnd;
      GridPressureModel m(o, c.grid);
      for (int s = 1; s <= steps; ++s) {
        const double h = c.h0 + hdot * tEnd * s / steps;
        m.advance(c.grains.view(), c.at(h, hdot), tEnd / steps);
      }
      const double exact =
          undrainedFormula(o.compressibility, c.porosity2D(c.h0), c.porosity2D(h1));
      const double error = std::abs(m.meanPressure() - exact) / exact;
      EXPECT_LT(error, 2e-3) << "steps " << steps << " jitter " << jitter;
      if (!jitter) {
        // Uniform pressure (exactly uniform source).
        for (double p : m.pressure()) EXPECT_NEAR(p, m.meanPressure(), 1e-9 * exact);
      }
      if (steps == 200) {
        EXPECT_NEAR(previousError / error, 2.0, 0.2);  // first order in time
      }
      previousError = error;
    }
  }
}

TEST(FluidUndrained, FrozenCoefficientsStayWithinTheirTolerance) {
  // Coefficients refreshed only on a relative change > tol: fewer refactorisations, and the
  // pressure differs from the every-step refresh by about tol (the stale beta Phi, dz, k).
  double reference = 0.0;
  for (const double tol : {0.0, 1e-3}) {
    FluidOptions o;
    o.porosityMin = 0.01;
    o.coefficientTolerance = tol;
    o.solver = FluidSolver::kDirectReuse;
    o.permeability.model = PermeabilityModel::kImposed;  // CK k moves ~11x faster than Phi
    o.permeability.imposed = 1e-12;
    Compaction c(4, 6, 0.78, true);
    const double h1 = 0.99 * c.h0, tEnd = 1e-3, hdot = (h1 - c.h0) / tEnd;
    GridPressureModel m(o, c.grid);
    const int steps = 200;
    for (int s = 1; s <= steps; ++s)
      m.advance(c.grains.view(), c.at(c.h0 + hdot * tEnd * s / steps, hdot), tEnd / steps);
    if (tol == 0.0) {
      reference = m.meanPressure();
      EXPECT_EQ(m.coefficientRefreshes(), steps);
    } else {
      EXPECT_LT(m.coefficientRefreshes(), steps / 5);
      EXPECT_TRUE(relClose(m.meanPressure(), reference, 2.0 * tol));
      EXPECT_FALSE(relClose(m.meanPressure(), reference, 1e-9));  // it did change something
    }
  }
}

TEST(FluidUndrained, LumpedIsExactFor2DStorageAndMatchesQuadratureFor3D) {
  for (const auto storage : {FluidStorage::k2D, FluidStorage::k3D}) {
    FluidOptions o;
    o.storage = storage;
    o.porosityMin = 0.01;
    o.coefficientTolerance = 0.0;
    // Cell-centred grains keep a uniform solid fraction under affine compaction, so the cell
    // mean of Phi_3D is Phi_3D of the mean (jittered grains for the exact 2D case).
    const bool twoD = storage == FluidStorage::k2D;
    Compaction c(4, 6, 0.78, twoD);
    LumpedPressureModel m(o, c.grid, c.grains.view());
    const double h1 = 0.99 * c.h0, tEnd = 1e-3, hdot = (h1 - c.h0) / tEnd;
    const int steps = twoD ? 50 : 20000;
    for (int s = 1; s <= steps; ++s)
      m.advance(c.grains.view(), c.at(c.h0 + hdot * tEnd * s / steps, hdot), tEnd / steps);
    double exact = 0.0;
    if (storage == FluidStorage::k2D) {
      exact = undrainedFormula(o.compressibility, c.porosity2D(c.h0), c.porosity2D(h1));
      EXPECT_TRUE(relClose(m.pressure(), exact, 1e-9));
    } else {
      // dP = -dA / (beta Phi_3D(A) A), midpoint quadrature with 20000 panels.
      const int n = 20000;
      const double solid = fluid::solidArea(c.grains.view());
      for (int j = 0; j < n; ++j) {
        const double a0 = c.grid.lx * (c.h0 + (h1 - c.h0) * j / n);
        const double a1 = c.grid.lx * (c.h0 + (h1 - c.h0) * (j + 1) / n);
        const double am = 0.5 * (a0 + a1);
        exact -= (a1 - a0) / (o.compressibility * storagePorosity(o, solid / am) * am);
      }
      EXPECT_TRUE(relClose(m.pressure(), exact, 1e-5)) << m.pressure() << " vs " << exact;
    }
    EXPECT_GT(exact, 1e6);  // a 1% compaction raises P by tens of MPa (docs/physics.md 4.3)
  }
}

TEST(FluidUndrained, LumpedAndGridAgreeWhenDiffusionIsFast) {
  // Sealed layer, k = 1e-9 m^2 (paper's undrained run), non-uniform compaction: jittered grains
  // plus random velocity noise. Both models are valid; compare the mean pressure.
  for (const auto storage : {FluidStorage::k2D, FluidStorage::k3D}) {
    FluidOptions o;
    o.storage = storage;
    o.porosityMin = 0.01;
    o.permeability.model = PermeabilityModel::kImposed;
    o.permeability.imposed = 1e-9;
    o.coefficientTolerance = 0.0;
    Compaction c(6, 8, 0.8, true);
    GridPressureModel grid(o, c.grid);
    LumpedPressureModel lumped(o, c.grid, c.grains.view());
    const double h1 = 0.995 * c.h0, tEnd = 5e-5, hdot = (h1 - c.h0) / tEnd;
    const int steps = 500;
    Rng rng(51);
    for (int s = 1; s <= steps; ++s) {
      WallsState w = c.at(c.h0 + hdot * tEnd * s / steps, hdot);
      for (std::size_t p = 0; p < c.grains.x.size(); ++p) {
        c.grains.vx[p] = 0.01 * rng.normal();
        c.grains.x[p] += c.grains.vx[p] * tEnd / steps;
      }
      grid.advance(c.grains.view(), w, tEnd / steps);
      lumped.advance(c.grains.view(), w, tEnd / steps);
    }
    EXPECT_TRUE(relClose(grid.meanPressure(), lumped.meanPressure(), 2e-3))
        << grid.meanPressure() << " vs " << lumped.meanPressure() << " storage "
        << static_cast<int>(storage);
    // and the grid field is nearly uniform (fast diffusion)
    EXPECT_LT(grid.maxPressure() - grid.meanPressure(), 1e-3 * grid.meanPressure());
  }
}

TEST(FluidGalilean, UniformTranslationLeavesPressureUnchanged) {
  FluidOptions o;
  o.permeability.grainDiameter = 2e-3;
  const FluidGrid g = column(6, 5);
  test::TestGrains grains = test::jitteredPacking(61, g.lx, g.zBottom, g.zTop, 2e-3, 0.9e-3, 0.8);
  GridPressureModel m(o, g);
  const double p0 = 1.5e6, u = 0.76, w = -0.1, dt = 2e-6;
  for (double& p : m.pressure()) p = p0;
  WallsState walls{g.zBottom, g.zTop, w, w};
  for (int s = 0; s < 20; ++s) {  // 20 steps of 1.5 um: grains cross cells, Phi changes
    for (std::size_t p = 0; p < grains.x.size(); ++p) {
      grains.vx[p] = u;
      grains.vz[p] = w;
      grains.x[p] += u * dt * 500;  // large moves: 0.76 mm per step
      grains.z[p] += w * dt * 500;
    }
    walls.zBottom += w * dt * 500;
    walls.zTop += w * dt * 500;
    m.advance(grains.view(), walls, dt);
    for (double p : m.pressure()) EXPECT_NEAR(p, p0, 1e-9 * p0);
  }
  // Control: the same step with the top wall moving 1 cm/s faster than the grains (compaction
  // of the pore space by about 1e-5 of the area) does change P.
  walls.vzTop += 0.01;
  m.advance(grains.view(), walls, dt);
  double change = 0.0;
  for (double p : m.pressure()) change = std::max(change, std::abs(p - p0));
  EXPECT_GT(change, 1e-3 * p0);
}

// A seeded random state of the pressure system: heterogeneous k, random source, random P^n.
struct RandomSystem {
  FluidGrid grid;
  PressureSystem system;
  RandomSystem(std::uint64_t seed, int nx, int nz, bool drainedBottom, bool drainedTop, double dt) {
    grid = column(nx, nz);
    Rng rng(seed, 3);
    FluidOptions o;
    const std::size_t n = grid.cells();
    std::vector<double> k(n), storage(n), source(n), pOld(n);
    for (std::size_t c = 0; c < n; ++c) {
      const double solid = 0.6 + 0.3 * rng.uniform();
      k[c] = cellPermeability(o, 1.0 - solid) * std::pow(10.0, 2.0 * rng.uniform() - 1.0);
      storage[c] = o.compressibility * storagePorosity(o, solid);
      source[c] = 100.0 * rng.normal();
      pOld[c] = 1e6 * rng.normal();
    }
    FaceTransmissibilities t;
    computeTransmissibilities(grid, k, o.viscosity, drainedBottom, drainedTop, t);
    WallPressures w{drainedBottom, drainedTop, 1e5, -2e5};
    system.assemble(grid, storage, t, source, w, dt, pOld);
  }
};

TEST(FluidSolvers, FastSolversMatchTheDirectReferenceOnRandomSystems) {
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    for (const double dt : {1e-9, 1e-7, 1e-5}) {
      const bool db = seed % 2 == 0, dtop = seed % 3 == 0;
      const int nx = 3 + static_cast<int>(seed) * 3, nz = 4 + static_cast<int>(seed) * 2;
      RandomSystem r(seed, nx, nz, db, dtop, dt);
      PressureLinearSolver ref(FluidSolver::kDirect, 1e-12, 1000);
      Eigen::VectorXd xr = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(r.grid.cells()));
      ref.solve(r.system, xr);
      // The reference really solves the system.
      EXPECT_LT((r.system.matrix() * xr - r.system.rhs()).norm(), 1e-10 * r.system.rhs().norm());
      for (auto kind : {FluidSolver::kDirectReuse, FluidSolver::kCg, FluidSolver::kFftPcg}) {
        PressureLinearSolver s(kind, 1e-13, 5000);
        Eigen::VectorXd x = Eigen::VectorXd::Zero(xr.size());
        s.solve(r.system, x);
        EXPECT_LT((x - xr).norm(), kSolverRel * xr.norm())
            << "seed " << seed << " dt " << dt << " solver " << static_cast<int>(kind);
      }
      ++cases;
    }
  }
  EXPECT_EQ(cases, 18);
}

// An iterative solver stopped at its iteration limit says so (the grid model counts these and
// stops the run past GridPressureModel::kMaxNonConvergedSolves); a full solve says it converged.
TEST(FluidSolvers, IterativeSolversReportNonConvergence) {
  RandomSystem r(3, 12, 10, true, false, 1e-5);
  for (auto kind : {FluidSolver::kCg, FluidSolver::kFftPcg}) {
    PressureLinearSolver limited(kind, 1e-15, 1);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(r.grid.cells()));
    limited.solve(r.system, x);
    EXPECT_FALSE(limited.lastConverged()) << static_cast<int>(kind);
    PressureLinearSolver full(kind, 1e-12, 5000);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(r.grid.cells()));
    full.solve(r.system, y);
    EXPECT_TRUE(full.lastConverged()) << static_cast<int>(kind);
  }
  PressureLinearSolver direct(FluidSolver::kDirect, 1e-12, 1);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(r.grid.cells()));
  direct.solve(r.system, z);
  EXPECT_TRUE(direct.lastConverged());
}

TEST(FluidSolvers, FftPreconditionerIsExactForXUniformCoefficients) {
  // Coefficients constant along x: M = A, so PCG converges in one iteration.
  FluidOptions o;
  o.bottom = FluidBoundary::kDrained;
  o.permeability.model = PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-12;
  o.solver = FluidSolver::kFftPcg;
  const FluidGrid g = column(16, 9);
  const test::TestGrains grains = test::cellCentredGrains(g, 0.8);
  GridPressureModel m(o, g);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  m.deposit(grains.view(), walls);
  Rng rng(71);
  for (double& p : m.pressure()) p = 1e6 * rng.normal();
  m.solve(walls, 1e-6);
  EXPECT_LE(m.solver().lastIterations(), 2);
}

TEST(FluidSolvers, DirectReuseSkipsRefactorisationWhenTheMatrixIsUnchanged) {
  FluidOptions o;
  o.top = FluidBoundary::kDrained;
  o.solver = FluidSolver::kDirectReuse;
  const FluidGrid g = column(5, 5);
  const test::TestGrains grains = test::cellCentredGrains(g, 0.8);
  GridPressureModel m(o, g);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  m.deposit(grains.view(), walls);
  for (double& p : m.pressure()) p = 1e6;
  for (int s = 0; s < 10; ++s) m.solve(walls, 1e-6);
  EXPECT_EQ(m.solver().factorisations(), 1);
  m.solve(walls, 2e-6);  // new dt: new matrix
  EXPECT_EQ(m.solver().factorisations(), 2);
}

TEST(FluidModelChoice, AutoPicksLumpedForThePaperUndrainedCaseAndGridOtherwise) {
  FluidOptions o;  // Carman-Kozeny, 2 mm grains, undrained, auto
  const FluidGrid g = column(12, 6);
  const test::TestGrains grains =
      test::jitteredPacking(81, g.lx, g.zBottom, g.zTop, 2e-3, 0.9e-3, 0.5);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  const ModelChoice undrained = chooseModel(o, grains.view(), walls, g.lx, 1e-7);
  EXPECT_EQ(undrained.model, FluidModel::kLumped) << undrained.reason;
  EXPECT_LT(undrained.ratio, 1.0);
  auto model = makePorePressureModel(o, grains.view(), walls, g.lx, 1e-7);
  ASSERT_TRUE(model);
  EXPECT_EQ(model->kind(), FluidModel::kLumped);
  // Drained walls, or low permeability: grid.
  FluidOptions d = o;
  d.top = FluidBoundary::kDrained;
  EXPECT_EQ(chooseModel(d, grains.view(), walls, g.lx, 1e-7).model, FluidModel::kGrid);
  FluidOptions tight = o;
  tight.permeability.model = PermeabilityModel::kImposed;
  tight.permeability.imposed = 1e-14;
  const ModelChoice t = chooseModel(tight, grains.view(), walls, g.lx, 1e-7);
  EXPECT_EQ(t.model, FluidModel::kGrid);
  EXPECT_GT(t.ratio, 1e3);
  // Override.
  FluidOptions forced = o;
  forced.model = FluidModel::kGrid;
  EXPECT_EQ(makePorePressureModel(forced, grains.view(), walls, g.lx, 1e-7)->kind(),
            FluidModel::kGrid);
  FluidOptions none = o;
  none.model = FluidModel::kNone;
  EXPECT_EQ(makePorePressureModel(none, grains.view(), walls, g.lx, 1e-7), nullptr);
}

TEST(FluidOptionsValidation, ReportsEveryProblemWithItsKey) {
  FluidOptions o;
  o.compressibility = 1e-3;
  o.viscosity = -1.0;
  o.model = FluidModel::kLumped;
  o.top = FluidBoundary::kDrained;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fluid.compressibility = 0.001"), std::string::npos) << m;
    EXPECT_NE(m.find("fluid.viscosity"), std::string::npos) << m;
    EXPECT_NE(m.find("lumped"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  FluidOptions k;
  k.permeability.model = PermeabilityModel::kImposed;
  k.permeability.imposed = 1e-3;
  EXPECT_THROW(k.validate(), InputError);
  EXPECT_NO_THROW(FluidOptions{}.validate());
}

TEST(FluidStability, CouplingCheckRefusesATimeStepAboveTheFluidLimit) {
  FluidOptions o;
  o.compressibility = 1e-12;
  CouplingCheck c;
  c.minGrainRadius = 0.8e-3;
  c.minGrainMass = 2650.0 * std::numbers::pi * 0.8e-3 * 0.8e-3;
  c.cellSize = 4e-3;
  o.permeability.model = PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-18;  // no diffusion relief: k_eff = k_f
  const double kf = fluidGrainStiffness(o, c.minGrainRadius, c.cellSize, c.porosity);
  const double limit = std::sqrt(c.minGrainMass / kf);
  c.dt = 0.9 * limit;
  EXPECT_NO_THROW(checkStability(o, c));
  c.dt = 1.1 * limit;
  EXPECT_THROW(checkStability(o, c), InputError);
  // Fast diffusion relieves the stiffness: the same step is accepted with k = 1e-9 m^2.
  o.permeability.imposed = 1e-9;
  EXPECT_LT(effectiveFluidGrainStiffness(o, c.minGrainRadius, c.cellSize, c.porosity, c.dt),
            1e-3 * kf);
  EXPECT_NO_THROW(checkStability(o, c));
}

}  // namespace
}  // namespace liqcrit::sim::fluid
