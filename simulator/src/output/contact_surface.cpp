// The weakest surface of the contact network (contact_surface.hpp): the exact search on the
// grains' net forces, and its two references (the pair-window programme and the enumeration).
#include "contact_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "surface_traction.hpp"

namespace liqcrit::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void checkFamily(const ContactSurfaceFamily& f) {
  if (f.columns == 0 || f.levels.empty() || !(f.dx > 0.0) || f.slope < 0) {
    throw std::invalid_argument(
        "contact surface: the family needs columns, levels, dx > 0, K >= 0");
  }
  for (std::size_t r = 1; r < f.levels.size(); ++r) {
    if (!(f.levels[r] > f.levels[r - 1]))
      throw std::invalid_argument("contact surface: the levels must increase");
  }
}

// Where a grain sits between the column centres, computed as surfaceHeight does, so that both
// paths put every grain on the same side: between columns a and (a + 1) mod n, at weight w.
struct Place {
  std::size_t a = 0;
  double w = 0.0;
};

Place place(double x, double dx, std::size_t n) {
  double u = x / dx - 0.5;
  u -= static_cast<double>(n) * std::floor(u / static_cast<double>(n));
  const double c = std::floor(u);
  return {static_cast<std::size_t>(c) % n, u - c};
}

// One touching pair's term: F_z on grain i, and each grain's offsets in its window of columns.
struct Term {
  std::size_t offI = 0, offJ = 0;  // the grain lies between window columns off and off + 1
  double wI = 0.0, wJ = 0.0, zI = 0.0, zJ = 0.0, fz = 0.0;
};

// The shortest run of consecutive columns (cyclic) that holds every element of `cols`: its first
// column and its length.
std::pair<std::size_t, std::size_t> coveringWindow(const std::size_t (&cols)[4], std::size_t n) {
  std::size_t bestStart = cols[0], bestLen = n + 1;
  for (std::size_t s : cols) {
    std::size_t len = 0;
    for (std::size_t e : cols) len = std::max(len, (e + n - s) % n + 1);
    if (len < bestLen || (len == bestLen && s < bestStart)) bestStart = s, bestLen = len;
  }
  return {bestStart, bestLen};
}

// Heights of a window code: t_0 B^(m-1) + sum_q (t_q - t_(q-1) + K) B^(m-1-q), B = 2K + 1.
// Returns false when a height leaves [0, levels).
bool decode(std::size_t code, std::size_t len, int k, std::size_t levels, int* out) {
  const auto b = static_cast<std::size_t>(2 * k + 1);
  for (std::size_t q = len; q-- > 1;) {  // the steps first, in place
    out[q] = static_cast<int>(code % b) - k;
    code /= b;
  }
  if (code >= levels) return false;
  out[0] = static_cast<int>(code);
  for (std::size_t q = 1; q < len; ++q) {
    out[q] += out[q - 1];
    if (out[q] < 0 || out[q] >= static_cast<int>(levels)) return false;
  }
  return true;
}

std::size_t encode(const int* h, std::size_t len, int k) {
  const auto b = static_cast<std::size_t>(2 * k + 1);
  std::size_t code = static_cast<std::size_t>(h[0]);
  for (std::size_t q = 1; q < len; ++q)
    code = code * b + static_cast<std::size_t>(h[q] - h[q - 1] + k);
  return code;
}

std::size_t power(std::size_t b, std::size_t e) {
  std::size_t r = 1;
  while (e-- > 0) r *= b;
  return r;
}

WeakestContactSurface finish(const ContactSurfaceFamily& f, const ContactForcesView& c,
                             std::vector<int> rows, int window) {
  WeakestContactSurface out;
  out.window = window;
  if (rows.empty()) {
    out.normal = kInf;
    return out;
  }
  SurfaceLine line{f.dx, std::vector<double>(f.columns), true};
  for (std::size_t col = 0; col < f.columns; ++col) line.h[col] = f.levels[rows[col]];
  const ContactTraction t = contactTraction(line, c);
  out.normal = t.normal;
  out.pairs = t.pairs;
  out.rows = std::move(rows);
  return out;
}

}  // namespace

WeakestContactSurface weakestContactSurfaceByEnumeration(const ContactSurfaceFamily& f,
                                                         const ContactForcesView& c) {
  checkFamily(f);
  const std::size_t n = f.columns, nz = f.levels.size();
  const auto b = static_cast<std::size_t>(2 * f.slope + 1);
  double surfaces = static_cast<double>(nz);
  for (std::size_t col = 1; col < n; ++col) surfaces *= static_cast<double>(std::min(b, nz));
  if (surfaces > 1e6)
    throw std::invalid_argument("contact surface enumeration: over 10^6 surfaces");
  std::vector<int> h(n, 0), best;
  double bestValue = kInf;
  SurfaceLine line{f.dx, std::vector<double>(n), true};
  // Odometer over the first height and the steps; infeasible surfaces are skipped.
  std::vector<int> step(n, -f.slope);
  for (std::size_t first = 0; first < nz; ++first) {
    std::fill(step.begin(), step.end(), -f.slope);
    while (true) {
      h[0] = static_cast<int>(first);
      bool ok = true;
      for (std::size_t col = 1; col < n && ok; ++col) {
        h[col] = h[col - 1] + step[col];
        ok = h[col] >= 0 && h[col] < static_cast<int>(nz);
      }
      ok = ok && std::abs(h[0] - h[n - 1]) <= f.slope;
      if (ok) {
        for (std::size_t col = 0; col < n; ++col) line.h[col] = f.levels[h[col]];
        const double v = contactTraction(line, c).normal;
        if (v < bestValue) bestValue = v, best = h;
      }
      std::size_t q = n;
      while (q-- > 1) {
        if (++step[q] <= f.slope) break;
        step[q] = -f.slope;
      }
      if (q == 0) break;
    }
  }
  return finish(f, c, best, 0);
}

WeakestContactSurface weakestContactSurfaceByPairWindows(const ContactSurfaceFamily& f,
                                                         const ContactForcesView& c) {
  checkFamily(f);
  const std::size_t n = f.columns, nz = f.levels.size();
  const int k = f.slope;
  const auto b = static_cast<std::size_t>(2 * k + 1);

  // The pairs' terms, grouped by the first column of their window; m is the longest window.
  std::vector<Place> at(c.grains);
  for (std::size_t g = 0; g < c.grains; ++g) at[g] = place(c.x[g], f.dx, n);
  struct Pending {
    std::size_t pair, start;
  };
  std::vector<Pending> pending;
  std::size_t m = 2;
  for (std::size_t p = 0; p < c.pairs; ++p) {
    if (c.fz[p] == 0.0) continue;
    const Place& pi = at[c.i[p]];
    const Place& pj = at[c.j[p]];
    const std::size_t cols[4] = {pi.a, (pi.a + 1) % n, pj.a, (pj.a + 1) % n};
    const auto [start, len] = coveringWindow(cols, n);
    m = std::max(m, len);
    pending.push_back({p, start});
  }
  if (n < 2 * m - 2 || m > n) return weakestContactSurfaceByEnumeration(f, c);
  const std::size_t windows = nz * power(b, m - 1), states = nz * power(b, m - 2);
  const double work = static_cast<double>(states) * static_cast<double>(states) *
                      static_cast<double>(b) * static_cast<double>(n);
  if (work > 1e10) {
    throw std::invalid_argument(
        "contact surface: the exact search would take over 10^10 steps (K = " + std::to_string(k) +
        ", pairs spanning " + std::to_string(m) + " columns)");
  }
  std::vector<std::vector<Term>> terms(n);
  double extent = 0.0, scale = 0.0;  // the tallest pair (m); sum of |F_z| (N/m)
  for (const Pending& q : pending) {
    const Place& pi = at[c.i[q.pair]];
    const Place& pj = at[c.j[q.pair]];
    const double zi = c.z[c.i[q.pair]], zj = c.z[c.j[q.pair]];
    terms[q.start].push_back(
        {(pi.a + n - q.start) % n, (pj.a + n - q.start) % n, pi.w, pj.w, zi, zj, c.fz[q.pair]});
    extent = std::max(extent, std::abs(zi - zj));
    scale += std::abs(c.fz[q.pair]);
  }
  // Sorted by their lower grain, so that a window's surfaces scan only the pairs whose heights
  // overlap the levels they pass through.
  const auto lower = [](const Term& t) { return std::min(t.zI, t.zJ); };
  for (auto& list : terms) {
    std::stable_sort(list.begin(), list.end(),
                     [&](const Term& x, const Term& y) { return lower(x) < lower(y); });
  }
  // Widens the scanned band so that rounding in the interpolated heights cannot leave out a pair
  // the exact test counts (the scan only decides which pairs are tested).
  const double slack = 1e-9 * (std::abs(f.levels.front()) + std::abs(f.levels.back()) + extent);

  // The windows: feasibility, the state they lead to, and each column's cost (sum of F_z on the
  // upper block from its pairs).
  std::vector<char> feasible(windows, 0);
  std::vector<std::size_t> next(windows, 0);
  std::vector<int> heights(windows * m, 0);
  for (std::size_t w = 0; w < windows; ++w) {
    int* h = heights.data() + w * m;
    feasible[w] = decode(w, m, k, nz, h) ? 1 : 0;
    if (feasible[w]) next[w] = encode(h + 1, m - 1, k);
  }
  std::vector<double> cost(n * windows, 0.0);
  for (std::size_t s = 0; s < n; ++s) {
    const std::vector<Term>& list = terms[s];
    for (std::size_t w = 0; w < windows; ++w) {
      if (!feasible[w]) continue;
      const int* h = heights.data() + w * m;
      const auto [lo, hi] = std::minmax_element(h, h + m);
      const double bandLow = f.levels[*lo] - extent - slack, bandHigh = f.levels[*hi] + slack;
      auto t = std::lower_bound(list.begin(), list.end(), bandLow,
                                [&](const Term& x, double z) { return lower(x) < z; });
      double sum = 0.0;
      for (; t != list.end() && lower(*t) <= bandHigh; ++t) {
        const double hI = (1.0 - t->wI) * f.levels[h[t->offI]] + t->wI * f.levels[h[t->offI + 1]];
        const double hJ = (1.0 - t->wJ) * f.levels[h[t->offJ]] + t->wJ * f.levels[h[t->offJ + 1]];
        const bool ai = t->zI > hI, aj = t->zJ > hJ;
        if (ai != aj) sum += ai ? t->fz : -t->fz;
      }
      cost[s * windows + w] = sum;
    }
  }

  // The cost of the windows that wrap across x = 0, for the last m - 1 heights `tail` followed by
  // the first m - 1; +inf when the closing step from h(Nx - 1) to h(0) exceeds K.
  const auto wrapCost = [&](std::vector<int>& tail) {
    if (std::abs(tail[m - 2] - tail[m - 1]) > k) return kInf;
    double v = 0.0;
    for (std::size_t q = 0; q + 1 < m; ++q) {  // windows starting at Nx - m + 1 + q
      v += cost[(n - m + 1 + q) * windows + encode(tail.data() + q, m, k)];
    }
    return v;
  };

  // A lower bound for each start (the first m - 1 heights): the best path from it with a free
  // end (one backward pass for all starts) plus its cheapest wrap over every end. The exact
  // programme then runs for the starts in increasing bound, until the bound reaches the best.
  std::vector<double> ahead(states, 0.0), behind(states);
  for (std::size_t col = n - 1; col-- > m - 2;) {
    std::fill(behind.begin(), behind.end(), kInf);
    const double* cs = cost.data() + (col + 1 - (m - 1)) * windows;
    for (std::size_t st = 0; st < states; ++st) {
      for (std::size_t d = 0; d < b; ++d) {
        const std::size_t w = st * b + d;
        if (!feasible[w]) continue;
        behind[st] = std::min(behind[st], cs[w] + ahead[next[w]]);
      }
    }
    ahead.swap(behind);
  }
  std::vector<int> start(m - 1), tail(2 * m - 2), best;
  std::vector<std::pair<double, std::size_t>> order;
  // Each state's heights, decoded once.
  std::vector<char> endFeasible(states, 0);
  std::vector<int> stateHeights(states * (m - 1), 0);
  for (std::size_t st = 0; st < states; ++st) {
    endFeasible[st] = decode(st, m - 1, k, nz, stateHeights.data() + st * (m - 1)) ? 1 : 0;
  }
  const auto heightsOf = [&](std::size_t st) { return stateHeights.data() + st * (m - 1); };
  for (std::size_t s0 = 0; s0 < states; ++s0) {
    if (!endFeasible[s0] || ahead[s0] == kInf) continue;
    std::copy(heightsOf(s0), heightsOf(s0) + (m - 1),
              tail.begin() + static_cast<std::ptrdiff_t>(m - 1));
    double wrap = kInf;
    for (std::size_t st = 0; st < states; ++st) {
      if (!endFeasible[st]) continue;
      std::copy(heightsOf(st), heightsOf(st) + (m - 1), tail.begin());
      wrap = std::min(wrap, wrapCost(tail));
    }
    if (wrap < kInf) order.emplace_back(ahead[s0] + wrap, s0);
  }
  std::sort(order.begin(), order.end());
  const double tolerance = 1e-12 * scale;  // rounding between the bound's sums and the path's

  // Around the cycle: the first m - 1 heights fixed, the last m - 1 as the state.
  std::vector<double> cur(states), nxt(states);
  std::vector<std::size_t> back(n * states, 0);
  double bestValue = kInf;
  for (const auto& [bound, s0] : order) {
    if (bound > bestValue + tolerance) break;
    std::copy(heightsOf(s0), heightsOf(s0) + (m - 1), start.begin());
    std::fill(cur.begin(), cur.end(), kInf);
    cur[s0] = 0.0;
    for (std::size_t col = m - 1; col < n; ++col) {
      std::fill(nxt.begin(), nxt.end(), kInf);
      const double* cs = cost.data() + (col - (m - 1)) * windows;
      for (std::size_t st = 0; st < states; ++st) {
        if (cur[st] == kInf) continue;
        for (std::size_t d = 0; d < b; ++d) {
          const std::size_t w = st * b + d;
          if (!feasible[w]) continue;
          const double v = cur[st] + cs[w];
          if (v < nxt[next[w]]) {
            nxt[next[w]] = v;
            back[col * states + next[w]] = st;
          }
        }
      }
      cur.swap(nxt);
    }
    for (std::size_t st = 0; st < states; ++st) {
      if (cur[st] == kInf) continue;
      std::copy(heightsOf(st), heightsOf(st) + (m - 1), tail.begin());
      std::copy(start.begin(), start.end(), tail.begin() + static_cast<std::ptrdiff_t>(m - 1));
      const double v = cur[st] + wrapCost(tail);
      if (!(v < bestValue)) continue;
      bestValue = v;
      best.assign(n, 0);
      std::size_t state = st;
      for (std::size_t col = n; col-- > m - 1;) {
        best[col] = heightsOf(state)[m - 2];
        if (col > m - 1) state = back[col * states + state];
      }
      for (std::size_t q = 0; q + 1 < m; ++q) best[q] = start[q];
    }
  }
  return finish(f, c, best, static_cast<int>(m));
}

WeakestContactSurface weakestContactSurface(const ContactSurfaceFamily& f,
                                            const ContactForcesView& c) {
  checkFamily(f);
  const std::size_t n = f.columns, nz = f.levels.size();
  const int k = f.slope, levels = static_cast<int>(nz);
  const auto b = static_cast<std::size_t>(2 * k + 1);

  // The net contact F_z on each grain: sum over pairs of F_z(A_i - A_j) = sum over grains of
  // F_g A_g, A = 1 above the surface.
  std::vector<double> net(c.grains, 0.0);
  for (std::size_t p = 0; p < c.pairs; ++p) {
    net[c.i[p]] += c.fz[p];
    net[c.j[p]] -= c.fz[p];
  }
  // The cost of edge e (columns e and e + 1 mod Nx) at heights (h, h + s): the net force of the
  // grains between those columns that lie above the line joining the two levels. Stored at
  // cost[(e b + s + K) (Nz + 1) + h]; first as buckets (each grain at the first h that puts it
  // below), then summed from the top: the predicate z > H(h) is true up to a cut, because H(h)
  // increases with h (rounding keeps it monotone: H is a sum of products with weights >= 0).
  const std::size_t stride = nz + 1;
  std::vector<double> cost(n * b * stride, 0.0);
  const double* level = f.levels.data();
  for (std::size_t g = 0; g < c.grains; ++g) {
    if (net[g] == 0.0) continue;
    const Place at = place(c.x[g], f.dx, n);
    const double z = c.z[g], w = at.w;
    for (int s = -k; s <= k; ++s) {
      int lo = std::max(0, -s), hi = std::min(levels, levels - s);
      if (lo >= hi) continue;
      while (lo < hi) {  // the first h in [lo, hi) with the grain not above (as surfaceHeight)
        const int mid = lo + (hi - lo) / 2;
        if (z > (1.0 - w) * level[mid] + w * level[mid + s]) {
          lo = mid + 1;
        } else {
          hi = mid;
        }
      }
      cost[(at.a * b + static_cast<std::size_t>(s + k)) * stride + static_cast<std::size_t>(lo)] +=
          net[g];
    }
  }
  for (std::size_t e = 0; e < n * b; ++e) {  // cost(h) = sum of the buckets above h
    double* row = cost.data() + e * stride;
    double acc = 0.0;
    for (std::size_t h = stride; h-- > 0;) {
      const double v = row[h];
      row[h] = acc;
      acc += v;
    }
  }
  const auto edge = [&](std::size_t e, int from, int to) {
    return cost[(e * b + static_cast<std::size_t>(to - from + k)) * stride +
                static_cast<std::size_t>(from)];
  };

  std::vector<int> best;
  double bestValue = kInf;
  if (n == 1) {  // one column: the grains' line joins the column to itself
    for (int h = 0; h < levels; ++h) {
      const double v = edge(0, h, h);
      if (v < bestValue) bestValue = v, best.assign(1, h);
    }
    return finish(f, c, best, 2);
  }
  // A lower bound for each first height h0: the cycle opened at x = 0 (the closing edge ends at
  // any admissible height instead of h0), one backward pass for all h0. The exact programme then
  // runs for the first heights in increasing bound until the bound passes the best.
  const auto admissible = [&](int h, auto&& visit) {
    for (int t = std::max(0, h - k); t <= std::min(levels - 1, h + k); ++t) visit(t);
  };
  std::vector<double> ahead(nz), behind(nz);
  for (int h = 0; h < levels; ++h) {
    double v = kInf;
    admissible(h, [&](int t) { v = std::min(v, edge(n - 1, h, t)); });
    ahead[static_cast<std::size_t>(h)] = v;
  }
  for (std::size_t e = n - 1; e-- > 1;) {
    for (int h = 0; h < levels; ++h) {
      double v = kInf;
      admissible(
          h, [&](int t) { v = std::min(v, edge(e, h, t) + ahead[static_cast<std::size_t>(t)]); });
      behind[static_cast<std::size_t>(h)] = v;
    }
    ahead.swap(behind);
  }
  std::vector<std::pair<double, int>> order;
  double scale = 0.0;  // sum of |net F_z|: bounds every partial sum of edge costs
  for (double v : net) scale += std::abs(v);
  for (int h0 = 0; h0 < levels; ++h0) {
    double v = kInf;
    admissible(
        h0, [&](int t) { v = std::min(v, edge(0, h0, t) + ahead[static_cast<std::size_t>(t)]); });
    order.emplace_back(v, h0);
  }
  std::sort(order.begin(), order.end());
  // The bound and the path add the same costs in another order: a start is left out only when
  // its bound exceeds the best by more than that rounding can explain.
  const double tolerance = 1e-9 * scale;

  // Around the cycle for each first height h0: the state is the height of the current column;
  // back[col Nz + h] is the best height of column col - 1 on the way to h at col.
  std::vector<double> cur(nz), nxt(nz);
  std::vector<int> back(n * nz, 0);
  for (const auto& start : order) {
    // Plain names, not a structured binding: the lambdas below capture h0 (C++17 forbids
    // capturing a binding, which clang enforces).
    const double bound = start.first;
    const int h0 = start.second;
    if (bound > bestValue + tolerance) break;
    std::fill(cur.begin(), cur.end(), kInf);
    admissible(h0, [&](int t) { cur[static_cast<std::size_t>(t)] = edge(0, h0, t); });
    for (std::size_t e = 1; e + 1 < n; ++e) {
      std::fill(nxt.begin(), nxt.end(), kInf);
      int* bk = back.data() + (e + 1) * nz;
      for (int h = 0; h < levels; ++h) {
        const double from = cur[static_cast<std::size_t>(h)];
        if (from == kInf) continue;
        admissible(h, [&](int t) {
          const double v = from + edge(e, h, t);
          if (v < nxt[static_cast<std::size_t>(t)]) {
            nxt[static_cast<std::size_t>(t)] = v;
            bk[t] = h;
          }
        });
      }
      cur.swap(nxt);
    }
    admissible(h0, [&](int h) {
      if (cur[static_cast<std::size_t>(h)] == kInf) return;
      const double v = cur[static_cast<std::size_t>(h)] + edge(n - 1, h, h0);
      if (!(v < bestValue)) return;
      bestValue = v;
      best.assign(n, 0);
      best[0] = h0;
      best[n - 1] = h;
      for (std::size_t col = n - 1; col > 1; --col) best[col - 1] = back[col * nz + best[col]];
    });
  }
  return finish(f, c, best, 2);
}

}  // namespace liqcrit::sim
