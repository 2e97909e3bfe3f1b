// Percolation of S = {valid cells, P >= sigma_n}: S separates bottom from top when no path of
// cells outside S joins row 0 to row Nz-1 through face neighbours (wrapping periodic axes).
// One breadth-first search from the bottom row over the complement, O(cells).
#include "liqcrit/percolation.hpp"

#include <cstdint>
#include <vector>

#include "liqcrit/error.hpp"

namespace liqcrit {

namespace {
bool inSet(double v, double sigmaN) {
  return !isMissing(v) && v >= sigmaN;
}
}  // namespace

// Index: the queue's cell type. std::uint32_t below 2^32 cells: half the memory of size_t, and
// the queue grows to most of the map (on 1024 x 1024 noise, 6 MB of first-touch pages saved).
template <class Index>
PercolationResult percolatesWith(const FieldView& f, double sigmaN) {
  const Grid& g = *f.grid;
  const std::size_t nz = g.nz(), ny = g.ny(), nx = g.nx();
  const bool px = g.x.periodic, py = g.rank() == 3 && g.y.periodic;
  PercolationResult r;
  const std::size_t n = g.cells();
  if (n == 0) throw InputError("percolation: the grid has no cells");
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<Index> queue;
  queue.reserve(n);
  for (std::size_t c = 0; c < n; ++c)
    if (inSet(f.values[c], sigmaN)) ++r.cellsInSet;
  const std::size_t plane = ny * nx;
  for (std::size_t c = 0; c < plane; ++c) {
    if (!inSet(f.values[c], sigmaN)) {
      seen[c] = 1;
      queue.push_back(static_cast<Index>(c));
    }
  }
  bool reachedTop = false;
  auto visit = [&](std::size_t c) {
    if (!seen[c] && !inSet(f.values[c], sigmaN)) {
      seen[c] = 1;
      queue.push_back(static_cast<Index>(c));
    }
  };
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t c = queue[head];
    const std::size_t k = c / plane, j = (c % plane) / nx, i = c % nx;
    if (k + 1 == nz) reachedTop = true;
    if (k > 0) visit(c - plane);
    if (k + 1 < nz) visit(c + plane);
    if (i > 0)
      visit(c - 1);
    else if (px && nx > 1)
      visit(c + nx - 1);
    if (i + 1 < nx)
      visit(c + 1);
    else if (px && nx > 1)
      visit(c + 1 - nx);
    if (g.rank() == 3) {
      if (j > 0)
        visit(c - nx);
      else if (py && ny > 1)
        visit(c + (ny - 1) * nx);
      if (j + 1 < ny)
        visit(c + nx);
      else if (py && ny > 1)
        visit(c - (ny - 1) * nx);
    }
  }
  r.cellsReachedFromBottom = queue.size();
  r.percolates = !reachedTop;
  return r;
}

PercolationResult percolates(const FieldView& f, double sigmaN) {
  return f.grid->cells() <= 0xffffffffu ? percolatesWith<std::uint32_t>(f, sigmaN)
                                        : percolatesWith<std::size_t>(f, sigmaN);
}

bool percolatesByWinding2D(const FieldView& f, double sigmaN) {
  const Grid& g = *f.grid;
  if (g.rank() != 2) throw InputError("percolatesByWinding2D: 2D frames only");
  const long nz = static_cast<long>(g.nz()), nx = static_cast<long>(g.nx());
  const bool px = g.x.periodic;
  constexpr long kUnseen = INT64_MIN;
  std::vector<long> unwrapped(static_cast<std::size_t>(nz * nx), kUnseen);
  std::vector<long> queue;  // cells as k * nx + i
  for (long start = 0; start < nz * nx; ++start) {
    if (unwrapped[static_cast<std::size_t>(start)] != kUnseen) continue;
    if (!inSet(f.values[start], sigmaN)) continue;
    bool left = false, right = false;
    queue.clear();
    queue.push_back(start);
    unwrapped[static_cast<std::size_t>(start)] = start % nx;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const long c = queue[head], k = c / nx, i = c % nx;
      const long u = unwrapped[static_cast<std::size_t>(c)];
      if (i == 0) left = true;
      if (i == nx - 1) right = true;
      for (long dk = -1; dk <= 1; ++dk) {
        for (long di = -1; di <= 1; ++di) {
          if (dk == 0 && di == 0) continue;
          const long kk = k + dk;
          long ii = i + di;
          if (kk < 0 || kk >= nz) continue;
          if (ii < 0 || ii >= nx) {
            if (!px) continue;
            ii = (ii + nx) % nx;
          }
          const long cc = kk * nx + ii;
          if (!inSet(f.values[cc], sigmaN)) continue;
          const long uu = u + di;
          long& slot = unwrapped[static_cast<std::size_t>(cc)];
          if (slot == kUnseen) {
            slot = uu;
            queue.push_back(cc);
          } else if (px && slot != uu) {
            return true;  // reached again with another lap count: the cluster winds around x
          }
        }
      }
    }
    if (!px && left && right) return true;
  }
  return false;
}

}  // namespace liqcrit
