// One implicit (backward Euler) step of the pore-pressure equation as an SPD linear system.
//
//   beta Phi dP/dt = div((k/eta) grad P) - div(u_s)            (Goren et al. 2010, eq. 1 of
//                                                                docs/physics.md section 1.1)
//
// Multiplying by beta Phi (not dividing by it) and by the cell area A_c gives, per cell c,
//
//   (beta Phi_c A_c / dt) (P_c^{n+1} - P_c^n) + sum_faces T_f (P_c^{n+1} - P_j^{n+1})
//       + T_wall (P_c^{n+1} - P_wall) = -s_c A_c
//
// i.e. (D + L) P^{n+1} = D P^n - s A + T_wall P_wall with D = diag(beta Phi A / dt) > 0 and L a
// weighted graph Laplacian with harmonic face transmissibilities (darcy_flux.hpp): symmetric
// positive definite, for every k, beta and dt. Backward Euler damps every mode
// (amplification 1/(1 + dt lambda) -> 0 as dt lambda -> inf: L-stable), which the stiff
// undrained case needs: Crank-Nicolson would leave an undamped grid-scale sawtooth
// (docs/physics.md section 5.3). Units: rows in m^2/s (volume rate per metre of thickness).
//
// The advective term beta Phi u_s . grad P of the solid-following derivative is not included:
// the grid moves with the walls (affine in z), and the term is small against div(u_s) in the
// runs liqcrit targets (documented in docs/fluid.md).
#pragma once

#include <Eigen/Sparse>
#include <memory>
#include <vector>

#include "liqcrit/sim/fluid/darcy_flux.hpp"
#include "liqcrit/sim/fluid/fluid_force.hpp"
#include "liqcrit/sim/fluid/fluid_grid.hpp"
#include "liqcrit/sim/fluid/fluid_options.hpp"

namespace liqcrit::sim::fluid {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Assembles (D + L) and the right-hand side. The sparsity pattern is built once per grid size;
// later calls only rewrite the values (positions precomputed).
class PressureSystem {
 public:
  // storage[c] = beta Phi_c (1/Pa); source[c] = s_c (1/s); pOld = P^n (Pa).
  void assemble(const FluidGrid& grid, const std::vector<double>& storage,
                const FaceTransmissibilities& t, const std::vector<double>& source,
                const WallPressures& walls, double dt, const std::vector<double>& pOld);

  const SparseMatrix& matrix() const { return a_; }
  const Eigen::VectorXd& rhs() const { return b_; }
  // True when the last assemble() changed a matrix value (refactorisation needed).
  bool matrixChanged() const { return changed_; }
  // Pattern identity: increments when the pattern was rebuilt.
  int patternVersion() const { return patternVersion_; }

  // Per-cell pieces used by the FFT preconditioner: diagonal storage D, and T on faces.
  const std::vector<double>& storageDiagonal() const { return d_; }
  const FaceTransmissibilities& faces() const { return t_; }
  const FluidGrid& grid() const { return grid_; }

 private:
  void buildPattern(const FluidGrid& grid);

  FluidGrid grid_;
  SparseMatrix a_;
  Eigen::VectorXd b_;
  std::vector<int> diagPos_, eastPos_, eastPosT_, northPos_, northPosT_;
  std::vector<double> d_;
  FaceTransmissibilities t_;
  std::vector<double> previousValues_;
  bool changed_ = true;
  int patternVersion_ = 0;
};

// Solves PressureSystem for P^{n+1}. x holds the warm start on entry (the previous pressure)
// and the solution on return.
class PressureLinearSolver {
 public:
  PressureLinearSolver(FluidSolver kind, double relTolerance, int maxIterations);
  ~PressureLinearSolver();
  PressureLinearSolver(const PressureLinearSolver&) = delete;
  PressureLinearSolver& operator=(const PressureLinearSolver&) = delete;

  void solve(const PressureSystem& system, Eigen::VectorXd& x);

  FluidSolver kind() const { return kind_; }
  int lastIterations() const { return lastIterations_; }
  // Whether the last solve reached its tolerance (direct solvers: factorised and solved).
  bool lastConverged() const { return lastConverged_; }
  int factorisations() const { return factorisations_; }

 private:
  struct Impl;
  FluidSolver kind_;
  double tol_;
  int maxIt_;
  int lastIterations_ = 0;
  bool lastConverged_ = true;
  int factorisations_ = 0;
  std::unique_ptr<Impl> impl_;
};

// The solver Auto resolves to on a grid of `cells` cells.
FluidSolver resolveSolver(FluidSolver requested, std::size_t cells);

}  // namespace liqcrit::sim::fluid
