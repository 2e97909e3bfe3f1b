// The weakest surface of the contact network: over the family of surfaces the criterion searches
// (one height per pressure column, at a row centre z_r; steps of at most K rows between
// neighbouring columns; closing across the periodic x), the one across which the contacts carry
// the least normal traction,
//
//   t_n,min = min over h of t_n(h),  t_n(h) = (1/L) sum over pairs with one grain on each side of h
//                                              of F_z(lower -> upper)                          Pa
//
// with h linear between the column centres and the grains above it forming the upper block: the
// contact traction of surface_traction.hpp, on the same surfaces. In equilibrium the upper block's
// vertical balance makes t_n = sigma_n - <S P> across a level (S: the pressure as the grains feel
// it, liqcrit/coarse_grain.hpp's `model`), and on an inclined surface up to the form drag; where
// t_n,min departs from that, the contacts carry what the pressure criterion neglects (inertia,
// force chains). docs/validation.md ("The contact truth") uses it as the criterion's check.
//
// Exact algorithm. A pair's term F_z (A_i - A_j), with A = 1 for a grain above the surface, sums
// over the pairs to sum over grains of A_g F_g, F_g the net contact F_z on grain g (the traction
// is the contact force on the upper block). A grain's side depends only on the heights of the two
// column centres around it, so t_n is a sum of edge costs around the cycle of columns,
// C_e(h_e, h_(e+1)): the net force of the grains between columns e and e + 1 above the line
// joining the two levels. For each grain and step the levels that put it above form a prefix (the
// line rises with the levels), found by bisection; the edge costs are then running sums, in
// O(G (2K+1) log Nz + Nx Nz (2K+1)) for G grains. A dynamic programme around the cycle, the first
// height fixed in turn, finds the minimum in O(Nz^2 (2K+1) Nx) at most; the first heights are
// taken in increasing lower bound (the cycle opened at x = 0, one backward pass) and the search
// stops when the bound passes the best, so that few are run. The value returned is then
// recomputed through contactTraction on the rows found. Two slow references sit beside it:
// weakestContactSurfaceByPairWindows, the earlier exact programme on pair terms (each pair's term
// depends on the at most m = 3 or 4 consecutive heights around its grains; state: m - 1 heights;
// O(S^2 (2K+1) Nx), S = Nz (2K+1)^(m-2)), for layers too large to enumerate, and
// weakestContactSurfaceByEnumeration (every surface, each through contactTraction).
#pragma once

#include <cstddef>
#include <vector>

#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {

struct ContactSurfaceFamily {
  double dx = 0.0;             // column spacing (m); the periodic length is dx * columns
  std::size_t columns = 0;     // Nx
  std::vector<double> levels;  // the row centres z_r (m), increasing; a surface picks one a column
  int slope = 1;               // K: at most K rows between neighbouring columns (and across x = 0)
};

struct WeakestContactSurface {
  double normal = 0.0;    // t_n,min (Pa); +inf when the family is empty
  std::vector<int> rows;  // the surface's row in each column (empty when the family is empty)
  std::size_t pairs = 0;  // touching pairs across it
  int window = 0;  // the consecutive columns a term of the search depends on: 2 for the grains'
                   // edge costs, m for the pair windows, 0 for the enumeration
};

// Throws std::invalid_argument for a family without columns, levels or spacing, with levels that
// do not increase, or with a negative slope.
WeakestContactSurface weakestContactSurface(const ContactSurfaceFamily& family,
                                            const ContactForcesView& contacts);
// The earlier exact programme on pair windows (the reference at the scene's size). Throws as
// above, and for a family whose search would take more than about 10^10 operations (large K
// with pairs that span several columns).
WeakestContactSurface weakestContactSurfaceByPairWindows(const ContactSurfaceFamily& family,
                                                         const ContactForcesView& contacts);
// The reference: every surface of the family, each through contactTraction. Only for small
// families (it refuses more than 10^6 surfaces).
WeakestContactSurface weakestContactSurfaceByEnumeration(const ContactSurfaceFamily& family,
                                                         const ContactForcesView& contacts);

}  // namespace liqcrit::sim
