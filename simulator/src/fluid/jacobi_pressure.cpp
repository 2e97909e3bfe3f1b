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

namespace {

// One Jacobi sweep from `x` into `out`; returns max |out - x| and max |out| through the
// references. The periodic end columns are done apart, so the interior of each row is a plain
// contiguous loop.
struct SweepRow {
  const double *b, *x, *up, *down, *east, *west, *north, *south, *inverse;
};

inline double cellValue(const SweepRow& r, std::size_t c, std::size_t e, std::size_t w) {
  return (r.b[c] + r.east[c] * r.x[e] + r.west[c] * r.x[w] + r.north[c] * r.up[c] +
          r.south[c] * r.down[c]) *
         r.inverse[c];
}

}  // namespace

int JacobiPressureSolver::solve(const double* b, double* x, double relTolerance, int maxSweeps,
                                const double* floor) {
  const auto nx = static_cast<std::size_t>(nx_);
  const std::size_t n = nx * static_cast<std::size_t>(nz_);
  const double bound = ratio_ / (1.0 - ratio_);
  double* from = x;
  double* to = next_.data();
  int sweep = 0;
  bool converged = false;
  while (sweep < maxSweeps) {
    ++sweep;
    double change = 0.0, size = 0.0;
    for (int k = 0; k < nz_; ++k) {
      const std::size_t row = static_cast<std::size_t>(k) * nx;
      // Rows are offset so that up[c] and down[c] are the neighbours of cell c (weight 0 at the
      // walls, where they point at the row itself).
      const double* up = k + 1 < nz_ ? from + nx : from;
      const double* down = k > 0 ? from - nx : from;
      const SweepRow r{b,
                       from,
                       up,
                       down,
                       east_.data(),
                       west_.data(),
                       north_.data(),
                       south_.data(),
                       inverseDiagonal_.data()};
      const auto put = [&](std::size_t c, double value) {
        if (floor) value = std::max(value, *floor);
        change = std::max(change, std::abs(value - from[c]));
        size = std::max(size, std::abs(value));
        to[c] = value;
      };
      if (nx == 1) {
        put(row, cellValue(r, row, row, row));
        continue;
      }
      put(row, cellValue(r, row, row + 1, row + nx - 1));
      for (std::size_t c = row + 1; c + 1 < row + nx; ++c) put(c, cellValue(r, c, c + 1, c - 1));
      put(row + nx - 1, cellValue(r, row + nx - 1, row, row + nx - 2));
    }
    std::swap(from, to);
    if (bound * change <= relTolerance * size) {
      converged = true;
      break;
    }
  }
  lastConverged_ = converged;
  if (from != x) std::copy(from, from + n, x);
  lastSweeps_ = sweep;
  return sweep;
}

}  // namespace liqcrit::sim::fluid
