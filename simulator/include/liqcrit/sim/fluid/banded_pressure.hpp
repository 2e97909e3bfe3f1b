// A banded Cholesky solve of the implicit pressure step (D + L) P = b of pressure_step.hpp, for
// small grids (the paper's layer: 12 x 35 = 420 cells), where Eigen's sparse machinery costs
// more than the arithmetic.
//
//   A = D + L = G G^T,  G lower triangular with half-bandwidth w under an ordering of the cells
//   cost: factorisation n w^2 / 2, solve 2 n w multiply-adds (n cells)
//
// The 5-point stencil periodic in x has, in the row-major [z][x] order, half-bandwidth nx (the
// periodic neighbour at distance nx - 1 lies inside it). Ordering by x columns instead, with the
// columns interleaved from both ends (x = 0, nx-1, 1, nx-2, ...), puts every x neighbour
// (the periodic one included) at most two columns away: half-bandwidth 2 nz. The solver takes
// the ordering with the smaller band (2 nz = 24 against nx = 35 on the paper's grid); there is
// no fill outside the band, so the factor is exact (Golub & Van Loan, Matrix Computations,
// section 4.3). Same matrix entries as PressureSystem::assemble; the reference solver is
// Eigen's SimplicialLDLT (pressure_solvers.cpp), compared in tests/sim/test_fluid_banded.cpp.
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/darcy_flux.hpp"
#include "liqcrit/sim/fluid/fluid_grid.hpp"

namespace liqcrit::sim::fluid {

class BandedPressureSolver {
 public:
  // Factorises A with diagonal storage term `storageDiagonal` (beta Phi A / dt per cell, m^2/(Pa
  // s)), the face transmissibilities and the wall conductances of `t` (zero where undrained).
  // With `fixed` (one flag per cell, [z][x]), the fixed cells' rows and columns are those of
  // the identity and a free cell keeps the conductance to a fixed neighbour on its diagonal:
  // the matrix of the free cells with Dirichlet values at the fixed ones (cavitation.hpp).
  void factorise(const FluidGrid& grid, const std::vector<double>& storageDiagonal,
                 const FaceTransmissibilities& t, const std::vector<char>* fixed = nullptr);
  // x = A^{-1} b, both in the grid's [z][x] order (x may alias b).
  void solve(const double* b, double* x);

  int halfBandwidth() const { return band_; }
  int factorisations() const { return factorisations_; }
  // True when the cells are ordered by interleaved x columns (false: row-major [z][x]).
  bool columnOrdered() const { return columnOrdered_; }

 private:
  void chooseOrdering(const FluidGrid& grid);

  int nx_ = 0, nz_ = 0, n_ = 0, band_ = 0;
  bool columnOrdered_ = false;
  int factorisations_ = 0;
  std::vector<int> position_;  // band row of each cell
  std::vector<double> g_;      // row r holds G(r, r - band .. r) at r * (band + 1)
  std::vector<double> inverseDiagonal_;
  std::vector<double> y_;
};

}  // namespace liqcrit::sim::fluid
