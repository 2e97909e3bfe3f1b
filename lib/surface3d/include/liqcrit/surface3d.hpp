// Exact 3D graph surfaces z = f(x, y) by minimum s-t cut (optimal net surface construction).
//
//   maximise (1/(Nx Ny)) sum_{j,i} P(f(j,i), j, i)                                       [Pa]
//   subject to |f(j,i+1) - f(j,i)| <= Kx, |f(j+1,i) - f(j,i)| <= Ky, closing across periodic axes.
//
// Construction (Wu & Chen, ICALP 2002; Li, Wu, Chen & Sonka, IEEE TPAMI 28(1), 2006): node
// weights w(k) = c(k) - c(k-1) with c = -P, infinite arcs down each column and from (p, k) to
// (q, k - K) for each neighbour q, a strongly connected bottom layer; the minimum closed set is a
// minimum s-t cut (Picard 1976), and its minimal source side gives the LOWEST optimal surface
// (the native backend reads the maximal source side of the z-mirrored graph: the same surface).
// Impassable (masked) cells carry a big-M cost; capacities then mix M with the pressure scale,
// so masked 3D frames are exact up to ~1e-16 M.
// Lives in its own target so that liqcrit_core needs no library beyond the C++ standard one.
#pragma once

#include <cstddef>
#include <string>

#include "liqcrit/surface.hpp"

namespace liqcrit {

enum class MaxFlowBackend {
  kNative,                 // liqcrit's FIFO push-relabel with gap and global relabelling,
                           // first phase only, on the z-flipped graph (see push_relabel.hpp)
  kLemonPreflow,           // lemon/preflow.h, Goldberg-Tarjan push-relabel (Boost licence 1.0)
  kBoostBoykovKolmogorov,  // boost/graph/boykov_kolmogorov_max_flow.hpp (BSL-1.0)
  kBoostPushRelabel,       // boost/graph/push_relabel_max_flow.hpp (BSL-1.0)
};

struct MinCutOptions {
  MaxFlowBackend backend = MaxFlowBackend::kNative;
  // Route each column's source excess down its own column before the max-flow call (a greedy
  // initial flow; the cut is unchanged, the solver has less to do).
  bool columnPreflow = true;
};

struct MinCutStats {
  std::size_t nodes = 0, arcs = 0;  // graph size handed to the max-flow backend
  double graphBytes = 0.0;          // estimated bytes of the graph
};

// Exact 3D search (2D frames are delegated to searchSurface2D). Projected objective only.
SurfaceResult searchSurface3D(const FieldView& f, const SurfaceOptions& options,
                              const MinCutOptions& minCut = {}, MinCutStats* stats = nullptr);
// The oracle: enumerates every admissible 3D surface (tiny grids only; throws InputError beyond
// ~2e7 surfaces).
SurfaceResult searchSurface3DExhaustive(const FieldView& f, const SurfaceOptions& options);
// Rank-dispatching front end: 2D -> searchSurface2D, 3D -> searchSurface3D.
SurfaceResult searchSurface(const FieldView& f, const SurfaceOptions& options);
// decide() of liqcrit/surface.hpp, completed in 3D by the exact min-cut when the bounds do not
// decide. Always decided.
Decision decide3D(const FieldView& f, double sigmaN, const SurfaceOptions& options);

}  // namespace liqcrit
