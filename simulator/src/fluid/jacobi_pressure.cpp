// Jacobi sweeps P^{m+1} = D_A^{-1} (b + T P^m) for the diagonally dominant pressure step, with
// the a posteriori bound |error| <= r / (1 - r) |P^{m+1} - P^m| (jacobi_pressure.hpp). Units:
// A in m^2/(Pa s), b in m^2/s, P in Pa.
#include "liqcrit/sim/fluid/jacobi_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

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
  // The same coefficients in padded rows (ghost columns: weight 0) for the fast sweep; b, x and
  // the next sweep are scratch that solve() fills before it reads them.
  const auto unx = static_cast<std::size_t>(nx_), unz = static_cast<std::size_t>(nz_);
  const std::size_t padded = (unx + 2) * unz;
  for (auto* v : {&paddedEast_, &paddedWest_, &paddedNorth_, &paddedSouth_, &paddedInverse_})
    v->assign(padded, 0.0);
  for (auto* v : {&paddedB_, &paddedX_, &paddedNext_}) v->resize(padded);
  for (std::size_t k = 0; k < unz; ++k) {
    for (std::size_t i = 0; i < unx; ++i) {
      const std::size_t c = k * unx + i, p = k * (unx + 2) + i + 1;
      paddedEast_[p] = east_[c];
      paddedWest_[p] = west_[c];
      paddedNorth_[p] = north_[c];
      paddedSouth_[p] = south_[c];
      paddedInverse_[p] = inverseDiagonal_[c];
    }
  }
  ++setups_;
  return ratio;
}

namespace {

// The reference sweep (solveReference): one Jacobi sweep from `x` into `out`, cell by cell; the
// periodic end columns are done apart, so the interior of each row is a plain contiguous loop.
struct SweepRow {
  const double *b, *x, *up, *down, *east, *west, *north, *south, *inverse;
};

inline double cellValue(const SweepRow& r, std::size_t c, std::size_t e, std::size_t w) {
  return (r.b[c] + r.east[c] * r.x[e] + r.west[c] * r.x[w] + r.north[c] * r.up[c] +
          r.south[c] * r.down[c]) *
         r.inverse[c];
}

// The fast sweep works on rows padded with one ghost column at each end (width nx + 2; column 0
// holds the image of column nx, column nx + 1 that of column 1), so every cell of a row has the
// same stencil and the row is done four cells at a time. GCC/Clang vector extension: lane-wise
// IEEE arithmetic in the reference's order (this library builds with -ffp-contract=off), so each
// cell gets the reference's bits; the maxima are exact, so their order does not matter.
typedef double Double4 __attribute__((vector_size(32)));
typedef long long Long4 __attribute__((vector_size(32)));

// |v| lane by lane: the sign bit cleared.
constexpr long long kNoSign = static_cast<long long>(~(1ULL << 63));

struct PaddedSweep {
  const double *b, *east, *west, *north, *south, *inverse;
  std::size_t nx, nz, width;
};

// One sweep of the padded rows from `from` into `to` (ghost columns of `to` refreshed); returns
// max |to - from| and max |to| over the real cells. std::max's rule throughout: max(a, v) keeps
// a unless a < v, so a NaN never enters.
__attribute__((target_clones("avx2", "default"))) void paddedSweep(const PaddedSweep& s,
                                                                   const double* from, double* to,
                                                                   const double* floor,
                                                                   double& change, double& size) {
  const Double4 zero4 = {0.0, 0.0, 0.0, 0.0};
  Double4 change4 = zero4, size4 = zero4;
  double change1 = 0.0, size1 = 0.0;
  const double fl = floor ? *floor : 0.0;
  const Double4 floor4 = zero4 + fl;
  const std::size_t w = s.width;
  for (std::size_t k = 0; k < s.nz; ++k) {
    const std::size_t row = k * w;
    // The neighbours above and below (weight 0 at the walls, where they point at the row itself).
    const std::ptrdiff_t upOffset = k + 1 < s.nz ? static_cast<std::ptrdiff_t>(w) : 0;
    const std::ptrdiff_t downOffset = k > 0 ? -static_cast<std::ptrdiff_t>(w) : 0;
    std::size_t c = row + 1;
    for (; c + 4 <= row + s.nx + 1; c += 4) {
      // Loads into locals (no helper returns a vector: in the default clone, without AVX, Clang
      // refuses a call that returns one).
      Double4 b4, e4, xe, w4, xw, n4, xn, s4, xs, i4, x4;
      std::memcpy(&b4, s.b + c, sizeof b4);
      std::memcpy(&e4, s.east + c, sizeof e4);
      std::memcpy(&xe, from + c + 1, sizeof xe);
      std::memcpy(&w4, s.west + c, sizeof w4);
      std::memcpy(&xw, from + c - 1, sizeof xw);
      std::memcpy(&n4, s.north + c, sizeof n4);
      std::memcpy(&xn, from + c + upOffset, sizeof xn);
      std::memcpy(&s4, s.south + c, sizeof s4);
      std::memcpy(&xs, from + c + downOffset, sizeof xs);
      std::memcpy(&i4, s.inverse + c, sizeof i4);
      std::memcpy(&x4, from + c, sizeof x4);
      Double4 v = (b4 + e4 * xe + w4 * xw + n4 * xn + s4 * xs) * i4;
      if (floor) v = v < floor4 ? floor4 : v;
      Double4 d = v - x4, a = v;
      Long4 bits;
      std::memcpy(&bits, &d, sizeof bits);
      bits &= kNoSign;
      std::memcpy(&d, &bits, sizeof d);
      std::memcpy(&bits, &a, sizeof bits);
      bits &= kNoSign;
      std::memcpy(&a, &bits, sizeof a);
      change4 = change4 < d ? d : change4;
      size4 = size4 < a ? a : size4;
      std::memcpy(to + c, &v, sizeof v);
    }
    for (; c <= row + s.nx; ++c) {
      double v = (s.b[c] + s.east[c] * from[c + 1] + s.west[c] * from[c - 1] +
                  s.north[c] * from[c + upOffset] + s.south[c] * from[c + downOffset]) *
                 s.inverse[c];
      if (floor) v = std::max(v, fl);
      change1 = std::max(change1, std::abs(v - from[c]));
      size1 = std::max(size1, std::abs(v));
      to[c] = v;
    }
    to[row] = to[row + s.nx];
    to[row + s.nx + 1] = to[row + 1];
  }
  for (int l = 0; l < 4; ++l) {
    change1 = std::max(change1, change4[l]);
    size1 = std::max(size1, size4[l]);
  }
  change = change1;
  size = size1;
}

}  // namespace

int JacobiPressureSolver::solve(const double* b, double* x, double relTolerance, int maxSweeps,
                                const double* floor) {
  const auto nx = static_cast<std::size_t>(nx_), nz = static_cast<std::size_t>(nz_);
  const std::size_t w = nx + 2;
  const double bound = ratio_ / (1.0 - ratio_);
  // b and the warm start into the padded rows.
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t i = 0; i < nx; ++i) {
      paddedB_[k * w + i + 1] = b[k * nx + i];
      paddedX_[k * w + i + 1] = x[k * nx + i];
    }
    paddedX_[k * w] = paddedX_[k * w + nx];
    paddedX_[k * w + nx + 1] = paddedX_[k * w + 1];
  }
  const PaddedSweep s{paddedB_.data(),
                      paddedEast_.data(),
                      paddedWest_.data(),
                      paddedNorth_.data(),
                      paddedSouth_.data(),
                      paddedInverse_.data(),
                      nx,
                      nz,
                      w};
  double* from = paddedX_.data();
  double* to = paddedNext_.data();
  int sweep = 0;
  bool converged = false;
  while (sweep < maxSweeps) {
    ++sweep;
    double change = 0.0, size = 0.0;
    paddedSweep(s, from, to, floor, change, size);
    std::swap(from, to);
    if (bound * change <= relTolerance * size) {
      converged = true;
      break;
    }
  }
  lastConverged_ = converged;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i) x[k * nx + i] = from[k * w + i + 1];
  lastSweeps_ = sweep;
  return sweep;
}

int JacobiPressureSolver::solveReference(const double* b, double* x, double relTolerance,
                                         int maxSweeps, const double* floor) {
  const auto nx = static_cast<std::size_t>(nx_);
  const std::size_t n = nx * static_cast<std::size_t>(nz_);
  const double bound = ratio_ / (1.0 - ratio_);
  std::vector<double> next(n);
  double* from = x;
  double* to = next.data();
  int sweep = 0;
  bool converged = false;
  while (sweep < maxSweeps) {
    ++sweep;
    double change = 0.0, size = 0.0;
    for (int k = 0; k < nz_; ++k) {
      const std::size_t row = static_cast<std::size_t>(k) * nx;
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
