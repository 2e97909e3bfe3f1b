// The cavitation floor (cavitation.hpp): its scene keys and their refusals, the active-set and
// projected-Jacobi solves of the obstacle problem against projected Gauss-Seidel run to a tight
// tolerance, the floor in the grid model on every solver path of a dilating layer (with the
// vapour closing the volume balance), and the lumped model's one-cell case.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/fluid/cavitation.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/jacobi_pressure.hpp"
#include "liqcrit/sim/fluid/lumped_pressure.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/pressure_step.hpp"
#include "liqcrit/sim/fluid/scene_fluid.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"
#include "scratch_file.hpp"
#include "test_fluid_support.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim::fluid {
namespace {

// Two exact solutions of the same obstacle problem (active set: banded Cholesky; reference:
// projected Gauss-Seidel stopped at a change of 1e-15 max |x|): round-off times the condition
// number of the free cells' matrix, and the reference's stopping error over (1 - its rate).
constexpr double kObstacleRel = 1e-9;
// Solutions of one problem from solvers with a 1e-12 relative tolerance (CG, FFT-PCG) or a
// 1e-13 error bound (Jacobi), against direct ones.
constexpr double kSolverRel = 1e-8;

// ---- keys -------------------------------------------------------------------------------

TEST(CavitationKeys, DefaultsAreAtmosphereAndWaterVapourAndOff) {
  const SceneDef s = loadScene("", {}, "t.ini");
  EXPECT_EQ(s.fluid.ambient_pressure, 101325.0);
  EXPECT_EQ(s.fluid.cavitation_pressure, 2339.0);
  EXPECT_FALSE(s.fluid.cavitation);
  const SceneDef on =
      loadScene("[fluid]\nmodel = grid\ncavitation = on\n",
                {"fluid.ambient_pressure=0.5 MPa", "fluid.cavitation_pressure=2 kPa"}, "t.ini");
  EXPECT_TRUE(on.fluid.cavitation);
  EXPECT_DOUBLE_EQ(on.fluid.ambient_pressure, 5e5);
  EXPECT_DOUBLE_EQ(on.fluid.cavitation_pressure, 2e3);
  EXPECT_DOUBLE_EQ(fluidOptionsFromScene(on).cavitationFloor(), 2e3 - 5e5);
}

TEST(CavitationKeys, BadValuesAreRefusedInOneLineNamingTheKey) {
  struct Case {
    std::vector<std::string> sets;
    std::string key;
  };
  const std::vector<Case> cases = {
      {{"fluid.model=grid", "fluid.cavitation=maybe"}, "fluid.cavitation"},
      {{"fluid.model=grid", "fluid.ambient_pressure=0"}, "fluid.ambient_pressure"},
      {{"fluid.model=grid", "fluid.ambient_pressure=-1e5"}, "fluid.ambient_pressure"},
      {{"fluid.model=grid", "fluid.ambient_pressure=high"}, "fluid.ambient_pressure"},
      {{"fluid.model=grid", "fluid.cavitation_pressure=2e5"}, "fluid.cavitation_pressure"},
      {{"fluid.model=grid", "fluid.cavitation_pressure=nan"}, "fluid.cavitation_pressure"},
      {{"fluid.model=grid", "fluid.cavitation_pressure=-1e10"}, "fluid.cavitation_pressure"},
  };
  for (const Case& c : cases) {
    std::string msg;
    try {
      loadScene("", c.sets, "t.ini");
    } catch (const InputError& e) {
      msg = e.what();
    }
    ASSERT_FALSE(msg.empty()) << c.sets.back();
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // A fluid-less scene does not check the fluid's values.
  EXPECT_NO_THROW(loadScene("", {"fluid.cavitation_pressure=2e5"}, "t.ini"));
}

// ---- the obstacle problem ---------------------------------------------------------------

FluidGrid layer(int nx, int nz) {
  FluidGrid g;
  g.nx = nx;
  g.nz = nz;
  g.lx = nx * 2e-3;
  g.zBottom = 1e-3;
  g.zTop = 1e-3 + nz * 2e-3;
  return g;
}

// A seeded random pressure step (k over two decades around kScale x Carman-Kozeny, random
// source and P^n), drained walls at P = 0 as a scene's.
PressureSystem randomSystem(const FluidGrid& grid, std::uint64_t seed, double dt, double kScale) {
  Rng rng(seed, 11);
  FluidOptions o;
  const std::size_t n = grid.cells();
  std::vector<double> k(n), storage(n), source(n), pOld(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double solid = 0.6 + 0.3 * rng.uniform();
    k[c] = kScale * cellPermeability(o, 1.0 - solid) * std::pow(10.0, 2.0 * rng.uniform() - 1.0);
    storage[c] = o.compressibility * storagePorosity(o, solid);
    source[c] = 100.0 * rng.normal();
    pOld[c] = 1e5 * rng.normal();
  }
  FaceTransmissibilities t;
  computeTransmissibilities(grid, k, o.viscosity, true, seed % 2 == 0, t);
  PressureSystem s;
  s.assemble(grid, storage, t, source, WallPressures{true, seed % 2 == 0, 0.0, 0.0}, dt, pOld);
  return s;
}

// A floor at about the given quantile of the unconstrained solution.
double quantileFloor(const PressureSystem& s, double q) {
  PressureLinearSolver direct(FluidSolver::kDirect, 1e-12, 1000);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.rhs().size());
  direct.solve(s, x);
  std::vector<double> v(x.data(), x.data() + x.size());
  std::sort(v.begin(), v.end());
  // Between two values, so that at least one cell is below it and one above.
  const auto i =
      std::min(static_cast<std::size_t>(q * static_cast<double>(v.size() - 1)), v.size() - 2);
  return 0.5 * (v[i] + v[i + 1]);
}

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double d : v) m = std::max(m, std::abs(d));
  return m;
}

// The complementarity conditions of x: x >= floor, w = A x - b >= 0 where x = floor, w = 0
// elsewhere (to tolerance), and the count held at the floor.
std::size_t checkComplementarity(const PressureOperator& a, const double* b, double floor,
                                 const std::vector<double>& x, double rel) {
  const std::size_t n = x.size();
  std::vector<double> ax(n);
  a.apply(x.data(), ax.data());
  double scale = 0.0;
  for (std::size_t c = 0; c < n; ++c)
    scale = std::max(scale, std::abs(b[c]) + a.diagonal(c) * std::abs(x[c]));
  std::size_t held = 0;
  for (std::size_t c = 0; c < n; ++c) {
    EXPECT_GE(x[c], floor) << c;
    const double w = ax[c] - b[c];
    if (x[c] == floor) {
      ++held;
      EXPECT_GE(w, -rel * scale) << c;
    } else {
      EXPECT_LE(std::abs(w), rel * scale) << c;
    }
  }
  return held;
}

TEST(CavitationSolve, ActiveSetMatchesProjectedGaussSeidelOnRandomSystems) {
  struct Shape {
    int nx, nz;
  };
  int cases = 0;
  for (const Shape shape : {Shape{1, 6}, Shape{2, 5}, Shape{5, 4}, Shape{8, 6}, Shape{12, 9}}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      for (const double dt : {1e-7, 1e-5}) {
        for (const double share : {0.1, 0.5, 0.9}) {
          const FluidGrid g = layer(shape.nx, shape.nz);
          const PressureSystem s = randomSystem(g, seed, dt, 1e-4);
          const double floor = quantileFloor(s, share);
          const PressureOperator a{&g, &s.storageDiagonal(), &s.faces()};
          const std::size_t n = g.cells();
          std::vector<double> x(n, 0.0), reference(n, 0.0);
          PressureLinearSolver direct(FluidSolver::kDirect, 1e-12, 1000);
          Eigen::VectorXd start = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
          direct.solve(s, start);
          x.assign(start.data(), start.data() + n);
          CavitationSolver solver;
          solver.solve(a, s.rhs().data(), floor, x.data());
          EXPECT_TRUE(solver.lastConverged());
          bool converged = false;
          projectedGaussSeidel(a, s.rhs().data(), floor, reference.data(), 1e-15, 2000000,
                               &converged);
          ASSERT_TRUE(converged) << shape.nx << " x " << shape.nz << " seed " << seed;
          double worst = 0.0;
          for (std::size_t c = 0; c < n; ++c)
            worst = std::max(worst, std::abs(x[c] - reference[c]));
          EXPECT_LE(worst, kObstacleRel * maxAbs(reference))
              << shape.nx << " x " << shape.nz << " seed " << seed << " dt " << dt;
          const std::size_t held = checkComplementarity(a, s.rhs().data(), floor, x, 1e-10);
          EXPECT_EQ(held, solver.lastActive());
          // The floor is not blind: the unconstrained solution went below it.
          EXPECT_LT(start.minCoeff(), floor);
          EXPECT_GT(held, 0u);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 90);
}

TEST(CavitationSolve, ProjectedJacobiMatchesProjectedGaussSeidelWhereStorageDominates) {
  int iterated = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const double dt : {1e-8, 1e-7, 1e-6}) {
      const FluidGrid g = layer(9 + static_cast<int>(seed), 6);
      const PressureSystem s = randomSystem(g, seed, dt, 2e-5);  // k about 1e-14 m^2
      JacobiPressureSolver jacobi;
      if (jacobi.setup(g, s.storageDiagonal(), s.faces()) > kJacobiMaxRatio) continue;
      const double floor = quantileFloor(s, 0.4);
      const PressureOperator a{&g, &s.storageDiagonal(), &s.faces()};
      std::vector<double> x(g.cells(), 0.0), reference(g.cells(), 0.0);
      jacobi.solve(s.rhs().data(), x.data(), 1e-13, 200, &floor);
      EXPECT_TRUE(jacobi.lastConverged());
      bool converged = false;
      projectedGaussSeidel(a, s.rhs().data(), floor, reference.data(), 1e-15, 100000, &converged);
      ASSERT_TRUE(converged);
      double worst = 0.0;
      for (std::size_t c = 0; c < x.size(); ++c)
        worst = std::max(worst, std::abs(x[c] - reference[c]));
      EXPECT_LE(worst, kSolverRel * maxAbs(reference)) << "seed " << seed << " dt " << dt;
      EXPECT_GT(checkComplementarity(a, s.rhs().data(), floor, x, 1e-8), 0u);
      ++iterated;
    }
  }
  EXPECT_GE(iterated, 8);
}

TEST(CavitationSolve, ShareAtOrBelowCountsTheFloorItself) {
  EXPECT_DOUBLE_EQ(shareAtOrBelow({-3.0, -2.0, -1.0, 0.0}, -2.0), 0.5);
  EXPECT_DOUBLE_EQ(shareAtOrBelow({1.0, 2.0}, -2.0), 0.0);
  EXPECT_DOUBLE_EQ(shareAtOrBelow({}, -2.0), 0.0);
}

// ---- the grid model ---------------------------------------------------------------------

// A dilating layer: the top wall rises and the grains follow it (div u_s > 0 everywhere), so a
// sealed or slowly drained layer goes into suction at about div u_s / (beta Phi) Pa/s.
struct DilatingLayer {
  FluidGrid grid = layer(8, 6);
  ::liqcrit::test::TestGrains grains;
  double speed = 0.02;  // m/s, top wall
  DilatingLayer() {
    grains =
        ::liqcrit::test::jitteredPacking(31, grid.lx, grid.zBottom, grid.zTop, 1.7e-3, 0.8e-3, 0.8);
    for (std::size_t p = 0; p < grains.x.size(); ++p)
      grains.vz[p] = speed * (grains.z[p] - grid.zBottom) / grid.height();
  }
  WallsState step(double dt) {
    for (std::size_t p = 0; p < grains.x.size(); ++p) grains.z[p] += grains.vz[p] * dt;
    grid.zTop += speed * dt;
    return WallsState{grid.zBottom, grid.zTop, 0.0, speed};
  }
};

FluidOptions dilationOptions(FluidSolver solver, bool cavitation, double dtRegime) {
  FluidOptions o;
  o.bottom = o.top = FluidBoundary::kDrained;
  o.permeability.model = PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-14;
  o.solver = solver;
  o.cavitation = cavitation;
  (void)dtRegime;
  return o;
}

struct PathCase {
  FluidSolver solver;
  double dt;  // 2e-6 s: storage dominates (Jacobi on auto); 2e-4 s: banded Cholesky on auto
  const char* name;
};

const std::vector<PathCase>& paths() {
  static const std::vector<PathCase> p = {
      {FluidSolver::kAuto, 2e-6, "auto (Jacobi)"},
      {FluidSolver::kAuto, 2e-4, "auto (banded)"},
      {FluidSolver::kDirect, 2e-6, "direct"},
      {FluidSolver::kDirectReuse, 2e-4, "direct-reuse"},
      {FluidSolver::kCg, 2e-6, "cg"},
      {FluidSolver::kFftPcg, 2e-4, "fft-pcg"},
  };
  return p;
}

TEST(CavitationGrid, TheFloorHoldsOnEverySolverPathAndTheVapourClosesTheBalance) {
  for (const PathCase& path : paths()) {
    for (const bool cavitation : {false, true}) {
      const FluidOptions o = dilationOptions(path.solver, cavitation, path.dt);
      DilatingLayer layerState;
      GridPressureModel m(o, layerState.grid);
      if (path.solver == FluidSolver::kAuto) {
        ASSERT_TRUE(m.bandedPath()) << path.name;
      }
      const double floor = o.cavitationFloor();
      double lowest = 0.0, worstBalance = 0.0;
      std::size_t heldSteps = 0;
      for (int s = 0; s < 40; ++s) {
        m.advance(layerState.grains.view(), layerState.step(path.dt), path.dt);
        lowest = std::min(lowest, m.minPressure());
        worstBalance =
            std::max(worstBalance, std::abs(m.lastBalanceResidual()) / m.lastBalanceScale());
        if (shareAtOrBelow(m.pressure(), floor) > 0.0) ++heldSteps;
      }
      if (path.solver == FluidSolver::kAuto) {
        EXPECT_EQ(m.iterating(), path.dt < 1e-5) << path.name;
      }
      // Not blind: without the floor the layer goes well below it.
      if (!cavitation) {
        EXPECT_LT(lowest, 2.0 * floor) << path.name;
        EXPECT_EQ(m.vapourArea(), 0.0);
        continue;
      }
      EXPECT_GE(lowest, floor) << path.name;
      EXPECT_GT(heldSteps, 10u) << path.name;
      EXPECT_GT(m.vapourArea(), 0.0) << path.name;
      EXPECT_EQ(m.nonConvergedSolves(), 0) << path.name;
      EXPECT_LT(worstBalance, kSolverRel) << path.name;
    }
  }
}

TEST(CavitationGrid, SolverPathsAgreeWithEachOtherAndSolveTheObstacleProblem) {
  for (const double dt : {2e-6, 2e-4}) {
    std::vector<std::vector<double>> results;
    std::vector<std::string> names;
    for (const FluidSolver solver :
         {FluidSolver::kDirect, FluidSolver::kAuto, FluidSolver::kDirectReuse, FluidSolver::kCg,
          FluidSolver::kFftPcg}) {
      const FluidOptions o = dilationOptions(solver, true, dt);
      DilatingLayer layerState;
      GridPressureModel m(o, layerState.grid);
      for (int s = 0; s < 25; ++s) m.advance(layerState.grains.view(), layerState.step(dt), dt);
      results.push_back(m.pressure());
      names.push_back(
          toString(solver == FluidSolver::kAuto ? FluidModel::kAuto : FluidModel::kGrid) +
          " solver " + std::to_string(static_cast<int>(solver)));
      if (solver != FluidSolver::kDirect) continue;
      // The direct model's last step is the obstacle problem of its own system (whose right-hand
      // side holds the vapour of the step before): complementarity, and the same answer as
      // projected Gauss-Seidel on that system.
      const PressureSystem& sys = m.system();
      const PressureOperator a{&sys.grid(), &sys.storageDiagonal(), &sys.faces()};
      EXPECT_GT(checkComplementarity(a, sys.rhs().data(), o.cavitationFloor(), m.pressure(), 1e-9),
                0u);
      std::vector<double> reference(m.pressure().size(), 0.0);
      bool converged = false;
      projectedGaussSeidel(a, sys.rhs().data(), o.cavitationFloor(), reference.data(), 1e-15,
                           2000000, &converged);
      ASSERT_TRUE(converged);
      double worst = 0.0;
      for (std::size_t c = 0; c < reference.size(); ++c)
        worst = std::max(worst, std::abs(reference[c] - m.pressure()[c]));
      EXPECT_LE(worst, kObstacleRel * maxAbs(reference)) << "dt " << dt;
    }
    for (std::size_t r = 1; r < results.size(); ++r) {
      double worst = 0.0;
      for (std::size_t c = 0; c < results[0].size(); ++c)
        worst = std::max(worst, std::abs(results[r][c] - results[0][c]));
      EXPECT_LE(worst, kSolverRel * maxAbs(results[0])) << names[r] << " dt " << dt;
    }
  }
}

TEST(CavitationGrid, AFloorNeverReachedChangesNothing) {
  for (const PathCase& path : paths()) {
    FluidOptions off = dilationOptions(path.solver, false, path.dt);
    FluidOptions on = off;
    on.cavitation = true;
    on.cavitationPressure = -1e9;  // a tensile strength the layer never reaches
    DilatingLayer a, b;
    GridPressureModel ma(off, a.grid), mb(on, b.grid);
    for (int s = 0; s < 20; ++s) {
      ma.advance(a.grains.view(), a.step(path.dt), path.dt);
      mb.advance(b.grains.view(), b.step(path.dt), path.dt);
    }
    EXPECT_EQ(ma.pressure(), mb.pressure()) << path.name;
  }
}

// The vapour is part of the model's checkpoint: a stop and resume gives the same bits.
TEST(CavitationGrid, CheckpointCarriesTheVapour) {
  for (const PathCase& path : {paths()[0], paths()[1], paths()[2]}) {
    const FluidOptions o = dilationOptions(path.solver, true, path.dt);
    DilatingLayer whole, resumed;
    GridPressureModel a(o, whole.grid);
    for (int s = 0; s < 15; ++s) a.advance(whole.grains.view(), whole.step(path.dt), path.dt);
    ASSERT_GT(a.vapourArea(), 0.0) << path.name;
    const liqcrit::test::ScratchFile scratch("cavitation_checkpoint.bin");
    const std::string& file = scratch.path();
    CheckpointWriter out;
    a.save(out);
    out.save(file);
    for (int s = 0; s < 15; ++s) resumed.step(path.dt);
    GridPressureModel b(o, resumed.grid), fresh(o, resumed.grid);
    CheckpointReader in(file);
    b.load(in);
    for (int s = 0; s < 10; ++s) {
      const WallsState w = whole.step(path.dt);
      resumed.step(path.dt);
      a.advance(whole.grains.view(), w, path.dt);
      b.advance(resumed.grains.view(), w, path.dt);
      fresh.advance(resumed.grains.view(), w, path.dt);
    }
    EXPECT_EQ(a.pressure(), b.pressure()) << path.name;
    EXPECT_EQ(a.vapour(), b.vapour()) << path.name;
    EXPECT_NE(a.vapour(), fresh.vapour()) << path.name;  // the state matters
  }
}

// ---- the lumped model -------------------------------------------------------------------

TEST(CavitationLumped, VapourIsFilledBeforeThePressureRises) {
  FluidOptions o;
  o.model = FluidModel::kLumped;
  o.storage = FluidStorage::k2D;  // the exact per-step law: reversible
  o.cavitation = true;
  const FluidGrid g = layer(8, 6);
  const ::liqcrit::test::TestGrains grains =
      ::liqcrit::test::jitteredPacking(5, g.lx, g.zBottom, g.zTop, 1.7e-3, 0.8e-3, 0.8);
  LumpedPressureModel m(o, g, grains.view());
  const double floor = o.cavitationFloor();
  double top = g.zTop;
  const double step = 1e-6;  // m per step: about 0.45 MPa of unconstrained suction per step
  for (int s = 0; s < 10; ++s) {
    top += step;
    m.advance(grains.view(), WallsState{g.zBottom, top, 0.0, 0.0}, 1e-6);
    EXPECT_GE(m.pressure(), floor);
  }
  EXPECT_EQ(m.pressure(), floor);
  EXPECT_GT(m.deficit(), 0.0);
  EXPECT_GT(m.vapourArea(), 0.0);
  // Back down: the vapour is filled first (P stays at the floor), then P returns to 0.
  for (int s = 0; s < 9; ++s) {
    top -= step;
    m.advance(grains.view(), WallsState{g.zBottom, top, 0.0, 0.0}, 1e-6);
    EXPECT_EQ(m.pressure(), floor) << s;
  }
  top -= step;
  m.advance(grains.view(), WallsState{g.zBottom, top, 0.0, 0.0}, 1e-6);
  EXPECT_NEAR(m.pressure(), 0.0, 1e-6 * std::abs(floor));
  EXPECT_NEAR(m.deficit(), 0.0, 1e-6 * std::abs(floor));
}

}  // namespace
}  // namespace liqcrit::sim::fluid
