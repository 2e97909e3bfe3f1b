// The grid pore-pressure model: P on the FluidGrid, advanced by the implicit step of
// pressure_step.hpp from the fields deposited from the grains.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "liqcrit/sim/fluid/banded_pressure.hpp"
#include "liqcrit/sim/fluid/cavitation.hpp"
#include "liqcrit/sim/fluid/darcy_flux.hpp"
#include "liqcrit/sim/fluid/fluid_force.hpp"
#include "liqcrit/sim/fluid/jacobi_pressure.hpp"
#include "liqcrit/sim/fluid/pore_pressure_model.hpp"
#include "liqcrit/sim/fluid/pressure_step.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"

namespace liqcrit::sim::fluid {

class GridPressureModel final : public PorePressureModel {
 public:
  // options must be valid (validate()); the grid fixes nx, nz and lx for the run.
  GridPressureModel(const FluidOptions& options, const FluidGrid& grid);

  FluidModel kind() const override { return FluidModel::kGrid; }
  void advance(const GrainsView& grains, const WallsState& walls, double dt) override;
  void addGrainForces(const GrainsView& grains, GrainForcesOut out) const override;
  // The same for the grains of the last deposit, unmoved since: reuses their kernel stencils.
  void addGrainForcesAtDeposit(const GrainsView& grains, GrainForcesOut out) const;
  // The same for the grains [first, last) of the last deposit, written to out[p - first] (the
  // World stage sends the free grains straight to their force arrays).
  void addGrainForcesAtDeposit(const GrainsView& grains, std::size_t first, std::size_t last,
                               GrainForcesOut out) const override;
  double topWallForce() const override;
  double meanPressure() const override;
  double maxPressure() const override;
  double minPressure() const override;
  const FluidGrid& grid() const override { return grid_; }
  void pressureMap(std::vector<double>& out) const override { out = pressure_; }
  void porosityMap(const GrainsView& grains, std::vector<double>& out) const override;

  // Deposits grains on the grid at the given walls (advance() does this itself).
  void deposit(const GrainsView& grains, const WallsState& walls);
  // Advances P by dt with the fields of the last deposit.
  void solve(const WallsState& walls, double dt);

  // State, for tests and diagnostics.
  std::vector<double>& pressure() { return pressure_; }  // Pa, [z][x]; settable initial state
  const std::vector<double>& pressure() const { return pressure_; }
  const SolidFields& solid() const { return solid_; }
  const std::vector<double>& permeability() const { return k_; }
  const std::vector<double>& storage() const { return storage_; }  // beta Phi per cell
  const std::vector<double>& divergence() const { return divergence_; }
  const std::vector<double>& gradX() const { return gx_; }
  const std::vector<double>& gradZ() const { return gz_; }
  // The Eigen system and solver of the explicit fluid.solver kinds (not assembled on the banded
  // path).
  const PressureSystem& system() const { return system_; }
  const PressureLinearSolver& solver() const { return solver_; }
  // fluid.solver = auto on a grid below 1024 cells: the matrix is assembled straight from the
  // coefficients at each refresh and solved by Jacobi sweeps where the storage term dominates
  // (jacobi_pressure.hpp), else by the banded Cholesky of banded_pressure.hpp, refactorised only
  // at a coefficient refresh.
  bool bandedPath() const { return banded_; }
  bool iterating() const { return iterate_; }  // Jacobi for the current matrix
  const BandedPressureSolver& bandedSolver() const { return bandedSolver_; }
  const JacobiPressureSolver& jacobiSolver() const { return jacobiSolver_; }
  int coefficientRefreshes() const { return refreshes_; }
  // Pressure solves that stopped short of their tolerance (an iterative solver at its iteration
  // limit). Past kMaxNonConvergedSolves the run stops (std::runtime_error, naming the time).
  int nonConvergedSolves() const override { return nonConverged_; }
  void save(CheckpointWriter& out) const override;
  void load(CheckpointReader& in) override;
  static constexpr int kMaxNonConvergedSolves = 100;
  WallPressures wallPressures() const;
  // Volume balance of the last step (m^2/s per metre): sum_c beta Phi_c A_c dP_c/dt + s_c A_c
  // minus the wall inflow; zero up to solver tolerance (mass conservation diagnostic).
  double lastBalanceResidual() const { return balanceResidual_; }
  double lastBalanceScale() const { return balanceScale_; }
  // fluid.cavitation = on (cavitation.hpp): the vapour area per cell (m^2 per metre, [z][x];
  // empty before the first step) and the active-set solver of the non-Jacobi paths.
  const std::vector<double>& vapour() const { return vapour_; }
  double vapourArea() const override;
  const CavitationSolver& cavitationSolver() const { return cavitationSolver_; }

 private:
  void noteConvergence(bool converged);
  void updateGradient();

  FluidOptions options_;
  FluidGrid grid_;
  SolidFields solid_;
  StencilArrays stencils_;  // of the last deposit, per grain
  std::vector<double> k_, storage_, divergence_, pressure_, gx_, gz_;
  std::vector<double> scaledGradient_;  // grad P / rho on the padded grid (fluid_force.hpp)
  FaceTransmissibilities faces_;
  // Coefficients of the current matrix (coefficientTolerance) and the fresh values.
  std::vector<double> kFresh_, storageFresh_;
  FluidGrid matrixGrid_;
  double matrixDt_ = 0.0;
  bool matrixValid_ = false;
  int refreshes_ = 0;
  int nonConverged_ = 0;
  PressureSystem system_;
  PressureLinearSolver solver_;
  bool banded_ = false, iterate_ = false;
  BandedPressureSolver bandedSolver_;
  JacobiPressureSolver jacobiSolver_;
  std::vector<double> diagonal_, rhs_;  // banded path: beta Phi A / dt per cell, right-hand side
  std::vector<double> previous_;        // P^{n-1}, for the Jacobi warm start
  Eigen::VectorXd x_;
  std::vector<double> vapour_, sourceEffective_;
  CavitationSolver cavitationSolver_;
  double balanceResidual_ = 0.0, balanceScale_ = 0.0;
};

}  // namespace liqcrit::sim::fluid
