// Jacobi sweeps P^{m+1} = D_A^{-1} (b + T P^m) for the diagonally dominant pressure step, with
// the a posteriori bound |error| <= r / (1 - r) |P^{m+1} - P^m| (jacobi_pressure.hpp). Units:
// A in m^2/(Pa s), b in m^2/s, P in Pa.
#include "liqcrit/sim/fluid/jacobi_pressure.hpp"

#include <algorithm>
#include <cmath>

namespace liqcrit::sim::fluid {

double JacobiPressureSolver::setup(const FluidGrid& grid,
                                   const std::vector<double>& storageDiagonal,
                                   const FaceTransmissibilities& t) {
  nx_ = grid.nx;
  nz_ = grid.nz;
  const std::size_t n = grid.cells();
  inverseDiagonal_.resize(n);
  east_.resize(n);
  west_.resize(n);
  north_.resize(n);
  south_.resize(n);
  next_.resize(n);
  double ratio = 0.0;
  for (int k = 0; k < nz_; ++k) {
    for (int i = 0; i < nx_; ++i) {
      const std::size_t c = grid.index(k, i);
      const auto ui = static_cast<std::size_t>(i);
      // nx == 1: the east face is the cell itself and carries no flux (t.east = 0).
      east_[c] = nx_ > 1 ? t.east[c] : 0.0;
      west_[c] = nx_ > 1 ? t.east[grid.index(k, (i + nx_ - 1) % nx_)] : 0.0;
      north_[c] = k + 1 < nz_ ? t.north[c] : 0.0;
      south_[c] = k > 0 ? t.north[grid.index(k - 1, i)] : 0.0;
      const double offDiagonal = east_[c] + west_[c] + north_[c] + south_[c];
      double diagonal = storageDiagonal[c] + offDiagonal;
      if (k == 0) diagonal += t.bottomWall[ui];
      if (k == nz_ - 1) diagonal += t.topWall[ui];
      inverseDiagonal_[c] = 1.0 / diagonal;
      ratio = std::max(ratio, offDiagonal / diagonal);
    }
  }
  ratio_ = ratio;
  ++setups_;
  return ratio;
}

int JacobiPressureSolver::solve(const double* b, double* x, double relTolerance, int maxSweeps) {
  const auto nx = static_cast<std::size_t>(nx_);
  const double bound = ratio_ / (1.0 - ratio_);
  double* next = next_.data();
  int sweep = 0;
  while (sweep < maxSweeps) {
    ++sweep;
    double change = 0.0, size = 0.0;
    for (int k = 0; k < nz_; ++k) {
      const std::size_t row = static_cast<std::size_t>(k) * nx;
      const double* up = k + 1 < nz_ ? x + row + nx : x + row;  // weight 0 at the top row
      const double* down = k > 0 ? x + row - nx : x + row;      // weight 0 at the bottom row
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t c = row + i;
        const std::size_t e = i + 1 < nx ? c + 1 : row;
        const std::size_t w = i > 0 ? c - 1 : row + nx - 1;
        const double value =
            (b[c] + east_[c] * x[e] + west_[c] * x[w] + north_[c] * up[i] + south_[c] * down[i]) *
            inverseDiagonal_[c];
        change = std::max(change, std::abs(value - x[c]));
        size = std::max(size, std::abs(value));
        next[c] = value;
      }
    }
    std::copy(next, next + nx * static_cast<std::size_t>(nz_), x);
    if (bound * change <= relTolerance * size) break;
  }
  lastSweeps_ = sweep;
  return sweep;
}

}  // namespace liqcrit::sim::fluid
