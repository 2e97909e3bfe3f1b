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
// Exact algorithm. A grain's side depends on the heights of the two column centres around it, so a
// pair's term depends on at most m consecutive heights (m = 3 when no touching pair spans more
// than one column spacing). t_n is then a sum of terms on windows of m consecutive columns around
// a cycle; a dynamic programme over the columns, with the last m - 1 heights as its state and the
// first m - 1 heights fixed in turn (the cycle), finds the minimum in
// O(S^2 (2K+1) Nx), S = Nz (2K+1)^(m-2). weakestContactSurfaceByEnumeration is the slow reference
// beside it (every surface, each through contactTraction).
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
  int window = 0;         // m, the consecutive columns a pair's term depends on at most
};

// Throws std::invalid_argument for a family without columns, levels or spacing, a negative slope,
// or one whose exact search would take more than about 10^10 operations (large K with pairs that
// span several columns).
WeakestContactSurface weakestContactSurface(const ContactSurfaceFamily& family,
                                            const ContactForcesView& contacts);
// The reference: every surface of the family, each through contactTraction. Only for small
// families (it refuses more than 10^6 surfaces).
WeakestContactSurface weakestContactSurfaceByEnumeration(const ContactSurfaceFamily& family,
                                                         const ContactForcesView& contacts);

}  // namespace liqcrit::sim
