// Grid fields and coupling of the pore fluid: kernel, deposit, permeability, divergence (Galilean
// invariance), fluid forces (force balance), wall force.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liqcrit/sim/fluid/fluid_force.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/solid_divergence.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"
#include "liqcrit/sim/fluid/tent_kernel.hpp"
#include "test_fluid_support.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim::fluid {
namespace {

using test::kExactRel;
using test::relClose;

// Round-off of sums over O(1e3) terms of mixed sign, relative to the sum of magnitudes.
constexpr double kSumRel = 1e-12;

FluidGrid testGrid() {
  FluidGrid g;
  g.nx = 7;
  g.nz = 5;
  g.lx = 0.028;
  g.zBottom = 0.001;
  g.zTop = 0.021;
  return g;
}

TEST(FluidKernel, WeightsArePartitionOfUnityAndContinuous) {
  const FluidGrid g = testGrid();
  Rng rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    // Include positions outside the box in x and beyond the walls in z.
    const double x = (rng.uniform() * 3.0 - 1.0) * g.lx;
    const double z = g.zBottom - 0.2 * g.height() + 1.4 * g.height() * rng.uniform();
    const TentStencil s = tentStencil(g, x, z);
    double sum = 0.0;
    for (int j = 0; j < 4; ++j) {
      EXPECT_GE(s.weight[j], 0.0);
      EXPECT_LT(s.cell[j], g.cells());
      sum += s.weight[j];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    // Continuity: a tiny move changes the weights on each cell by O(move / dx).
    const double h = 1e-9 * g.dx();
    const TentStencil t = tentStencil(g, x + h, z + h);
    std::vector<double> a(g.cells(), 0.0), b(g.cells(), 0.0);
    for (int j = 0; j < 4; ++j) {
      a[s.cell[j]] += s.weight[j];
      b[t.cell[j]] += t.weight[j];
    }
    for (std::size_t c = 0; c < g.cells(); ++c) EXPECT_NEAR(a[c], b[c], 1e-7);
  }
}

TEST(FluidKernel, PeriodicImageGivesSameStencil) {
  const FluidGrid g = testGrid();
  const TentStencil a = tentStencil(g, 0.3 * g.dx(), g.zCentre(2) + 0.1 * g.dz());
  const TentStencil b = tentStencil(g, 0.3 * g.dx() + 2.0 * g.lx, g.zCentre(2) + 0.1 * g.dz());
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(a.cell[j], b.cell[j]);
    EXPECT_NEAR(a.weight[j], b.weight[j], 1e-12);
  }
  // The grain left of the first centre shares weight with the last column (wrap).
  EXPECT_EQ(a.cell[0] % static_cast<std::size_t>(g.nx), static_cast<std::size_t>(g.nx - 1));
}

TEST(FluidDeposit, SolidAreaIsConservedAndVelocityIsMassWeighted) {
  const FluidGrid g = testGrid();
  test::TestGrains grains = test::jitteredPacking(3, g.lx, g.zBottom, g.zTop, 2e-3, 0.9e-3, 0.9);
  Rng rng(5);
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    grains.vx[p] = rng.normal();
    grains.vz[p] = rng.normal();
  }
  SolidFields s;
  depositSolid(g, grains.view(), s);
  double deposited = 0.0, momentumX = 0.0, momentumZ = 0.0;
  for (std::size_t c = 0; c < g.cells(); ++c) {
    deposited += s.solidFraction[c] * g.cellArea();
    momentumX += s.solidFraction[c] * g.cellArea() * s.ux[c];
    momentumZ += s.solidFraction[c] * g.cellArea() * s.uz[c];
  }
  double px = 0.0, pz = 0.0;
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    const double v = std::numbers::pi * grains.r[p] * grains.r[p];
    px += v * grains.vx[p];
    pz += v * grains.vz[p];
  }
  EXPECT_TRUE(relClose(deposited, solidArea(grains.view()), kExactRel));
  EXPECT_NEAR(momentumX, px, kSumRel * solidArea(grains.view()) * 10.0);
  EXPECT_NEAR(momentumZ, pz, kSumRel * solidArea(grains.view()) * 10.0);
}

TEST(FluidDeposit, CellCentredGrainsGiveTheExactSolidFraction) {
  const FluidGrid g = testGrid();
  const test::TestGrains grains = test::cellCentredGrains(g, 0.8);
  SolidFields s;
  depositSolid(g, grains.view(), s);
  for (double rho : s.solidFraction) EXPECT_TRUE(relClose(rho, 0.8, kExactRel));
}

TEST(FluidPermeability, MappingSendsHexagonalToFccAndMatchesTable) {
  // 2D hexagonal pi/(2 sqrt 3) -> 3D FCC pi/(3 sqrt 2) (docs/physics.md section 1.3).
  const double hex = std::numbers::pi / (2.0 * std::sqrt(3.0));
  const double fcc = std::numbers::pi / (3.0 * std::sqrt(2.0));
  EXPECT_NEAR(1.0 - porosity3DFromSolid2D(hex), fcc, 1e-6);
  EXPECT_NEAR(porosity3DFromSolid2D(0.80), 0.387, 1e-3);
  EXPECT_NEAR(porosity3DFromSolid2D(0.86), 0.316, 1e-3);
  // Carman-Kozeny: d = 1 mm, Phi_3D = 0.36 gives 6.3e-10 m^2 (docs/physics.md section 1.3).
  // Find the 2D porosity that maps to Phi_3D = 0.36 and check k there.
  FluidOptions o;
  o.permeability.grainDiameter = 1e-3;
  const double rho2 = std::pow((1.0 - 0.36) / kSolid2DTo3DPrefactor, 2.0 / 3.0);
  EXPECT_NEAR(cellPermeability(o, 1.0 - rho2), 6.3e-10, 0.05e-10);
  // Clamps: an empty cell gets at most the maximum, a solid one at least the minimum.
  EXPECT_LE(cellPermeability(o, 1.0), o.permeability.maximum);
  EXPECT_GE(cellPermeability(o, 0.0), o.permeability.minimum);
  // Imposed.
  o.permeability.model = PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-14;
  EXPECT_EQ(cellPermeability(o, 0.3), 1e-14);
}

TEST(FluidStorage, PorosityChoiceIsAParameter) {
  FluidOptions o;
  o.storage = FluidStorage::k2D;
  EXPECT_NEAR(storagePorosity(o, 0.82), 0.18, 1e-15);
  o.storage = FluidStorage::k3D;
  EXPECT_NEAR(storagePorosity(o, 0.82), porosity3DFromSolid2D(0.82), 1e-15);
  EXPECT_GT(storagePorosity(o, 0.82), 0.3);  // the 3D pore fraction is about twice the 2D one
}

TEST(FluidDivergence, UniformTranslationIsDivergenceFree) {
  const FluidGrid g = testGrid();
  test::TestGrains grains = test::jitteredPacking(8, g.lx, g.zBottom, g.zTop, 2e-3, 0.9e-3, 0.9);
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    grains.vx[p] = 0.76;
    grains.vz[p] = -0.05;
  }
  WallsState walls{g.zBottom, g.zTop, -0.05, -0.05};
  SolidFields s;
  depositSolid(g, grains.view(), s);
  std::vector<double> div;
  computeSolidDivergence(g, s, walls, div);
  for (double d : div) EXPECT_NEAR(d, 0.0, 1e-12 * 0.76 / g.dx());
}

TEST(FluidDivergence, IntegralIsTheWallAreaRate) {
  const FluidGrid g = testGrid();
  test::TestGrains grains = test::jitteredPacking(9, g.lx, g.zBottom, g.zTop, 2e-3, 0.9e-3, 0.9);
  Rng rng(10);
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    grains.vx[p] = rng.normal();
    grains.vz[p] = rng.normal();
  }
  WallsState walls{g.zBottom, g.zTop, 0.1, -0.3};
  SolidFields s;
  depositSolid(g, grains.view(), s);
  std::vector<double> div;
  computeSolidDivergence(g, s, walls, div);
  double integral = 0.0, magnitude = 0.0;
  for (double d : div) {
    integral += d * g.cellArea();
    magnitude += std::abs(d) * g.cellArea();
  }
  EXPECT_NEAR(integral, g.lx * (walls.vzTop - walls.vzBottom), kSumRel * magnitude);
}

// Grid model with P set by hand, to test the force stage alone.
struct ForceFixture {
  FluidOptions options;
  FluidGrid grid = testGrid();
  test::TestGrains grains;
  GridPressureModel model;
  explicit ForceFixture(FluidOptions o, test::TestGrains g)
      : options(o), grains(std::move(g)), model(o, testGrid()) {
    model.deposit(grains.view(), WallsState{grid.zBottom, grid.zTop, 0.0, 0.0});
  }
};

TEST(FluidForce, SumOfGrainForcesIsMinusIntegralOfGradP) {
  for (const FluidBoundary b : {FluidBoundary::kDrained, FluidBoundary::kUndrained}) {
    FluidOptions o;
    o.bottom = o.top = b;
    o.bottomPressure = 3e5;
    o.topPressure = -1e5;
    const FluidGrid g = testGrid();
    ForceFixture f(o, test::jitteredPacking(21, g.lx, g.zBottom, g.zTop, 1.7e-3, 0.8e-3, 0.9));
    Rng rng(22);
    for (double& p : f.model.pressure()) p = 2e6 * (rng.uniform() - 0.5);
    std::vector<double> gx, gz;
    computePressureGradient(g, f.model.pressure(), gx, gz);
    GrainForcesOut out = f.grains.forces();
    addFluidForces(g, gx, gz, f.model.solid().solidFraction, f.grains.view(), out);
    double fx = 0.0, fz = 0.0, mag = 0.0, ix = 0.0, iz = 0.0;
    for (std::size_t p = 0; p < f.grains.x.size(); ++p) {
      fx += f.grains.fx[p];
      fz += f.grains.fz[p];
      mag += std::abs(f.grains.fx[p]) + std::abs(f.grains.fz[p]);
    }
    for (std::size_t c = 0; c < g.cells(); ++c) {
      ix += gx[c] * g.cellArea();
      iz += gz[c] * g.cellArea();
    }
    EXPECT_NEAR(fx, -ix, kSumRel * mag);
    EXPECT_NEAR(fz, -iz, kSumRel * mag);
    // The z integral telescopes to the boundary rows: grains + wall plates feel no net force.
    const double walls =
        topWallFluidForce(g, f.model.pressure()) + bottomWallFluidForce(g, f.model.pressure());
    EXPECT_NEAR(fz + walls, 0.0, kSumRel * mag);
  }
}

TEST(FluidForce, ReusedStencilsGiveTheSameForces) {
  const FluidGrid g = testGrid();
  FluidOptions o;
  ForceFixture f(o, test::jitteredPacking(25, g.lx, g.zBottom, g.zTop, 1.7e-3, 0.8e-3, 0.9));
  Rng rng(26);
  for (double& p : f.model.pressure()) p = 1e6 * rng.normal();
  f.model.solve(WallsState{g.zBottom, g.zTop, 0.0, 0.0}, 1e-7);  // also computes grad P
  GrainForcesOut a = f.grains.forces();
  f.model.addGrainForces(f.grains.view(), a);
  const std::vector<double> fx = f.grains.fx, fz = f.grains.fz;
  GrainForcesOut b = f.grains.forces();
  f.model.addGrainForcesAtDeposit(f.grains.view(), b);
  for (std::size_t p = 0; p < fx.size(); ++p) {
    EXPECT_EQ(f.grains.fx[p], fx[p]);
    EXPECT_EQ(f.grains.fz[p], fz[p]);
  }
  EXPECT_GT(std::abs(fx[0]) + std::abs(fz[0]), 0.0);
}

TEST(FluidForce, WorkOfFluidForcesEqualsPressureTimesDivergence) {
  // sum_i F_i . v_i + (wall forces) . (wall velocities) = sum_c P_c (div u_s)_c A_c: the force
  // is the adjoint of the source term, so the coupling exchanges energy consistently.
  const FluidGrid g = testGrid();
  test::TestGrains grains = test::jitteredPacking(23, g.lx, g.zBottom, g.zTop, 1.7e-3, 0.8e-3, 0.9);
  Rng rng(24);
  for (std::size_t p = 0; p < grains.x.size(); ++p) {
    grains.vx[p] = rng.normal();
    grains.vz[p] = rng.normal();
  }
  const WallsState walls{g.zBottom, g.zTop, 0.3, -0.7};
  SolidFields solid;
  depositSolid(g, grains.view(), solid);
  std::vector<double> p(g.cells()), div, gx, gz;
  for (double& v : p) v = 1e6 * rng.normal();
  computeSolidDivergence(g, solid, walls, div);
  computePressureGradient(g, p, gx, gz);
  GrainForcesOut out = grains.forces();
  addFluidForces(g, gx, gz, solid.solidFraction, grains.view(), out);
  double power =
      topWallFluidForce(g, p) * walls.vzTop + bottomWallFluidForce(g, p) * walls.vzBottom;
  double magnitude = std::abs(power);
  for (std::size_t i = 0; i < grains.x.size(); ++i) {
    power += grains.fx[i] * grains.vx[i] + grains.fz[i] * grains.vz[i];
    magnitude += std::abs(grains.fx[i] * grains.vx[i]) + std::abs(grains.fz[i] * grains.vz[i]);
  }
  double pdiv = 0.0;
  for (std::size_t c = 0; c < g.cells(); ++c) pdiv += p[c] * div[c] * g.cellArea();
  EXPECT_NEAR(power, pdiv, kSumRel * magnitude);
  EXPECT_GT(std::abs(pdiv), 1e-3 * magnitude);  // not trivially zero
}

TEST(FluidForce, LinearPressureGivesForceMinusGradPOverSolidFraction) {
  // P = P0 + G (z - zb): in interior rows the central gradient is exact and a grain at each cell
  // centre feels -V G / rho = -G A_cell. Boundary rows use the cell itself as ghost (adjoint
  // gradient), so they see G / 2; the other half acts on the wall plates.
  const FluidGrid g = testGrid();
  const double gradient = -4e7, p0 = 1e6;
  FluidOptions o;
  ForceFixture f(o, test::cellCentredGrains(g, 0.75));
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      f.model.pressure()[g.index(k, i)] = p0 + gradient * (g.zCentre(k) - g.zBottom);
  std::vector<double> gx, gz;
  computePressureGradient(g, f.model.pressure(), gx, gz);
  GrainForcesOut out = f.grains.forces();
  addFluidForces(g, gx, gz, f.model.solid().solidFraction, f.grains.view(), out);
  const double tol = 1e-9 * std::abs(gradient) * g.cellArea();
  for (int k = 0; k < g.nz; ++k) {
    const double expected = (k == 0 || k == g.nz - 1) ? 0.5 * gradient : gradient;
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = g.index(k, i);
      EXPECT_NEAR(gz[c], expected, 1e-9 * std::abs(gradient));
      EXPECT_NEAR(gx[c], 0.0, 1e-9 * std::abs(gradient));
      EXPECT_NEAR(f.grains.fz[c], -expected * g.cellArea(), tol);  // grain c sits in cell c
      EXPECT_NEAR(f.grains.fx[c], 0.0, tol);
    }
  }
}

TEST(FluidForce, TopWallFeelsTheTopRowPressure) {
  const FluidGrid g = testGrid();
  for (const FluidBoundary b : {FluidBoundary::kUndrained, FluidBoundary::kDrained}) {
    FluidOptions o;
    o.top = b;
    ForceFixture f(o, test::cellCentredGrains(g, 0.8));
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) f.model.pressure()[g.index(k, i)] = (k + 1) * 1e6 + i * 1e3;
    double top = 0.0;
    for (int i = 0; i < g.nx; ++i) top += (g.nz * 1e6 + i * 1e3) * g.dx();
    EXPECT_TRUE(relClose(f.model.topWallForce(), top, kExactRel));
  }
}

}  // namespace
}  // namespace liqcrit::sim::fluid
