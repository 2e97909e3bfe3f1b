// Cavitation: a floor on the pore pressure, P >= P_cav = p_cav - p_amb (fluid.cavitation = on),
// with the vapour volume it opens kept, so that the fluid's volume balance still closes.
//
// P is a gauge pressure about the ambient pressure p_amb (fluid.ambient_pressure, Pa absolute):
// the saturation state and the drained walls are at P = 0. Water cannot be stretched below its
// vapour pressure p_cav (fluid.cavitation_pressure, Pa absolute; 2339 Pa at 20 C): where the
// grains open more pore space than the liquid can fill by expanding and flowing in, vapour
// fills the rest at P = P_cav. Per cell c of area A_c, with phi_v the vapour share of the cell,
// the liquid's volume balance (pressure_step.hpp) becomes
//
//   beta Phi_c dP_c/dt = div((k/eta) grad P)_c - s_c + dphi_v,c/dt
//
// and backward Euler with the vapour area v_c = A_c phi_v,c (m^2 per metre) gives, for the
// matrix A = D + L and right-hand side b of the pressure step,
//
//   A P^{n+1} - b + v^n / dt = w,   w >= 0,   P^{n+1} >= P_cav,   w_c (P_c^{n+1} - P_cav) = 0,
//   v^{n+1} = dt w                                                  (units: rows in m^2/s)
//
// a linear complementarity problem (an obstacle problem): w is the rate at which vapour opens
// in the cells held at the floor; vapour already there (v^n) must be filled by inflow or
// compaction before P rises above the floor again (the term v^n / dt), so the volume balance
// closes with the vapour included. A is a symmetric M-matrix (positive diagonal, non-positive
// off-diagonal, diagonally dominant), so the problem has one solution (Cottle, Pang & Stone,
// The Linear Complementarity Problem, 1992, section 3.11), found here by
//   - projected Jacobi on the grid model's Jacobi path: the sweep of jacobi_pressure.hpp with
//     P_c = max(P_c, P_cav); the projection is 1-Lipschitz, so the contraction ratio r and the
//     error bound r / (1 - r) |P^{m+1} - P^m| hold unchanged;
//   - on every other path, the primal-dual active set method (Hintermueller, Ito & Kunisch,
//     SIAM J. Optim. 13, 2003; finite and monotone for M-matrices): hold the active cells at
//     P_cav (Dirichlet), solve the rest exactly with a banded Cholesky of the reduced matrix
//     (banded_pressure.hpp), release active cells with w < 0, add free cells below the floor,
//     until the set settles;
//   - the reference: projected Gauss-Seidel (Cryer, SIAM J. Control 9, 1971), compared with
//     both in tests/sim/test_fluid_cavitation.cpp.
// The lumped model is the one-cell case: with the deficit S = v / (beta Phi A) (Pa),
// Q = P - S follows the unconstrained law and P = max(Q, P_cav), S = P - Q.
//
// What it does not model: vapour or gas as a phase with its own pressure, volume or motion
// (the vapour stays in the cell that opened it and is not carried with the grains), dissolved
// air coming out of solution (which starts well above p_cav), the delay of bubble nucleation
// and the metastable tension water can hold (a negative fluid.cavitation_pressure stands for a
// tensile strength), changes of beta Phi or k with the vapour share, and any effect of the
// vapour on the grains beyond the pressure it holds. Off (the default), nothing here runs.
#pragma once

#include <cstddef>
#include <vector>

#include "liqcrit/sim/fluid/banded_pressure.hpp"
#include "liqcrit/sim/fluid/darcy_flux.hpp"
#include "liqcrit/sim/fluid/fluid_grid.hpp"

namespace liqcrit::sim::fluid {

// The pressure step's matrix A = D + L + wall conductances, matrix-free: storageDiagonal is
// beta Phi A_c / dt per cell (m^2/(Pa s)), the faces and wall conductances those of `t`
// (zero where undrained). Same entries as PressureSystem::assemble.
struct PressureOperator {
  const FluidGrid* grid = nullptr;
  const std::vector<double>* storageDiagonal = nullptr;
  const FaceTransmissibilities* faces = nullptr;

  // out = A x (m^2/s), both [z][x].
  void apply(const double* x, double* out) const;
  // A_cc.
  double diagonal(std::size_t c) const;
};

// The share of the cells at or below `floor` (Pa): cavitation_fraction of the run file.
double shareAtOrBelow(const std::vector<double>& pressure, double floor);

// The reference: projected Gauss-Seidel sweeps x_c = max(floor, (b_c + sum_j T_cj x_j) / A_cc)
// in cell order until no cell moves by more than relTolerance max |x| (or maxSweeps). x holds
// the start on entry. Returns the number of sweeps; `converged` says whether it got there.
int projectedGaussSeidel(const PressureOperator& a, const double* b, double floor, double* x,
                         double relTolerance, int maxSweeps, bool* converged = nullptr);

// The primal-dual active-set solve of the obstacle problem A x = b + w, x >= floor, w >= 0,
// w (x - floor) = 0, each iteration exact by a banded Cholesky of A with the active cells held
// at the floor.
class CavitationSolver {
 public:
  static constexpr int kMaxIterations = 100;

  // x holds the start on entry (the cells below the floor start active) and the solution on
  // return: exactly the floor in the active cells, >= it elsewhere. Returns the iterations.
  int solve(const PressureOperator& a, const double* b, double floor, double* x);
  // Whether the last solve's active set settled within kMaxIterations.
  bool lastConverged() const { return lastConverged_; }
  int lastIterations() const { return lastIterations_; }
  std::size_t lastActive() const { return lastActive_; }
  int factorisations() const { return banded_.factorisations(); }

 private:
  BandedPressureSolver banded_;
  std::vector<char> active_, next_;
  std::vector<double> rhs_, ax_;
  bool lastConverged_ = true;
  int lastIterations_ = 0;
  std::size_t lastActive_ = 0;
};

// The vapour area opened by the last step (m^2 per metre per cell): v_c = dt max(0, (A x -
// bEffective)_c) where x_c <= floor, 0 elsewhere; bEffective = b - v^n / dt.
void updateVapour(const PressureOperator& a, const double* bEffective, const double* x,
                  double floor, double dt, std::vector<double>& vapour);

}  // namespace liqcrit::sim::fluid
