// Banded Cholesky factorisation A = G G^T of the backward-Euler pressure matrix
// A = diag(beta Phi A_c / dt) + L (harmonic-transmissibility Laplacian, m^2/(Pa s)), and the two
// triangular solves; ordering and cost in banded_pressure.hpp. Reference: Golub & Van Loan,
// Matrix Computations, section 4.3 (band Cholesky).
#include "liqcrit/sim/fluid/banded_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace liqcrit::sim::fluid {

namespace {

// Half-bandwidth of the 5-point periodic-x stencil under the ordering `position`.
int bandwidthOf(const FluidGrid& grid, const std::vector<int>& position) {
  int band = 0;
  for (int k = 0; k < grid.nz; ++k) {
    for (int i = 0; i < grid.nx; ++i) {
      const int c = position[grid.index(k, i)];
      if (grid.nx > 1)
        band = std::max(band, std::abs(c - position[grid.index(k, (i + 1) % grid.nx)]));
      if (k + 1 < grid.nz) band = std::max(band, std::abs(c - position[grid.index(k + 1, i)]));
    }
  }
  return band;
}

// sum_m a[m] b[m] with four partial sums: the band rows are 2 nz ~ 24 long, and one running sum
// would make every step wait for the previous addition.
inline double dot(const double* a, const double* b, int n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int m = 0;
  for (; m + 4 <= n; m += 4) {
    s0 += a[m] * b[m];
    s1 += a[m + 1] * b[m + 1];
    s2 += a[m + 2] * b[m + 2];
    s3 += a[m + 3] * b[m + 3];
  }
  for (; m < n; ++m) s0 += a[m] * b[m];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

void BandedPressureSolver::chooseOrdering(const FluidGrid& grid) {
  nx_ = grid.nx;
  nz_ = grid.nz;
  n_ = static_cast<int>(grid.cells());
  std::vector<int> rowMajor(grid.cells()), columns(grid.cells());
  // Column slot of x index i in the order 0, nx-1, 1, nx-2, ...
  for (int i = 0; i < nx_; ++i) {
    const int slot = i <= (nx_ - 1) / 2 ? 2 * i : 2 * (nx_ - 1 - i) + 1;
    for (int k = 0; k < nz_; ++k) {
      rowMajor[grid.index(k, i)] = static_cast<int>(grid.index(k, i));
      columns[grid.index(k, i)] = slot * nz_ + k;
    }
  }
  const int bandRows = bandwidthOf(grid, rowMajor), bandColumns = bandwidthOf(grid, columns);
  columnOrdered_ = bandColumns < bandRows;
  position_ = columnOrdered_ ? columns : rowMajor;
  band_ = std::min(bandRows, bandColumns);
  const auto w = static_cast<std::size_t>(band_ + 1);
  g_.assign(static_cast<std::size_t>(n_) * w, 0.0);
  inverseDiagonal_.assign(static_cast<std::size_t>(n_), 0.0);
  y_.assign(static_cast<std::size_t>(n_), 0.0);
}

void BandedPressureSolver::factorise(const FluidGrid& grid,
                                     const std::vector<double>& storageDiagonal,
                                     const FaceTransmissibilities& t,
                                     const std::vector<char>* fixed) {
  if (grid.nx != nx_ || grid.nz != nz_ || position_.empty()) chooseOrdering(grid);
  const int b = band_;
  const auto w = static_cast<std::size_t>(b + 1);
  std::fill(g_.begin(), g_.end(), 0.0);
  // Entry (r, j), j <= r, of row r.
  const auto at = [&](int r, int j) -> double& {
    return g_[static_cast<std::size_t>(r) * w + static_cast<std::size_t>(j - r + b)];
  };
  const auto face = [&](int c, int e, double tf) {
    at(c, c) += tf;
    at(e, e) += tf;
    at(std::max(c, e), std::min(c, e)) -= tf;
  };
  if (!fixed) {
    for (int k = 0; k < nz_; ++k) {
      for (int i = 0; i < nx_; ++i) {
        const std::size_t c = grid.index(k, i);
        const int pc = position_[c];
        at(pc, pc) += storageDiagonal[c];
        if (k == 0) at(pc, pc) += t.bottomWall[static_cast<std::size_t>(i)];
        if (k == nz_ - 1) at(pc, pc) += t.topWall[static_cast<std::size_t>(i)];
        if (nx_ > 1) face(pc, position_[grid.index(k, (i + 1) % nx_)], t.east[c]);
        if (k + 1 < nz_) face(pc, position_[grid.index(k + 1, i)], t.north[c]);
      }
    }
  } else {
    const std::vector<char>& f = *fixed;
    // A face between a free and a fixed cell: the free one keeps T on its diagonal (the fixed
    // value moves to the right-hand side); between two fixed cells: nothing.
    const auto maskedFace = [&](std::size_t c, std::size_t e, double tf) {
      if (!f[c] && !f[e]) {
        face(position_[c], position_[e], tf);
      } else if (!f[c]) {
        at(position_[c], position_[c]) += tf;
      } else if (!f[e]) {
        at(position_[e], position_[e]) += tf;
      }
    };
    for (int k = 0; k < nz_; ++k) {
      for (int i = 0; i < nx_; ++i) {
        const std::size_t c = grid.index(k, i);
        const int pc = position_[c];
        if (f[c]) {
          at(pc, pc) += 1.0;
        } else {
          at(pc, pc) += storageDiagonal[c];
          if (k == 0) at(pc, pc) += t.bottomWall[static_cast<std::size_t>(i)];
          if (k == nz_ - 1) at(pc, pc) += t.topWall[static_cast<std::size_t>(i)];
        }
        if (nx_ > 1) maskedFace(c, grid.index(k, (i + 1) % nx_), t.east[c]);
        if (k + 1 < nz_) maskedFace(c, grid.index(k + 1, i), t.north[c]);
      }
    }
  }
  // Row-oriented band Cholesky: G(r, j) = (A(r, j) - sum_m G(r, m) G(j, m)) / G(j, j).
  for (int r = 0; r < n_; ++r) {
    const int j0 = std::max(0, r - b);
    double* gr = &at(r, j0);
    for (int j = j0; j <= r; ++j) {
      const int m0 = std::max(j0, j - b);
      const double* a = &at(r, m0);
      const double* bj = &at(j, m0);
      const double s = gr[j - j0] - dot(a, bj, j - m0);
      if (j < r) {
        gr[j - j0] = s * inverseDiagonal_[static_cast<std::size_t>(j)];
      } else {
        gr[j - j0] = std::sqrt(s);  // s > 0: A is SPD
        inverseDiagonal_[static_cast<std::size_t>(r)] = 1.0 / gr[j - j0];
      }
    }
  }
  ++factorisations_;
}

void BandedPressureSolver::solve(const double* rhs, double* x) {
  const int b = band_;
  const auto w = static_cast<std::size_t>(b + 1);
  double* y = y_.data();
  for (int c = 0; c < n_; ++c) y[position_[static_cast<std::size_t>(c)]] = rhs[c];
  // G y' = y, row by row.
  for (int r = 0; r < n_; ++r) {
    const int j0 = std::max(0, r - b);
    const double* gr =
        g_.data() + static_cast<std::size_t>(r) * w + static_cast<std::size_t>(j0 - r + b);
    y[r] = (y[r] - dot(gr, y + j0, r - j0)) * inverseDiagonal_[static_cast<std::size_t>(r)];
  }
  // G^T x = y', column by column from the end (each row of G is a column of G^T).
  for (int r = n_ - 1; r >= 0; --r) {
    const double xr = y[r] * inverseDiagonal_[static_cast<std::size_t>(r)];
    y[r] = xr;
    const int j0 = std::max(0, r - b);
    const double* gr =
        g_.data() + static_cast<std::size_t>(r) * w + static_cast<std::size_t>(j0 - r + b);
    for (int m = 0; m < r - j0; ++m) y[j0 + m] -= gr[m] * xr;
  }
  for (int c = 0; c < n_; ++c) x[c] = y[position_[static_cast<std::size_t>(c)]];
}

}  // namespace liqcrit::sim::fluid
