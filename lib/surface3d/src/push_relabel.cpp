// FIFO push-relabel, first phase only (see push_relabel.hpp). FIFO selection measured faster
// than highest-label on these graphs (64^3 noise, K = 1: 3.6 s against 7.6 s), with the same cut.
#include "push_relabel.hpp"

#include <algorithm>
#include <limits>

namespace liqcrit::detail {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct Solver {
  PreflowGraph& g;
  double eps;
  std::uint32_t n;
  std::vector<std::uint32_t> d, cur;
  std::vector<std::uint32_t> queue;  // FIFO of active nodes, consumed from `head`
  std::size_t head = 0;
  std::vector<std::uint8_t> inQueue;
  std::vector<std::uint32_t> bFirst, bNext, bPrev;  // every live node, per label (gap test)
  std::uint32_t maxLabel = 0;
  std::size_t work = 0;
  std::vector<std::uint32_t> bfs;  // globalRelabel's queue, kept between relabels

  Solver(PreflowGraph& graph, double tolerance)
      : g(graph), eps(tolerance), n(static_cast<std::uint32_t>(graph.n)) {}

  void bucketAdd(std::uint32_t v) {
    const std::uint32_t l = d[v];
    bPrev[v] = kNone;
    bNext[v] = bFirst[l];
    if (bFirst[l] != kNone) bPrev[bFirst[l]] = v;
    bFirst[l] = v;
    maxLabel = std::max(maxLabel, l);
  }
  void bucketRemove(std::uint32_t v) {
    const std::uint32_t l = d[v];
    if (bPrev[v] != kNone) {
      bNext[bPrev[v]] = bNext[v];
    } else {
      bFirst[l] = bNext[v];
    }
    if (bNext[v] != kNone) bPrev[bNext[v]] = bPrev[v];
  }
  void activate(std::uint32_t v) {
    if (d[v] >= n || inQueue[v]) return;
    inQueue[v] = 1;
    queue.push_back(v);
  }

  // Exact distances to the sink by reverse breadth-first search; unreachable nodes get n.
  void globalRelabel() {
    std::fill(d.begin(), d.end(), n);
    std::fill(bFirst.begin(), bFirst.end(), kNone);
    maxLabel = 0;
    bfs.clear();
    for (std::uint32_t v = 0; v < n; ++v) {
      if (g.sinkCap[v] > eps) {
        d[v] = 1;
        bfs.push_back(v);
      }
    }
    for (std::size_t h = 0; h < bfs.size(); ++h) {
      const std::uint32_t v = bfs[h];
      for (std::uint32_t a = g.first[v]; a < g.first[v + 1]; ++a) {
        const std::uint32_t w = g.head[a];
        if (d[w] == n && g.res[g.rev[a]] > eps) {
          d[w] = d[v] + 1;
          bfs.push_back(w);
        }
      }
    }
    for (std::uint32_t v : bfs) {
      cur[v] = g.first[v];
      bucketAdd(v);
      if (g.excess[v] > eps) activate(v);
    }
    work = 0;
  }

  // Nothing at label `emptied` remains, so nothing above it can reach the sink.
  void gap(std::uint32_t emptied) {
    for (std::uint32_t l = emptied + 1; l <= maxLabel; ++l) {
      for (std::uint32_t u = bFirst[l]; u != kNone; u = bNext[u]) d[u] = n;
      bFirst[l] = kNone;
    }
    maxLabel = emptied > 0 ? emptied - 1 : 0;
  }

  void discharge(std::uint32_t v) {
    for (;;) {
      if (d[v] == 1 && g.sinkCap[v] > eps) {
        const double x = std::min(g.excess[v], g.sinkCap[v]);
        g.sinkCap[v] -= x;
        g.excess[v] -= x;
        if (!(g.excess[v] > eps)) return;
      }
      const std::uint32_t end = g.first[v + 1];
      for (std::uint32_t a = cur[v]; a < end; ++a) {
        const std::uint32_t w = g.head[a];
        if (g.res[a] > eps && d[w] + 1 == d[v]) {
          const double x = std::min(g.excess[v], g.res[a]);
          g.res[a] -= x;
          g.res[g.rev[a]] += x;
          g.excess[w] += x;
          activate(w);
          g.excess[v] -= x;
          if (!(g.excess[v] > eps)) {
            cur[v] = a;
            return;
          }
        }
      }
      // Relabel to one more than the lowest residual neighbour.
      const std::uint32_t old = d[v];
      std::uint32_t best = g.sinkCap[v] > eps ? 1 : n;
      for (std::uint32_t a = g.first[v]; a < end; ++a)
        if (g.res[a] > eps) best = std::min(best, d[g.head[a]] + 1);
      work += end - g.first[v] + 12;
      bucketRemove(v);
      if (bFirst[old] == kNone) {
        d[v] = n;
        gap(old);
        return;
      }
      d[v] = std::min(best, n);
      if (d[v] >= n) return;
      cur[v] = g.first[v];
      bucketAdd(v);
    }
  }

  std::vector<std::uint8_t> run() {
    d.assign(n, n);
    cur.assign(n, 0);
    inQueue.assign(n, 0);
    bFirst.assign(static_cast<std::size_t>(n) + 1, kNone);
    bNext.assign(n, kNone);
    bPrev.assign(n, kNone);
    queue.reserve(n);
    globalRelabel();
    // Global relabelling after about one graph's worth of relabel work (Cherkassky-Goldberg).
    const std::size_t relabelPeriod = 6 * static_cast<std::size_t>(n) + g.head.size() / 2;
    while (head < queue.size()) {
      const std::uint32_t v = queue[head++];
      inQueue[v] = 0;
      if (d[v] < n && g.excess[v] > eps) discharge(v);
      if (work > relabelPeriod) globalRelabel();
      if (head > (std::size_t{1} << 20) && 2 * head > queue.size()) {  // compact the queue
        queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(head));
        head = 0;
      }
    }
    // The sink's residual ancestors; the rest is the maximal source side.
    globalRelabel();
    std::vector<std::uint8_t> source(n);
    for (std::uint32_t v = 0; v < n; ++v) source[v] = d[v] >= n ? 1 : 0;
    return source;
  }
};

}  // namespace

std::vector<std::uint8_t> maximalSourceSide(PreflowGraph& g, double eps) {
  Solver s(g, eps);
  return s.run();
}

}  // namespace liqcrit::detail
