// Percolation as a criterion: the percolation level (liqcrit/criteria_core.hpp).
//
//   level = min over face-connected paths from the bottom row to the top row of max P on the path
//
// S(t) = {valid cells, P >= t} separates bottom from top iff every such path meets S(t), iff
// t <= level. Computed by a bottleneck Dijkstra (O(cells log cells)) from the bottom row; masked
// cells are never in S, so they cost -inf. The BFS of percolates() is the reference.
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "liqcrit/criteria_core.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/percolation.hpp"

namespace liqcrit {

double percolationLevel(const FieldView& f) {
  const Grid& g = *f.grid;
  const std::size_t nz = g.nz(), ny = g.ny(), nx = g.nx(), n = g.cells();
  if (n == 0) throw InputError("percolation: the grid has no cells");
  const bool px = g.x.periodic && nx > 1, py = g.rank() == 3 && g.y.periodic && ny > 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto cost = [&](std::size_t c) {
    const double v = f.values[c];
    return isMissing(v) ? -kInf : v;
  };
  std::vector<double> key(n, kInf);
  std::vector<unsigned char> done(n, 0);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  const std::size_t plane = ny * nx;
  for (std::size_t c = 0; c < plane; ++c) {
    key[c] = cost(c);
    heap.emplace(key[c], c);
  }
  const auto relax = [&](std::size_t c, double through) {
    const double k = std::max(through, cost(c));
    if (k < key[c]) {
      key[c] = k;
      heap.emplace(k, c);
    }
  };
  while (!heap.empty()) {
    const auto [k, c] = heap.top();
    heap.pop();
    if (done[c] || k > key[c]) continue;
    done[c] = 1;
    const std::size_t layer = c / plane, j = (c % plane) / nx, i = c % nx;
    if (layer + 1 == nz) return std::isinf(k) ? kMissing : k;
    if (layer > 0) relax(c - plane, k);
    relax(c + plane, k);
    if (i > 0)
      relax(c - 1, k);
    else if (px)
      relax(c + nx - 1, k);
    if (i + 1 < nx)
      relax(c + 1, k);
    else if (px)
      relax(c + 1 - nx, k);
    if (g.rank() == 3) {
      if (j > 0)
        relax(c - nx, k);
      else if (py)
        relax(c + (ny - 1) * nx, k);
      if (j + 1 < ny)
        relax(c + nx, k);
      else if (py)
        relax(c - (ny - 1) * nx, k);
    }
  }
  return kMissing;  // not reached: the top row is always reachable
}

namespace {

class PercolationCriterion final : public CriterionBase {
 public:
  PercolationCriterion()
      : CriterionBase("percolation",
                      "percolation level: highest P whose super-level set separates the layer",
                      {{"cells_in_set",
                        FieldShape::kScalar,
                        FieldKind::kInteger,
                        "1",
                        "cells with P >= sigma_n (1 - tolerance)",
                        {},
                        0},
                       {"cells_reached_from_bottom",
                        FieldShape::kScalar,
                        FieldKind::kInteger,
                        "1",
                        "cells outside that set joined to the bottom row",
                        {},
                        0}}) {}
  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    CriterionRecord r = makeRecord(name(), percolationLevel(f), c);
    const PercolationResult p = percolates(f, liquefactionLevel(c.sigmaN, c.tolerance));
    r.fields = {{static_cast<double>(p.cellsInSet)},
                {static_cast<double>(p.cellsReachedFromBottom)}};
    return r;
  }
};

}  // namespace

std::unique_ptr<Criterion> makePercolationCriterion() {
  return std::make_unique<PercolationCriterion>();
}

}  // namespace liqcrit
