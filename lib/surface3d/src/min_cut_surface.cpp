// Exact 3D graph surfaces by minimum s-t cut (optimal net surface construction).
//
//   minimise sum_p c(p, f(p)), c = -P (Pa), over f with |f(p) - f(q)| <= K_pq for neighbours
//
// Wu & Chen, ICALP 2002; Li, Wu, Chen & Sonka, IEEE TPAMI 28(1):119-134, 2006; Picard,
// Management Science 22(11), 1976 (minimum closure as a minimum cut).
//   node weights   w(p, 0) = -1, w(p, k) = c(p, k) - c(p, k-1) for k >= 1
//   infinite arcs  (p, k) -> (p, k-1)                 closed sets are column prefixes {k <= f(p)}
//                  (p, k) -> (q, k - K_pq), k > K_pq  f(q) >= f(p) - K_pq, both ways:
//                  |f(p)-f(q)|<=K (p, 0) -> (q, 0)                   every column is in a non-empty
//                  closed set
//   terminals      s -> v with -w(v) where w < 0, v -> t with w(v) where w >= 0
// A prefix up to f(p) weighs c(p, f(p)) - c(p, 0) - 1: the closed-set weight is the objective plus
// a constant. The nodes reachable from s in the residual graph of a maximum flow form the minimal
// minimum closed set, i.e. the LOWEST optimal surface.
// Impassable cells get the cost M = columns * (|min P| + |max P|) + |min P| + 1: any surface
// through one costs more than every admissible surface, so such a result means "no admissible".
// Column pre-flow: each column's source excess is first routed down its own column (greedy, exact
// within the column); the max-flow backend starts from that flow's residual graph.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <lemon/preflow.h>
#include <lemon/smart_graph.h>
// Boost.Graph's edge iterators trip GCC 12's -Wmaybe-uninitialized (a known false positive in
// adj_list_edge_iterator.hpp); silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/push_relabel_max_flow.hpp>

#include "liqcrit/error.hpp"
#include "liqcrit/surface3d.hpp"
#include "liqcrit/surface_detail.hpp"
#include "push_relabel.hpp"

namespace liqcrit {

namespace {

using detail::kImpassable;
using detail::SurfaceProblem;

// The closure graph as plain arc lists, shared by every backend. Nodes 0..n-1 are voxels
// (column-major: node = c * nz + k), n is s, n + 1 is t.
struct ClosureGraph {
  std::size_t n = 0;
  std::vector<std::uint32_t> from, to;
  std::vector<double> cap, revCap;  // revCap: residual of the reverse arc (column pre-flow)
  double inf = 0.0;
  double scale = 0.0;  // range of the finite costs (tolerances scale with it)

  void add(std::size_t a, std::size_t b, double c, double rc = 0.0) {
    from.push_back(static_cast<std::uint32_t>(a));
    to.push_back(static_cast<std::uint32_t>(b));
    cap.push_back(c);
    revCap.push_back(rc);
  }
};

struct Neighbour {
  std::size_t q;
  int k;
};

std::vector<std::vector<Neighbour>> neighbours(const SurfaceProblem& p) {
  const std::size_t nx = p.nx, ny = p.ny;
  std::vector<std::vector<Neighbour>> nb(p.columns());
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      auto& list = nb[j * nx + i];
      auto push = [&](std::size_t jj, std::size_t ii, int k) {
        const std::size_t q = jj * nx + ii;
        if (q == j * nx + i) return;
        for (const auto& e : list)
          if (e.q == q) return;  // a 2-cell periodic axis: both neighbours are the same column
        list.push_back({q, k});
      };
      if (i + 1 < nx)
        push(j, i + 1, p.kxEff);
      else if (p.periodicX)
        push(j, 0, p.kxEff);
      if (i > 0)
        push(j, i - 1, p.kxEff);
      else if (p.periodicX)
        push(j, nx - 1, p.kxEff);
      if (j + 1 < ny)
        push(j + 1, i, p.kyEff);
      else if (p.periodicY)
        push(0, i, p.kyEff);
      if (j > 0)
        push(j - 1, i, p.kyEff);
      else if (p.periodicY)
        push(ny - 1, i, p.kyEff);
    }
  }
  return nb;
}

// flip: build the graph of the field mirrored in z (row k holds row nz-1-k), whose HIGHEST
// optimal surface is the original's lowest.
ClosureGraph buildGraph(const SurfaceProblem& p, bool columnPreflow, bool flip = false) {
  const std::size_t nz = p.nz, nc = p.columns();
  ClosureGraph g;
  g.n = nz * nc;
  const std::size_t s = g.n, t = g.n + 1;
  double lo = INFINITY, hi = -INFINITY;
  for (double v : p.value) {
    if (v == kImpassable) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) lo = hi = 0.0;
  const double bigM = static_cast<double>(nc) * (std::abs(lo) + std::abs(hi)) + std::abs(lo) + 1.0;
  auto cost = [&](std::size_t c, std::size_t k) {
    const double v = p.value[c * nz + (flip ? nz - 1 - k : k)];
    return v == kImpassable ? bigM : -v;
  };
  // Terminal capacities a (from s) and b (to t), then the optional in-column pre-flow.
  std::vector<double> a(g.n, 0.0), b(g.n, 0.0), down(g.n, 0.0);  // down[c*nz+k]: flow k -> k-1
  double sumAbs = 0.0;
  for (std::size_t c = 0; c < nc; ++c) {
    for (std::size_t k = 0; k < nz; ++k) {
      const double w = k == 0 ? -1.0 : cost(c, k) - cost(c, k - 1);
      (w < 0 ? a : b)[c * nz + k] = std::abs(w);
      sumAbs += std::abs(w);
    }
  }
  if (columnPreflow) {
    // Top-down, carrying unrouted supply as a stack (row, amount); a demand takes the lowest
    // supply above it first. Flow from row r to row k' < r runs on arcs k'+1..r.
    std::vector<std::pair<std::size_t, double>> stack;
    std::vector<double> diff(nz + 1);
    for (std::size_t c = 0; c < nc; ++c) {
      double* ac = a.data() + c * nz;
      double* bc = b.data() + c * nz;
      stack.clear();
      std::fill(diff.begin(), diff.end(), 0.0);
      for (std::size_t kk = nz; kk-- > 0;) {
        if (ac[kk] > 0.0) stack.emplace_back(kk, ac[kk]);
        while (bc[kk] > 0.0 && !stack.empty()) {
          auto& [r, amount] = stack.back();
          const double x = std::min(amount, bc[kk]);
          bc[kk] -= x;
          amount -= x;
          ac[r] -= x;
          diff[r] += x;  // arcs kk+1..r carry x
          diff[kk] -= x;
          if (amount <= 0.0) stack.pop_back();
        }
      }
      double run = 0.0;
      for (std::size_t kk = nz; kk-- > 1;) {
        run += diff[kk];
        down[c * nz + kk] = std::max(0.0, run);
      }
    }
  }
  g.inf = 2.0 * sumAbs + 1.0;
  // Tolerances follow the finite pressure range, not the big-M weights of impassable cells.
  g.scale = hi > lo ? hi - lo : std::max(1.0, std::abs(hi));
  const auto nb = neighbours(p);
  g.from.reserve(g.n * 6);
  g.to.reserve(g.n * 6);
  g.cap.reserve(g.n * 6);
  g.revCap.reserve(g.n * 6);
  for (std::size_t c = 0; c < nc; ++c) {
    for (std::size_t k = 0; k < nz; ++k) {
      const std::size_t v = c * nz + k;
      if (a[v] > 0.0) g.add(s, v, a[v]);
      if (b[v] > 0.0) g.add(v, t, b[v]);
      if (k >= 1) g.add(v, v - 1, g.inf, down[v]);
      for (const auto& e : nb[c]) {
        if (k == 0) {
          g.add(v, e.q * nz, g.inf);
        } else if (k > static_cast<std::size_t>(e.k)) {
          g.add(v, e.q * nz + k - static_cast<std::size_t>(e.k), g.inf);
        }
      }
    }
  }
  return g;
}

// Minimal source side via breadth-first search over residual arcs, given the flow per arc.
template <class Residual, class Reverse>
std::vector<std::uint8_t> reachableFromSource(const ClosureGraph& g, Residual residualForward,
                                              Reverse residualBackward) {
  const std::size_t nodes = g.n + 2;
  std::vector<std::uint32_t> outStart(nodes + 1, 0), inStart(nodes + 1, 0), outArc, inArc;
  for (std::size_t e = 0; e < g.from.size(); ++e) {
    ++outStart[g.from[e] + 1];
    ++inStart[g.to[e] + 1];
  }
  for (std::size_t v = 0; v < nodes; ++v) {
    outStart[v + 1] += outStart[v];
    inStart[v + 1] += inStart[v];
  }
  outArc.resize(g.from.size());
  inArc.resize(g.from.size());
  {
    std::vector<std::uint32_t> o(outStart.begin(), outStart.end() - 1),
        in(inStart.begin(), inStart.end() - 1);
    for (std::size_t e = 0; e < g.from.size(); ++e) {
      outArc[o[g.from[e]]++] = static_cast<std::uint32_t>(e);
      inArc[in[g.to[e]]++] = static_cast<std::uint32_t>(e);
    }
  }
  std::vector<std::uint8_t> seen(nodes, 0);
  std::vector<std::uint32_t> queue{static_cast<std::uint32_t>(g.n)};
  seen[g.n] = 1;
  for (std::size_t h = 0; h < queue.size(); ++h) {
    const std::uint32_t u = queue[h];
    for (std::uint32_t i = outStart[u]; i < outStart[u + 1]; ++i) {
      const std::uint32_t e = outArc[i];
      if (!seen[g.to[e]] && residualForward(e)) {
        seen[g.to[e]] = 1;
        queue.push_back(g.to[e]);
      }
    }
    for (std::uint32_t i = inStart[u]; i < inStart[u + 1]; ++i) {
      const std::uint32_t e = inArc[i];
      if (!seen[g.from[e]] && residualBackward(e)) {
        seen[g.from[e]] = 1;
        queue.push_back(g.from[e]);
      }
    }
  }
  return seen;
}

std::vector<std::uint8_t> solveLemon(const ClosureGraph& g) {
  lemon::SmartDigraph dg;
  dg.reserveNode(static_cast<int>(g.n + 2));
  dg.reserveArc(static_cast<int>(g.from.size() * 2));
  for (std::size_t v = 0; v < g.n + 2; ++v) dg.addNode();
  lemon::SmartDigraph::ArcMap<double> cap(dg);
  // Each arc of g, followed by its reverse arc where the closure graph gives it a capacity.
  for (std::size_t e = 0; e < g.from.size(); ++e) {
    const auto arc = dg.addArc(dg.nodeFromId(static_cast<int>(g.from[e])),
                               dg.nodeFromId(static_cast<int>(g.to[e])));
    cap[arc] = g.cap[e];
    if (g.revCap[e] > 0.0) {
      const auto r = dg.addArc(dg.nodeFromId(static_cast<int>(g.to[e])),
                               dg.nodeFromId(static_cast<int>(g.from[e])));
      cap[r] = g.revCap[e];
    }
  }
  using Flow = lemon::Preflow<lemon::SmartDigraph, lemon::SmartDigraph::ArcMap<double>>;
  Flow flow(dg, cap, dg.nodeFromId(static_cast<int>(g.n)),
            dg.nodeFromId(static_cast<int>(g.n + 1)));
  const double eps = 1e-13 * g.scale;
  flow.tolerance(lemon::Tolerance<double>(eps));
  flow.run();
  // Residual reachability on LEMON's own graph (it includes the pre-flow reverse arcs).
  std::vector<std::uint8_t> seen(g.n + 2, 0);
  std::vector<lemon::SmartDigraph::Node> queue{dg.nodeFromId(static_cast<int>(g.n))};
  seen[g.n] = 1;
  for (std::size_t h = 0; h < queue.size(); ++h) {
    const auto u = queue[h];
    for (lemon::SmartDigraph::OutArcIt a(dg, u); a != lemon::INVALID; ++a) {
      const auto w = dg.target(a);
      if (!seen[static_cast<std::size_t>(dg.id(w))] && cap[a] - flow.flow(a) > eps) {
        seen[static_cast<std::size_t>(dg.id(w))] = 1;
        queue.push_back(w);
      }
    }
    for (lemon::SmartDigraph::InArcIt a(dg, u); a != lemon::INVALID; ++a) {
      const auto w = dg.source(a);
      if (!seen[static_cast<std::size_t>(dg.id(w))] && flow.flow(a) > eps) {
        seen[static_cast<std::size_t>(dg.id(w))] = 1;
        queue.push_back(w);
      }
    }
  }
  return seen;
}

std::vector<std::uint8_t> solveNative(const ClosureGraph& cg) {
  detail::PreflowGraph g;
  const std::size_t n = cg.n, s = cg.n, t = cg.n + 1;
  g.n = n;
  g.excess.assign(n, 0.0);
  g.sinkCap.assign(n, 0.0);
  g.first.assign(n + 1, 0);
  for (std::size_t e = 0; e < cg.from.size(); ++e) {
    if (cg.from[e] == s || cg.to[e] == t) continue;
    ++g.first[cg.from[e] + 1];
    ++g.first[cg.to[e] + 1];
  }
  for (std::size_t v = 0; v < n; ++v) g.first[v + 1] += g.first[v];
  const std::size_t m = g.first[n];
  g.head.resize(m);
  g.rev.resize(m);
  g.res.resize(m);
  std::vector<std::uint32_t> fill(g.first.begin(), g.first.end() - 1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < cg.from.size(); ++e) {
    const std::uint32_t a = cg.from[e], b = cg.to[e];
    if (a == s) {
      g.excess[b] += cg.cap[e];
    } else if (b == t) {
      g.sinkCap[a] += cg.cap[e];
    } else {
      const std::uint32_t ab = fill[a]++, ba = fill[b]++;
      g.head[ab] = b;
      g.head[ba] = a;
      g.rev[ab] = ba;
      g.rev[ba] = ab;
      g.res[ab] = cg.cap[e] >= cg.inf ? kInf : cg.cap[e];
      g.res[ba] = cg.revCap[e];
    }
  }
  std::vector<std::uint8_t> side = detail::maximalSourceSide(g, 1e-13 * cg.scale);
  side.resize(n + 2, 0);
  side[s] = 1;
  return side;
}

using BoostTraits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using BoostGraph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS,
    boost::property<boost::vertex_color_t, boost::default_color_type,
                    boost::property<boost::vertex_distance_t, long,
                                    boost::property<boost::vertex_predecessor_t,
                                                    BoostTraits::edge_descriptor>>>,
    boost::property<
        boost::edge_capacity_t, double,
        boost::property<boost::edge_residual_capacity_t, double,
                        boost::property<boost::edge_reverse_t, BoostTraits::edge_descriptor>>>>;

// Boost's push-relabel wants every reverse edge at zero capacity: pre-flow residuals become
// arcs of their own.
ClosureGraph withExplicitReverseArcs(const ClosureGraph& g) {
  ClosureGraph h = g;
  for (std::size_t e = 0; e < g.from.size(); ++e) {
    if (g.revCap[e] > 0.0) {
      h.revCap[e] = 0.0;
      h.add(g.to[e], g.from[e], g.revCap[e]);
    }
  }
  return h;
}

std::vector<std::uint8_t> solveBoost(const ClosureGraph& input, MaxFlowBackend backend) {
  const ClosureGraph split = backend == MaxFlowBackend::kBoostPushRelabel
                                 ? withExplicitReverseArcs(input)
                                 : ClosureGraph{};
  const ClosureGraph& g = backend == MaxFlowBackend::kBoostPushRelabel ? split : input;
  BoostGraph bg(g.n + 2);
  auto capMap = boost::get(boost::edge_capacity, bg);
  auto revMap = boost::get(boost::edge_reverse, bg);
  auto resMap = boost::get(boost::edge_residual_capacity, bg);
  std::vector<BoostTraits::edge_descriptor> fwd(g.from.size());
  for (std::size_t e = 0; e < g.from.size(); ++e) {
    const auto ab = boost::add_edge(g.from[e], g.to[e], bg).first;
    const auto ba = boost::add_edge(g.to[e], g.from[e], bg).first;
    capMap[ab] = g.cap[e];
    capMap[ba] = g.revCap[e];
    revMap[ab] = ba;
    revMap[ba] = ab;
    fwd[e] = ab;
  }
  const double eps = 1e-13 * g.scale;
  if (backend == MaxFlowBackend::kBoostBoykovKolmogorov) {
    boost::boykov_kolmogorov_max_flow(bg, g.n, g.n + 1);
  } else {
    boost::push_relabel_max_flow(bg, g.n, g.n + 1);
  }
  // Residual reachability from s (the colour map of BK would give the same source tree; one
  // search serves both backends). Residual of arc e: resMap[fwd]; of its reverse: resMap[rev].
  return reachableFromSource(
      g, [&](std::uint32_t e) { return resMap[fwd[e]] > eps; },
      [&](std::uint32_t e) { return resMap[revMap[fwd[e]]] > eps; });
}

}  // namespace

SurfaceResult searchSurface3D(const FieldView& f, const SurfaceOptions& options,
                              const MinCutOptions& minCut, MinCutStats* stats) {
  if (f.grid->rank() == 2) return searchSurface2D(f, options);
  if (options.objective != SurfaceObjective::kProjected)
    throw InputError(
        "3D surface search: only the projected objective is exact in 3D "
        "(arc length / surface area is a non-separable ratio)");
  SurfaceProblem p;
  detail::resolveProblem(f, options, p);
  const bool native = minCut.backend == MaxFlowBackend::kNative;
  const ClosureGraph g = buildGraph(p, minCut.columnPreflow, native);
  if (stats) {
    stats->nodes = g.n + 2;
    stats->arcs = g.from.size();
    stats->graphBytes = static_cast<double>(g.from.size()) * (4 + 4 + 8 + 8);
  }
  const std::vector<std::uint8_t> source = native ? solveNative(g)
                                           : minCut.backend == MaxFlowBackend::kLemonPreflow
                                               ? solveLemon(g)
                                               : solveBoost(g, minCut.backend);
  SurfaceResult r;
  const std::size_t nz = p.nz, nc = p.columns();
  r.rows.assign(nc, 0);
  r.admissible = true;
  for (std::size_t c = 0; c < nc; ++c) {
    int top = -1;
    for (std::size_t k = 0; k < nz; ++k)
      if (source[c * nz + k]) top = static_cast<int>(k);
    // The native solver ran on the z-mirrored field: its highest surface is our lowest.
    r.rows[c] = native ? static_cast<int>(nz) - 1 - std::max(top, 0) : std::max(top, 0);
    if (p.value[c * nz + static_cast<std::size_t>(r.rows[c])] == kImpassable) r.admissible = false;
  }
  r.objective = "projected";
  r.iterations = 1;
  switch (minCut.backend) {
    case MaxFlowBackend::kNative:
      r.algorithm = "min-cut:native-push-relabel";
      break;
    case MaxFlowBackend::kLemonPreflow:
      r.algorithm = "min-cut:lemon-preflow";
      break;
    case MaxFlowBackend::kBoostBoykovKolmogorov:
      r.algorithm = "min-cut:boost-bk";
      break;
    case MaxFlowBackend::kBoostPushRelabel:
      r.algorithm = "min-cut:boost-push-relabel";
      break;
  }
  detail::finishResult(p, r);
  if (r.admissible) r.average = r.projectedAverage;
  return r;
}

SurfaceResult searchSurface(const FieldView& f, const SurfaceOptions& options) {
  return f.grid->rank() == 2 ? searchSurface2D(f, options) : searchSurface3D(f, options);
}

Decision decide3D(const FieldView& f, double sigmaN, const SurfaceOptions& options) {
  Decision d = decide(f, sigmaN, options);
  if (d.decided) return d;
  d.surface = searchSurface3D(f, options);
  d.decided = true;
  d.certificate = "exact-search";
  d.liquefied = d.surface->admissible && d.surface->average >= sigmaN;
  if (d.surface->admissible) d.lowerBound = d.upperBound = d.surface->average;
  return d;
}

SurfaceResult searchSurface3DExhaustive(const FieldView& f, const SurfaceOptions& options) {
  if (f.grid->rank() != 3) throw InputError("3D exhaustive search: the frame is 2D");
  SurfaceProblem p;
  detail::resolveProblem(f, options, p);
  const std::size_t nz = p.nz, nc = p.columns();
  if (std::pow(static_cast<double>(nz), static_cast<double>(nc)) > 2e7)
    throw InputError("3D exhaustive search: grid too large for enumeration");
  const auto nb = neighbours(p);
  std::vector<int> cur(nc), lowest;
  double best = kImpassable;
  auto visit = [&](auto&& self, std::size_t c) -> void {
    if (c == nc) {
      const double v = detail::projectedAverage(p, cur);
      if (v == kImpassable) return;
      if (v > best) {
        best = v;
        lowest = cur;
      } else if (v == best) {
        for (std::size_t q = 0; q < nc; ++q) lowest[q] = std::min(lowest[q], cur[q]);
      }
      return;
    }
    for (int z = 0; z < static_cast<int>(nz); ++z) {
      if (p.value[c * nz + static_cast<std::size_t>(z)] == kImpassable) continue;
      bool ok = true;
      for (const auto& e : nb[c])  // constraints towards columns already assigned
        if (e.q < c && std::abs(cur[e.q] - z) > e.k) ok = false;
      if (!ok) continue;
      cur[c] = z;
      self(self, c + 1);
    }
  };
  visit(visit, 0);
  SurfaceResult r;
  r.admissible = best != kImpassable;
  if (r.admissible) r.rows = lowest;
  r.objective = "projected";
  r.algorithm = "exhaustive";
  detail::finishResult(p, r);
  if (r.admissible) r.average = r.projectedAverage;
  return r;
}

}  // namespace liqcrit
