// Assembly of the backward-Euler pressure step (D + L) P^{n+1} = D P^n - s A + T_wall P_wall,
// D = diag(beta Phi A / dt), L the harmonic-transmissibility Laplacian (pressure_step.hpp).
// Units of each row: m^2/s per metre of thickness.
#include "liqcrit/sim/fluid/pressure_step.hpp"

#include <algorithm>
#include <cassert>
#include <vector>

namespace liqcrit::sim::fluid {

namespace {

int entryPosition(const SparseMatrix& a, int row, int col) {
  const int* inner = a.innerIndexPtr();
  const int begin = a.outerIndexPtr()[col], end = a.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(inner + begin, inner + end, row);
  assert(it != inner + end && *it == row);
  return static_cast<int>(it - inner);
}

}  // namespace

void PressureSystem::buildPattern(const FluidGrid& grid) {
  const int n = static_cast<int>(grid.cells());
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(n) * 5);
  for (int kz = 0; kz < grid.nz; ++kz) {
    for (int i = 0; i < grid.nx; ++i) {
      const int c = static_cast<int>(grid.index(kz, i));
      triplets.emplace_back(c, c, 1.0);
      if (grid.nx > 1) {
        const int e = static_cast<int>(grid.index(kz, (i + 1) % grid.nx));
        triplets.emplace_back(c, e, 1.0);
        triplets.emplace_back(e, c, 1.0);
      }
      if (kz + 1 < grid.nz) {
        const int nn = static_cast<int>(grid.index(kz + 1, i));
        triplets.emplace_back(c, nn, 1.0);
        triplets.emplace_back(nn, c, 1.0);
      }
    }
  }
  a_.resize(n, n);
  a_.setFromTriplets(triplets.begin(), triplets.end());
  a_.makeCompressed();
  const auto un = static_cast<std::size_t>(n);
  diagPos_.assign(un, -1);
  eastPos_.assign(un, -1);
  eastPosT_.assign(un, -1);
  northPos_.assign(un, -1);
  northPosT_.assign(un, -1);
  for (int kz = 0; kz < grid.nz; ++kz) {
    for (int i = 0; i < grid.nx; ++i) {
      const int c = static_cast<int>(grid.index(kz, i));
      const auto uc = static_cast<std::size_t>(c);
      diagPos_[uc] = entryPosition(a_, c, c);
      if (grid.nx > 1) {
        const int e = static_cast<int>(grid.index(kz, (i + 1) % grid.nx));
        eastPos_[uc] = entryPosition(a_, c, e);
        eastPosT_[uc] = entryPosition(a_, e, c);
      }
      if (kz + 1 < grid.nz) {
        const int nn = static_cast<int>(grid.index(kz + 1, i));
        northPos_[uc] = entryPosition(a_, c, nn);
        northPosT_[uc] = entryPosition(a_, nn, c);
      }
    }
  }
  b_.resize(n);
  previousValues_.clear();
  grid_ = grid;
  ++patternVersion_;
}

void PressureSystem::assemble(const FluidGrid& grid, const std::vector<double>& storage,
                              const FaceTransmissibilities& t, const std::vector<double>& source,
                              const WallPressures& walls, double dt,
                              const std::vector<double>& pOld) {
  if (patternVersion_ == 0 || grid.nx != grid_.nx || grid.nz != grid_.nz) buildPattern(grid);
  grid_ = grid;
  t_ = t;
  const std::size_t n = grid.cells();
  const double area = grid.cellArea();
  double* v = a_.valuePtr();
  const auto nnz = static_cast<std::size_t>(a_.nonZeros());
  std::fill(v, v + nnz, 0.0);
  d_.resize(n);
  for (int kz = 0; kz < grid.nz; ++kz) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.index(kz, i);
      const auto ui = static_cast<std::size_t>(i);
      d_[c] = storage[c] * area / dt;
      v[diagPos_[c]] += d_[c];
      double rhs = d_[c] * pOld[c] - source[c] * area;
      if (eastPos_[c] >= 0) {
        const std::size_t e = grid.index(kz, (i + 1) % grid.nx);
        v[diagPos_[c]] += t.east[c];
        v[diagPos_[e]] += t.east[c];
        v[eastPos_[c]] -= t.east[c];
        v[eastPosT_[c]] -= t.east[c];
      }
      if (northPos_[c] >= 0) {
        const std::size_t nn = grid.index(kz + 1, i);
        v[diagPos_[c]] += t.north[c];
        v[diagPos_[nn]] += t.north[c];
        v[northPos_[c]] -= t.north[c];
        v[northPosT_[c]] -= t.north[c];
      }
      if (kz == 0 && walls.drainedBottom) {
        v[diagPos_[c]] += t.bottomWall[ui];
        rhs += t.bottomWall[ui] * walls.bottom;
      }
      if (kz == grid.nz - 1 && walls.drainedTop) {
        v[diagPos_[c]] += t.topWall[ui];
        rhs += t.topWall[ui] * walls.top;
      }
      b_[static_cast<Eigen::Index>(c)] = rhs;
    }
  }
  changed_ = previousValues_.size() != nnz || !std::equal(v, v + nnz, previousValues_.begin());
  if (changed_) previousValues_.assign(v, v + nnz);
}

}  // namespace liqcrit::sim::fluid
