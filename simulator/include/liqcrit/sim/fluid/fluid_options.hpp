// Description of the pore fluid of a scene: plain structs with documented defaults (the paper's
// water), checked once by validate() which reports every problem in one InputError.
#pragma once

#include <string>
#include <vector>

#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim::fluid {

// The enums are the scene's (scene_def.hpp): FluidModel, FluidBoundary, FluidStorage (which
// porosity enters beta*Phi, storage_porosity.hpp) and FluidSolver (the implicit step's linear
// solver: kDirect = reference SimplicialLDLT, full factorisation every step; kDirectReuse = the
// same with the symbolic analysis once and the numeric refactorisation skipped while the matrix
// is unchanged; kCg = incomplete-Cholesky PCG warm-started from the previous pressure; kFftPcg =
// PCG preconditioned by the x-averaged operator solved exactly with FFTs along the periodic x
// axis (FFTW); kAuto = below 1024 cells the grid model's banded fast path, the kDirectReuse
// solve without Eigen's sparse overhead (banded_pressure.hpp), or Jacobi sweeps while the
// matrix is diagonally dominant enough (jacobi_pressure.hpp); kFftPcg from 1024 cells on,
// pressure_solvers.cpp resolveSolver).
enum class PermeabilityModel { kCarmanKozeny, kImposed };

struct PermeabilityOptions {
  PermeabilityModel model = PermeabilityModel::kCarmanKozeny;
  double imposed = 1e-14;         // m^2, used when model == Imposed (paper's drained run)
  double grainDiameter = 1e-3;    // m, mean grain diameter d in k = d^2 Phi^3 / (C (1-Phi)^2)
  double kozenyConstant = 180.0;  // C, dimensionless (Carman 1937 for spheres)
  double minimum = 1e-20;         // m^2, clamp: no cell less permeable (keeps the matrix regular)
  double maximum = 1e-8;          // m^2, clamp: near-empty cells do not short-circuit the grid
};

struct FluidOptions {
  FluidModel model = FluidModel::kAuto;
  FluidBoundary bottom = FluidBoundary::kUndrained;
  FluidBoundary top = FluidBoundary::kUndrained;
  double bottomPressure = 0.0;       // Pa, wall value when bottom is drained
  double topPressure = 0.0;          // Pa, wall value when top is drained
  double compressibility = 4.5e-10;  // beta, 1/Pa (water)
  double viscosity = 1e-3;           // eta, Pa s (water)
  FluidStorage storage = FluidStorage::k3D;
  PermeabilityOptions permeability;
  double cellSize = 2e-3;    // m, target pressure cell (about two grain diameters)
  double porosityMin = 0.1;  // clamp of the 2D porosity used in k and beta*Phi (sphere: 0.1)
  double porosityMax = 0.9;  // upper clamp (sphere: 0.9)
  FluidSolver solver = FluidSolver::kAuto;
  // The matrix coefficients (k, beta Phi, cell height, dt) are refreshed, and the matrix
  // refactorised, only when one of them has changed by more than this relative amount since the
  // last refresh (0: every step). Between refreshes only the right-hand side (source, P^n)
  // changes, so the direct solver reuses its factorisation.
  double coefficientTolerance = 1e-3;
  // The fluid is advanced every `substeps` DEM steps with dt_f = substeps * dt and the grains'
  // mean velocity over the interval (stage_update.cpp); 0 or 1 = every step. N > 1 holds the
  // fluid force for N steps, which is anti-damped on stiff couplings and checked before use.
  int substeps = 0;
  double cgRelTolerance = 1e-12;  // relative residual of the iterative solvers
  int cgMaxIterations = 2000;
  // Auto model choice: lumped when both walls are undrained and the slowest pressure mode
  // relaxes within this many time steps (ratio tau_1 / dt, see pore_pressure_model.hpp).
  double lumpedRatioMax = 1.0;
  // The pressure scale and the cavitation limit (cavitation.hpp): P is a gauge pressure about
  // ambientPressure (Pa, absolute); with `cavitation` every cell keeps P >= cavitationFloor().
  double ambientPressure = 101325.0;   // Pa, absolute: one standard atmosphere
  bool cavitation = false;             // off: no floor (existing results unchanged)
  double cavitationPressure = 2339.0;  // Pa, absolute: vapour pressure of water at 20 C
  // The floor as a gauge pressure, Pa (negative).
  double cavitationFloor() const { return cavitationPressure - ambientPressure; }

  // Every problem, each naming the scene key it comes from ("fluid.grid_spacing = 0: ...";
  // options a scene cannot set are named "fluid option <name>"). Empty: valid.
  std::vector<std::string> problems() const;
  // Throws liqcrit::InputError listing problems(), all at once.
  void validate() const;
};

std::string toString(FluidModel m);
std::string toString(FluidBoundary b);

}  // namespace liqcrit::sim::fluid
