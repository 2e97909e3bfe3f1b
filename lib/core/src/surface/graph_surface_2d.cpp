// Exact 2D graph surfaces: maximise sum_i P(f(i), i) over K-Lipschitz rows f, closing across the
// periodic x boundary (|f(0) - f(Nx-1)| <= K) or running wall to wall.
//
// Periodic (projected): divide and conquer over the start row s = f(0). Optimal closed surfaces
// of a per-cell objective form a lattice (pointwise min/max of two admissible surfaces are
// admissible and S(min) + S(max) = S(f) + S(g)). Hence, if A is the lowest optimal surface for a
// start a < s and B an optimal surface for a start b > s, the lowest optimal surface for s lies
// pointwise in [A, B]: min(L_s, A) starts at a so S(min) <= S(A), forcing max(L_s, A) optimal for
// s and min(L_s, A) = A by A's lowestness; symmetrically min(L_s, B) is optimal for s and is L_s.
// Solving the middle start inside the band [A, B] and recursing gives O(K Nx Nz log Nz).
// Starts with no admissible surface keep their parent's band (correct, only less narrow).
// Wall to wall: one DP with free start and end, O(K Nx Nz).
// Arc length: Dinkelbach's parametric search; each step maximises the pairwise objective
// sum_seg L_seg ((P_a + P_b)/2 - lambda) exactly with one DP per start row (divide and conquer is
// not exact there: the pairwise arc-length term is not Monge).
//
// Ties: every DP keeps the lowest predecessor row and the lowest end row among equal values, and
// among starts the lowest start row wins; with the band argument above this returns the lowest
// optimal surface (exactly so when sums are exact).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "liqcrit/error.hpp"
#include "liqcrit/surface_detail.hpp"

namespace liqcrit {

namespace {

using detail::kImpassable;
using detail::SurfaceProblem;

// One DP column: cur[z] = v[z rs] + max_{|d| <= K} prev[z + d], keeping the lowest argmax d.
// KC >= 0 fixes K at compile time (unrolled); KC = -1 reads it from k. Contig: rs == 1 (the
// column-major copy); otherwise the column is read with stride rs (the frame in place).
template <int KC, bool Contig>
inline void stepColumn(const double* prev, const double* v, std::size_t rs, double* cur,
                       std::int16_t* bp, int l, int h, int k) {
  const int kk = KC >= 0 ? KC : k;
  for (int z = l; z <= h; ++z) {
    double m = prev[z - kk];
    int d = -kk;
    for (int dd = -kk + 1; dd <= kk; ++dd) {
      const double c = prev[z + dd];
      if (c > m) {
        m = c;
        d = dd;
      }
    }
    cur[z] = v[Contig ? static_cast<std::size_t>(z) : static_cast<std::size_t>(z) * rs] + m;
    bp[z] = static_cast<std::int16_t>(d);
  }
}

// One column-banded DP. Band rows [lo[i], hi[i]] per column (K-Lipschitz bounds).
struct BandDP {
  std::vector<std::size_t> off;
  std::vector<std::int16_t> back;
  std::vector<double> a, b;  // rolling columns, row r at index r + pad
  int pad = 0;

  void prepare(std::size_t nz, int k) {
    pad = 2 * k + 1;
    const std::size_t n = nz + 2 * static_cast<std::size_t>(pad);
    if (a.size() < n) {
      a.assign(n, kImpassable);
      b.assign(n, kImpassable);
    }
  }

  // start < 0: free start (every row of column 0). close: end within K of start (periodic).
  // Returns the best value (kImpassable when none) and writes the surface into out. Cell (row
  // z, column i) is val[i cs + z rs].
  double run(const double* val, std::size_t cs, std::size_t rs, std::size_t nz, std::size_t nx,
             int k, int start, bool close, const int* lo, const int* hi, int* out) {
    return rs == 1 ? runStrided<true>(val, cs, rs, nz, nx, k, start, close, lo, hi, out)
                   : runStrided<false>(val, cs, rs, nz, nx, k, start, close, lo, hi, out);
  }
  double run(const SurfaceProblem& p, int start, bool close, const int* lo, const int* hi,
             int* out) {
    return run(p.data, p.colStride, p.rowStride, p.nz, p.nx, p.kxEff, start, close, lo, hi, out);
  }

  template <bool Contig>
  double runStrided(const double* val, std::size_t cs, std::size_t rs, std::size_t nz,
                    std::size_t nx, int k, int start, bool close, const int* lo, const int* hi,
                    int* out) {
    prepare(nz, k);
    off.resize(nx + 1);
    off[0] = 0;
    for (std::size_t i = 0; i < nx; ++i)
      off[i + 1] = off[i] + static_cast<std::size_t>(hi[i] - lo[i] + 1);
    if (back.size() < off[nx]) back.resize(off[nx]);

    double* prev = a.data() + pad;
    double* cur = b.data() + pad;
    auto padColumn = [&](double* col, int l, int h) {
      for (int r = std::max(l - 2 * k - 1, -pad); r < l; ++r) col[r] = kImpassable;
      const int limit = std::min(h + 2 * k + 1, static_cast<int>(nz) + pad - 1);
      for (int r = h + 1; r <= limit; ++r) col[r] = kImpassable;
    };
    // Column 0.
    for (int r = lo[0]; r <= hi[0]; ++r)
      prev[r] = (start < 0 || r == start) ? val[static_cast<std::size_t>(r) * rs] : kImpassable;
    padColumn(prev, lo[0], hi[0]);

    for (std::size_t i = 1; i < nx; ++i) {
      const double* v = val + i * cs;
      std::int16_t* bp = back.data() + off[i] - static_cast<std::size_t>(lo[i]);
      const int l = lo[i], h = hi[i];
      switch (k) {
        case 0:
          stepColumn<0, Contig>(prev, v, rs, cur, bp, l, h, 0);
          break;
        case 1:
          stepColumn<1, Contig>(prev, v, rs, cur, bp, l, h, 1);
          break;
        case 2:
          stepColumn<2, Contig>(prev, v, rs, cur, bp, l, h, 2);
          break;
        case 3:
          stepColumn<3, Contig>(prev, v, rs, cur, bp, l, h, 3);
          break;
        case 4:
          stepColumn<4, Contig>(prev, v, rs, cur, bp, l, h, 4);
          break;
        default:
          stepColumn<-1, Contig>(prev, v, rs, cur, bp, l, h, k);
          break;
      }
      padColumn(cur, l, h);
      std::swap(prev, cur);
    }
    // End row.
    int eLo = lo[nx - 1], eHi = hi[nx - 1];
    if (close) {
      if (nx == 1) {
        eLo = eHi = start;
      } else {
        eLo = std::max(eLo, start - k);
        eHi = std::min(eHi, start + k);
      }
    }
    double best = kImpassable;
    int end = -1;
    for (int r = eLo; r <= eHi; ++r) {
      if (prev[r] > best) {
        best = prev[r];
        end = r;
      }
    }
    if (end < 0) return kImpassable;
    out[nx - 1] = end;
    for (std::size_t i = nx - 1; i >= 1; --i) {
      const std::size_t cell = off[i] + static_cast<std::size_t>(out[i] - lo[i]);
      out[i - 1] = out[i] + back[cell];
    }
    return best;
  }
};

// Arc-length step weights: L(d) = sqrt(dx^2 + (dz d)^2).
std::vector<double> segmentLengths(const SurfaceProblem& p, int k) {
  std::vector<double> len(static_cast<std::size_t>(k) + 1);
  for (int d = 0; d <= k; ++d) len[static_cast<std::size_t>(d)] = std::hypot(p.dx, p.dz * d);
  return len;
}

// The arc-length search's per-start DPs make it quadratic in the row count: beyond this many cell
// steps per Dinkelbach iteration (about 10 s on one core) it is refused with a message.
constexpr double kArcWorkLimit = 4e9;

// Arc-length (trapezoid) average of one surface; NaN-free, kImpassable through impassable cells.
double arcAverage(const SurfaceProblem& p, const std::vector<int>& rows) {
  const std::size_t nx = p.nx, nz = p.nz;
  auto at = [&](std::size_t i) { return p.value[i * nz + static_cast<std::size_t>(rows[i])]; };
  if (nx == 1) return at(0);
  double num = 0.0, den = 0.0;
  const std::size_t segs = p.periodicX ? nx : nx - 1;
  for (std::size_t s = 0; s < segs; ++s) {
    const std::size_t t = (s + 1) % nx;
    const double len = std::hypot(p.dx, p.dz * (rows[t] - rows[s]));
    num += len * 0.5 * (at(s) + at(t));
    den += len;
  }
  return num / den;
}

// max over surfaces of sum_seg L_seg ((P_a + P_b)/2 - lambda): one DP per start row when
// periodic, one free DP otherwise. Ties: lowest predecessor, lowest end, lowest start.
double arcParametric(const SurfaceProblem& p, double lambda, std::vector<int>& rows,
                     std::vector<double>& va, std::vector<double>& vb, std::vector<int>& back) {
  const std::size_t nx = p.nx, nz = p.nz;
  const int k = p.kxEff;
  const std::vector<double> len = segmentLengths(p, k);
  back.assign(nx * nz, 0);
  va.assign(nz, kImpassable);
  vb.assign(nz, kImpassable);
  double best = kImpassable;
  std::vector<int> path(nx);
  auto step = [&](std::size_t i, int a, int b) {  // weight of the segment (i, a) -> (i + 1, b)
    const std::size_t t = (i + 1) % nx;
    const double pa = p.value[i * nz + static_cast<std::size_t>(a)];
    const double pb = p.value[t * nz + static_cast<std::size_t>(b)];
    return len[static_cast<std::size_t>(std::abs(b - a))] * (0.5 * (pa + pb) - lambda);
  };
  const int starts = p.periodicX ? static_cast<int>(nz) : 1;
  for (int s = 0; s < starts; ++s) {
    for (std::size_t r = 0; r < nz; ++r) {
      const bool allowed = !p.periodicX || static_cast<int>(r) == s;
      va[r] = (allowed && p.value[r] != kImpassable) ? 0.0 : kImpassable;
    }
    for (std::size_t i = 1; i < nx; ++i) {
      for (int z = 0; z < static_cast<int>(nz); ++z) {
        double m = kImpassable;
        int arg = -1;
        for (int a = std::max(0, z - k); a <= std::min(static_cast<int>(nz) - 1, z + k); ++a) {
          if (va[static_cast<std::size_t>(a)] == kImpassable) continue;
          const double v = va[static_cast<std::size_t>(a)] + step(i - 1, a, z);
          if (v > m) {
            m = v;
            arg = a;
          }
        }
        vb[static_cast<std::size_t>(z)] = m;
        back[i * nz + static_cast<std::size_t>(z)] = arg;
      }
      std::swap(va, vb);
    }
    // End (and the closing segment back to column 0, row s).
    double sBest = kImpassable;
    int end = -1;
    for (int e = 0; e < static_cast<int>(nz); ++e) {
      if (va[static_cast<std::size_t>(e)] == kImpassable) continue;
      double v = va[static_cast<std::size_t>(e)];
      if (p.periodicX) {
        if (std::abs(e - s) > k || (nx == 1 && e != s)) continue;
        v += step(nx - 1, e, s);
      }
      if (v > sBest) {
        sBest = v;
        end = e;
      }
    }
    if (end < 0 || !(sBest > best)) continue;
    best = sBest;
    path[nx - 1] = end;
    for (std::size_t i = nx - 1; i >= 1; --i)
      path[i - 1] = back[i * nz + static_cast<std::size_t>(path[i])];
    rows = path;
  }
  return best;
}

// Dinkelbach iterations for the arc-length optimum from the admissible surface r.rows: the
// parametric optimum at lambda = its average, until the average stops rising (at most 200);
// r.rows ends as the best surface, r.iterations counts the parametric DPs.
void dinkelbach(const SurfaceProblem& p, SurfaceResult& r, std::vector<double>& va,
                std::vector<double>& vb, std::vector<int>& back) {
  double lambda = arcAverage(p, r.rows);
  std::vector<int> rows;
  for (int it = 0; it < 200; ++it) {
    rows.clear();
    arcParametric(p, lambda, rows, va, vb, back);
    ++r.iterations;
    if (rows.size() != p.nx) break;  // no surface beats -inf: keep the start surface
    const double ratio = arcAverage(p, rows);
    if (!(ratio > lambda)) break;
    lambda = ratio;
    r.rows = rows;
  }
}

}  // namespace

struct GraphSurfaceSearch2D::Workspace {
  SurfaceProblem prob;
  std::size_t runs = 0;  // frames searched with this workspace
  BandDP dp;
  std::vector<int> wallLow, wallHigh;
  std::vector<std::vector<int>> pool;  // one surface per recursion depth
  std::vector<int> bestRows;
  double bestValue = kImpassable;
  int bestStart = -1;
  // arc length buffers
  std::vector<double> va, vb;
  std::vector<int> back;

  void consider(double value, int start, const std::vector<int>& rows) {
    if (value == kImpassable) return;
    if (value > bestValue || (value == bestValue && start < bestStart)) {
      bestValue = value;
      bestStart = start;
      bestRows = rows;
    }
  }

  // Upper bounds per start row s on the best closed surface starting at s (both relaxations
  // drop the closure): ubEnd(s) = best surface from any start ending within K of s (forward DP),
  // ubStart(s) = best surface from s ending anywhere (backward DP). Rounded addition is monotone,
  // so the forward bound holds exactly for left-to-right sums; the backward one sums right to
  // left and gets a rigorous rounding margin 2 Nx eps sum|P| before it is trusted.
  std::vector<double> ub, fa, fb;
  void upperBounds() {
    if (prob.rowStride == 1)
      upperBoundsStrided<true>();
    else
      upperBoundsStrided<false>();
  }
  template <bool Contig>
  void upperBoundsStrided() {
    const SurfaceProblem& p = prob;
    const std::size_t nz = p.nz, nx = p.nx, rs = p.rowStride;
    const int k = p.kxEff;
    ub.assign(nz, kImpassable);
    const double maxAbs = p.maxAbs;
    // fa/fb hold rows at index r + k, with k cells of kImpassable padding on either side.
    fa.assign(nz + 2 * static_cast<std::size_t>(k), kImpassable);
    fb.assign(nz + 2 * static_cast<std::size_t>(k), kImpassable);
    auto sweep = [&](bool forward) {
      const std::size_t first = forward ? 0 : nx - 1;
      for (std::size_t z = 0; z < nz; ++z) fa[z + static_cast<std::size_t>(k)] = p.at(first, z);
      for (std::size_t step = 1; step < nx; ++step) {
        const double* v = p.data + (forward ? step : nx - 1 - step) * p.colStride;
        const double* a = fa.data() + k;
        double* b = fb.data() + k;
        // Signed indices: a[z - d] reads the padding below row 0 (an unsigned z - d would wrap).
        const auto n = static_cast<std::ptrdiff_t>(nz);
        const auto at = [&](std::ptrdiff_t z) {
          return v[Contig ? static_cast<std::size_t>(z) : static_cast<std::size_t>(z) * rs];
        };
        if (k == 1) {
          for (std::ptrdiff_t z = 0; z < n; ++z)
            b[z] = at(z) + std::max(std::max(a[z - 1], a[z]), a[z + 1]);
        } else {
          for (std::ptrdiff_t z = 0; z < n; ++z) {
            double m = a[z];
            for (int d = 1; d <= k; ++d) m = std::max(m, std::max(a[z - d], a[z + d]));
            b[z] = at(z) + m;
          }
        }
        std::swap(fa, fb);
      }
    };
    sweep(true);
    for (int s = 0; s < static_cast<int>(nz); ++s) {
      double m = kImpassable;
      const int l = std::max(0, s - k), h = std::min(static_cast<int>(nz) - 1, s + k);
      if (nx == 1) {
        m = fa[static_cast<std::size_t>(s + k)];
      } else {
        for (int r = l; r <= h; ++r) m = std::max(m, fa[static_cast<std::size_t>(r + k)]);
      }
      ub[static_cast<std::size_t>(s)] = m;
    }
    sweep(false);
    const double margin =
        2.0 * static_cast<double>(nx) * 2.3e-16 * static_cast<double>(nx) * maxAbs;
    for (std::size_t s = 0; s < nz; ++s) {
      const double backward = fa[s + static_cast<std::size_t>(k)];
      ub[s] = std::min(ub[s], backward == kImpassable ? kImpassable : backward + margin);
    }
  }
  // No start in (lo, hi) can beat (or tie lower than) the incumbent.
  bool pruned(int lo, int hi) const {
    for (int s = lo + 1; s < hi; ++s) {
      const double u = ub[static_cast<std::size_t>(s)];
      if (u > bestValue || (u == bestValue && s < bestStart)) return false;
      if (u != kImpassable && bestStart < 0) return false;
    }
    return true;
  }

  // Optimal surfaces for every start row in (lo, hi), inside the band [A, B]; subtrees whose
  // upper bounds cannot reach the incumbent are skipped.
  void divide(int lo, int hi, const int* A, const int* B, std::size_t depth) {
    if (hi - lo <= 1) return;
    if (pruned(lo, hi)) return;
    const int mid = lo + (hi - lo) / 2;
    if (pool.size() <= depth) pool.resize(depth + 1);
    std::vector<int>& path = pool[depth];
    path.resize(prob.nx);
    const double v = dp.run(prob, mid, true, A, B, path.data());
    const bool ok = v != kImpassable;
    if (ok) consider(v, mid, path);
    const int* midPath = ok ? path.data() : nullptr;
    divide(lo, mid, A, ok ? midPath : B, depth + 1);
    divide(mid, hi, ok ? midPath : A, B, depth + 1);
  }
};

GraphSurfaceSearch2D::GraphSurfaceSearch2D(SurfaceOptions options)
    : options_(std::move(options)), ws_(std::make_unique<Workspace>()) {
  options_.validate();
}
GraphSurfaceSearch2D::~GraphSurfaceSearch2D() = default;
GraphSurfaceSearch2D::GraphSurfaceSearch2D(GraphSurfaceSearch2D&&) noexcept = default;
GraphSurfaceSearch2D& GraphSurfaceSearch2D::operator=(GraphSurfaceSearch2D&&) noexcept = default;

namespace {

// Projected optimum, fast: divide and conquer (periodic) or one free DP (wall to wall).
void projectedFast(GraphSurfaceSearch2D::Workspace& w, SurfaceResult& r) {
  SurfaceProblem& p = w.prob;
  const std::size_t nx = p.nx;
  w.wallLow.assign(nx, 0);
  w.wallHigh.assign(nx, static_cast<int>(p.nz) - 1);
  w.bestValue = kImpassable;
  w.bestStart = -1;
  if (p.periodicX) {
    // The start with the best upper bound first (a strong incumbent for pruning), on the full
    // band; then divide and conquer on both sides of it.
    w.upperBounds();
    const int nz = static_cast<int>(p.nz);
    const int first = static_cast<int>(std::max_element(w.ub.begin(), w.ub.end()) - w.ub.begin());
    if (w.ub[static_cast<std::size_t>(first)] != kImpassable) {
      if (w.pool.empty()) w.pool.resize(1);
      std::vector<int>& path = w.pool[0];
      path.resize(nx);
      const double v = w.dp.run(p, first, true, w.wallLow.data(), w.wallHigh.data(), path.data());
      const bool ok = v != kImpassable;
      if (ok) w.consider(v, first, path);
      const int* mid = ok ? path.data() : nullptr;
      w.divide(-1, first, w.wallLow.data(), ok ? mid : w.wallHigh.data(), 1);
      w.divide(first, nz, ok ? mid : w.wallLow.data(), w.wallHigh.data(), 1);
    }
    r.algorithm = "divide-and-conquer";
  } else {
    w.bestRows.resize(nx);
    w.bestValue = w.dp.run(p, -1, false, w.wallLow.data(), w.wallHigh.data(), w.bestRows.data());
    r.algorithm = "free-dp";
  }
  r.admissible = w.bestValue != kImpassable;
  if (r.admissible) r.rows = w.bestRows;
}

void arcLength(GraphSurfaceSearch2D::Workspace& w, SurfaceResult& r) {
  projectedFast(w, r);  // a feasible start for Dinkelbach (and admissibility)
  if (!r.admissible) return;
  const SurfaceProblem& p = w.prob;
  r.algorithm = "dinkelbach+per-start-dp";
  // One column: the arc-length average is the cell value itself, so the projected optimum is it.
  if (p.nx == 1) return;
  // Each Dinkelbach step is one DP per start row when periodic: Nz^2 Nx (2K + 1) cell steps.
  const double starts = p.periodicX ? static_cast<double>(p.nz) : 1.0;
  const double work =
      starts * static_cast<double>(p.nz) * static_cast<double>(p.nx) * (2.0 * p.kxEff + 1.0);
  if (work > kArcWorkLimit)
    throw InputError("arc-length search: " + std::to_string(p.nz) + " rows x " +
                     std::to_string(p.nx) + " columns (slope " + std::to_string(p.kxEff) +
                     ") need about " + std::to_string(static_cast<long long>(work / 1e9)) +
                     "e9 cell steps per iteration, above the limit of " +
                     std::to_string(static_cast<long long>(kArcWorkLimit / 1e9)) +
                     "e9 (about 10 s); the arc-length average is a diagnostic: use the "
                     "projected surface (--criteria surface)");
  r.iterations = 0;
  dinkelbach(p, r, w.va, w.vb, w.back);
}

}  // namespace

const SurfaceResult& GraphSurfaceSearch2D::run(const FieldView& f) {
  if (f.grid->rank() != 2)
    throw InputError("2D surface search: the frame is 3D (use searchSurface3D)");
  Workspace& w = *ws_;
  // The projected search reads only through SurfaceProblem::at(), so a new search reads the
  // frame in place: a one-shot call then touches no copy of the map (the copy would be fresh
  // memory, paid in page faults: on 1024 x 1024 it halves the cold search). A search that has
  // run before transposes into its reused buffer instead, which is faster per frame than the
  // strided reads (12 against 14.5 ms on 1024 x 1024). The arc-length code reads the copy.
  const bool fresh = w.runs++ == 0;
  detail::resolveProblem(f, options_, w.prob,
                         fresh && options_.objective == SurfaceObjective::kProjected);
  SurfaceResult& r = result_;
  r.iterations = 0;
  r.admissible = false;
  if (options_.objective == SurfaceObjective::kProjected) {
    projectedFast(w, r);
    r.objective = "projected";
  } else {
    arcLength(w, r);
    r.objective = "arc-length";
  }
  detail::finishResult(w.prob, r);
  if (r.admissible)
    r.average = options_.objective == SurfaceObjective::kProjected ? r.projectedAverage
                                                                   : arcAverage(w.prob, r.rows);
  return r;
}

SurfaceResult searchSurface2D(const FieldView& f, const SurfaceOptions& options) {
  GraphSurfaceSearch2D search(options);
  return search.run(f);
}

SurfaceResult searchSurface2DReference(const FieldView& f, const SurfaceOptions& options) {
  if (f.grid->rank() != 2) throw InputError("2D surface search: the frame is 3D");
  SurfaceProblem p;
  detail::resolveProblem(f, options, p);
  SurfaceResult r;
  if (options.objective == SurfaceObjective::kArcLength) {
    // Dinkelbach from the best flat-or-any admissible surface found by the per-start DP below.
    std::vector<double> va, vb;
    std::vector<int> back, rows;
    double any = kImpassable;
    if (p.nx == 1) {  // one column: the average is the cell value; take the best cell
      rows.assign(1, 0);
      for (std::size_t k = 0; k < p.nz; ++k) {
        if (p.value[k] > any) {
          any = p.value[k];
          rows[0] = static_cast<int>(k);
        }
      }
    } else {
      any = arcParametric(p, -1e300, rows, va, vb, back);  // any admissible surface
    }
    r.admissible = any != kImpassable;
    r.rows = rows;
    if (r.admissible && p.nx > 1) dinkelbach(p, r, va, vb, back);
    r.objective = "arc-length";
    r.algorithm = "reference:dinkelbach+per-start-dp";
  } else {
    // One full-band DP per start row (fixed start, closing end); wall to wall: fixed start, free
    // end.
    BandDP dp;
    std::vector<int> low(p.nx, 0), high(p.nx, static_cast<int>(p.nz) - 1), path(p.nx);
    double best = kImpassable;
    for (int s = 0; s < static_cast<int>(p.nz); ++s) {
      const double v = dp.run(p, s, p.periodicX, low.data(), high.data(), path.data());
      if (v > best) {
        best = v;
        r.rows = path;
      }
    }
    r.admissible = best != kImpassable;
    r.objective = "projected";
    r.algorithm = "reference:per-start-dp";
  }
  detail::finishResult(p, r);
  if (r.admissible)
    r.average = options.objective == SurfaceObjective::kProjected ? r.projectedAverage
                                                                  : arcAverage(p, r.rows);
  return r;
}

SurfaceResult searchSurface2DExhaustive(const FieldView& f, const SurfaceOptions& options) {
  if (f.grid->rank() != 2) throw InputError("2D surface search: the frame is 3D");
  SurfaceProblem p;
  detail::resolveProblem(f, options, p);
  const std::size_t nx = p.nx, nz = p.nz;
  const int k = p.kxEff;
  const double estimate =
      static_cast<double>(nz) * std::pow(static_cast<double>(std::min<std::size_t>(2 * k + 1, nz)),
                                         static_cast<double>(nx - 1));
  if (estimate > 2e7) throw InputError("exhaustive surface search: grid too large for enumeration");
  const bool arc = options.objective == SurfaceObjective::kArcLength;
  std::vector<int> cur(nx), best, lowest;
  double bestValue = kImpassable;
  // Depth-first enumeration in lexicographic order of (f(0), f(1), ...).
  auto visit = [&](auto&& self, std::size_t i) -> void {
    if (i == nx) {
      if (p.periodicX && std::abs(cur.back() - cur.front()) > k) return;
      const double v = arc ? arcAverage(p, cur) : detail::projectedAverage(p, cur);
      if (v == kImpassable || std::isnan(v)) return;
      if (v > bestValue) {
        bestValue = v;
        best = cur;
        lowest = cur;
      } else if (v == bestValue) {
        for (std::size_t c = 0; c < nx; ++c) lowest[c] = std::min(lowest[c], cur[c]);
      }
      return;
    }
    int lo = 0, hi = static_cast<int>(nz) - 1;
    if (i > 0) {
      lo = std::max(lo, cur[i - 1] - k);
      hi = std::min(hi, cur[i - 1] + k);
    }
    for (int z = lo; z <= hi; ++z) {
      if (p.value[i * nz + static_cast<std::size_t>(z)] == kImpassable) continue;
      cur[i] = z;
      self(self, i + 1);
    }
  };
  visit(visit, 0);
  SurfaceResult r;
  r.admissible = bestValue != kImpassable;
  // Projected: the pointwise minimum of all optimal surfaces (the lattice's lowest element).
  // Arc length has no lattice: the lexicographically first optimal surface.
  if (r.admissible) r.rows = arc ? best : lowest;
  r.objective = arc ? "arc-length" : "projected";
  r.algorithm = "exhaustive";
  detail::finishResult(p, r);
  if (r.admissible) r.average = arc ? arcAverage(p, r.rows) : r.projectedAverage;
  return r;
}

}  // namespace liqcrit
