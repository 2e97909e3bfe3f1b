// Jacobi iteration for the implicit pressure step (D + L) P = b of pressure_step.hpp when the
// storage term dominates the matrix, as in the paper's drained layer (k = 1e-14 m^2: the grid
// Fourier number per DEM step is about 0.004, so D is about 70 x the off-diagonal row sum).
//
//   P^{m+1}_c = (b_c + sum_j T_cj P^m_j) / A_cc                     (matrix-free, 5-point stencil)
//   r = max_c sum_j T_cj / A_cc < 1                                 (contraction in the max norm)
//   |P^{m+1} - P|_inf <= r / (1 - r) |P^{m+1} - P^m|_inf            (a posteriori error bound)
//
// It stops when the bound falls below `relTolerance` |P^{m+1}|_inf, so no factorisation is ever
// needed; the warm start P^n is within dt |dP/dt| of the answer. Used only when r is at most
// kJacobiMaxRatio (about 20 iterations at worst for 1e-13). Reference: Saad, Iterative Methods
// for Sparse Linear Systems, section 4.1 (Jacobi), and the strictly diagonally dominant case;
// compared with Eigen's SimplicialLDLT in tests/sim/test_fluid_banded.cpp.
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/darcy_flux.hpp"
#include "liqcrit/sim/fluid/fluid_grid.hpp"

namespace liqcrit::sim::fluid {

// Largest contraction ratio r for which the grid model iterates instead of factorising.
inline constexpr double kJacobiMaxRatio = 0.25;

class JacobiPressureSolver {
 public:
  // Stores A = D + L (D = storageDiagonal, beta Phi A / dt per cell) and returns r.
  double setup(const FluidGrid& grid, const std::vector<double>& storageDiagonal,
               const FaceTransmissibilities& t);
  // x holds the warm start on entry and the solution on return (b and x in [z][x] order).
  // Returns the number of sweeps.
  // With `floor`, each sweep projects P_c = max(P_c, *floor): projected Jacobi for the
  // cavitation limit (cavitation.hpp); the same contraction ratio and error bound hold.
  int solve(const double* b, double* x, double relTolerance, int maxSweeps = 200,
            const double* floor = nullptr);
  // The same sweeps cell by cell, without the padded rows and vectors: the reference the tests
  // hold solve() to, bit for bit (it is what solve() was before its rows were vectorised).
  int solveReference(const double* b, double* x, double relTolerance, int maxSweeps = 200,
                     const double* floor = nullptr);

  double ratio() const { return ratio_; }
  int setups() const { return setups_; }
  int lastSweeps() const { return lastSweeps_; }
  // Whether the last solve met its error bound (false: it stopped at maxSweeps).
  bool lastConverged() const { return lastConverged_; }

 private:
  int nx_ = 0, nz_ = 0;
  double ratio_ = 0.0;
  int setups_ = 0, lastSweeps_ = 0;
  bool lastConverged_ = true;
  // Per cell: 1 / A_cc and the transmissibilities to the east, west, north and south neighbour
  // (zero where there is none).
  std::vector<double> inverseDiagonal_, east_, west_, north_, south_;
  // The padded rows of the fast sweep (solve()): width nx + 2, one ghost column at each end.
  std::vector<double> paddedEast_, paddedWest_, paddedNorth_, paddedSouth_, paddedInverse_;
  std::vector<double> paddedB_, paddedX_, paddedNext_;
};

}  // namespace liqcrit::sim::fluid
