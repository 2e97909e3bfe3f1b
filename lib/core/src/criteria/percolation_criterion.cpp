// Percolation as a criterion: the percolation level (liqcrit/criteria_core.hpp).
//
//   level = min over face-connected paths from the bottom row to the top row of max P on the path
//
// S(t) = {valid cells, P >= t} separates bottom from top iff every such path meets S(t), iff
// t <= level. Computed by a bottleneck Dijkstra from the bottom row; masked cells are never in
// S, so they cost -inf. The queue is a radix heap over the doubles' order-preserving bit
// patterns (the popped keys never decrease, which is all a radix heap needs): O(cells x 64) at
// worst, a few passes in practice. The BFS of percolates() is the reference in the tests.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "liqcrit/criteria_core.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/percolation.hpp"

namespace liqcrit {

namespace {

// Order-preserving map of doubles (no NaN) onto unsigned integers: a < b iff bits(a) < bits(b).
std::uint64_t orderBits(double v) {
  const auto b = std::bit_cast<std::uint64_t>(v);
  return (b & 0x8000000000000000ull) ? ~b : (b | 0x8000000000000000ull);
}

// A monotone priority queue of (key, cell): keys pushed are never below the last key popped.
class RadixHeap {
 public:
  void push(std::uint64_t key, std::uint32_t cell) {
    buckets_[bucket(key)].emplace_back(key, cell);
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  // The smallest (key, cell); ties in any order.
  std::pair<std::uint64_t, std::uint32_t> pop() {
    if (buckets_[0].empty()) {
      std::size_t b = 1;
      while (buckets_[b].empty()) ++b;
      std::uint64_t smallest = buckets_[b].front().first;
      for (const auto& e : buckets_[b]) smallest = std::min(smallest, e.first);
      last_ = smallest;
      std::vector<std::pair<std::uint64_t, std::uint32_t>> moving;
      moving.swap(buckets_[b]);
      for (const auto& e : moving) buckets_[bucket(e.first)].push_back(e);
    }
    const auto top = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return top;
  }

 private:
  std::size_t bucket(std::uint64_t key) const {
    return key == last_ ? 0 : 64 - static_cast<std::size_t>(std::countl_zero(key ^ last_));
  }
  std::array<std::vector<std::pair<std::uint64_t, std::uint32_t>>, 65> buckets_;
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

}  // namespace

template <class Queue>
double bottleneckLevel(const FieldView& f) {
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
  Queue heap;
  const std::size_t plane = ny * nx;
  for (std::size_t c = 0; c < plane; ++c) {
    key[c] = cost(c);
    heap.push(orderBits(key[c]), static_cast<std::uint32_t>(c));
  }
  const auto relax = [&](std::size_t c, double through) {
    const double k = std::max(through, cost(c));
    if (k < key[c]) {
      key[c] = k;
      heap.push(orderBits(k), static_cast<std::uint32_t>(c));
    }
  };
  while (!heap.empty()) {
    const std::size_t c = heap.pop().second;
    if (done[c]) continue;
    const double k = key[c];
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

// A binary heap, for small maps (the radix heap's 65 buckets cost more than they save there).
class BinaryHeap {
 public:
  void push(std::uint64_t key, std::uint32_t cell) { heap_.emplace(key, cell); }
  bool empty() const { return heap_.empty(); }
  std::pair<std::uint64_t, std::uint32_t> pop() {
    const auto top = heap_.top();
    heap_.pop();
    return top;
  }

 private:
  using Item = std::pair<std::uint64_t, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap_;
};

double percolationLevel(const FieldView& f, PercolationQueue queue) {
  if (queue == PercolationQueue::kAuto)
    queue = f.grid->cells() < 4096 ? PercolationQueue::kBinaryHeap : PercolationQueue::kRadixHeap;
  return queue == PercolationQueue::kRadixHeap ? bottleneckLevel<RadixHeap>(f)
                                               : bottleneckLevel<BinaryHeap>(f);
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
