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

// A monotone priority queue of cells keyed by key[cell] (order bits): keys pushed are never below
// the last key popped. It stores cells only (4 bytes, not a 16-byte (key, cell) pair: on a
// 1024 x 1024 map a quarter of the memory, which a one-shot run pays in page faults) and reads
// each cell's current key when it moves a bucket. A cell pushed again with a lower key has a
// stale earlier entry; moved, it is placed by its current key (a duplicate of the fresh entry,
// popped at the same key, then skipped as done), and entries of done cells are dropped. Ties
// pop in any order; the popped keys are the same sequence as with (key, cell) pairs.
class RadixHeap {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  RadixHeap(const double* key, const unsigned char* done) : key_(key), done_(done) {}
  void push(std::uint64_t bits, std::uint32_t cell) {
    buckets_[bucket(bits)].push_back(cell);
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  // A cell with the smallest key (kNone when only entries of done cells were left).
  std::uint32_t pop() {
    while (buckets_[0].empty()) {
      std::size_t b = 1;
      while (buckets_[b].empty()) ++b;
      std::uint64_t smallest = ~std::uint64_t{0};
      bool live = false;
      for (const std::uint32_t c : buckets_[b]) {
        if (done_[c]) continue;
        smallest = std::min(smallest, orderBits(key_[c]));
        live = true;
      }
      moving_.swap(buckets_[b]);  // bucket b takes the empty buffer; moving_ keeps its capacity
      if (live) last_ = smallest;
      for (const std::uint32_t c : moving_) {
        if (done_[c]) {
          --size_;
          continue;
        }
        buckets_[bucket(orderBits(key_[c]))].push_back(c);
      }
      moving_.clear();
      if (size_ == 0) return kNone;
    }
    const std::uint32_t top = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return top;
  }

 private:
  std::size_t bucket(std::uint64_t key) const {
    return key == last_ ? 0 : 64 - static_cast<std::size_t>(std::countl_zero(key ^ last_));
  }
  const double* key_;
  const unsigned char* done_;
  std::array<std::vector<std::uint32_t>, 65> buckets_;
  std::vector<std::uint32_t> moving_;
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
  Queue heap(key.data(), done.data());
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
    const std::uint32_t popped = heap.pop();
    if (popped == Queue::kNone) break;
    const std::size_t c = popped;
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
  static constexpr std::uint32_t kNone = 0xffffffffu;
  BinaryHeap(const double*, const unsigned char*) {}
  void push(std::uint64_t key, std::uint32_t cell) { heap_.emplace(key, cell); }
  bool empty() const { return heap_.empty(); }
  std::uint32_t pop() {
    const auto top = heap_.top();
    heap_.pop();
    return top.second;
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
