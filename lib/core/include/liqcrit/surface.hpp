// Exact graph-surface search (docs/physics.md section 3; algorithms in docs/surfaces.md).
//
//   2D: a row f(i) per column i, |f(i+1) - f(i)| <= K (rows per column), and across the periodic
//       boundary |f(0) - f(Nx-1)| <= K; maximise the projected average
//           A(f) = (1/Nx) sum_i P(f(i), i)                                             [Pa]
//   3D: a row f(j, i) per (y, x) column, |f| steps <= Kx along x and <= Ky along y, closing in
//       each periodic direction; maximise (1/(Nx Ny)) sum_{j,i} P(f(j,i), j, i)        [Pa]
//       (solved by minimum s-t cut in the liqcrit_surface3d target, liqcrit/surface3d.hpp).
//   arc length (2D only, diagnostic): trapezoid rule along the polyline through the cell centres,
//           A_s(f) = sum_seg L_seg (P_a + P_b)/2 / sum_seg L_seg,
//           L_seg = sqrt(dx^2 + (dz * (f(i+1) - f(i)))^2)
//       over the Nx segments of a periodic surface (Nx - 1 wall to wall); exact by Dinkelbach's
//       parametric search over exact per-start DPs.
//
// Why projected is the default: the vertical force balance across z = f(x) weighs the fluid
// pressure by the horizontal projection of each surface element. The arc-length average rewards
// zig-zags inside high-pressure regions and tends to max P as K grows (docs/surfaces.md).
//
// Ties: the result is the LOWEST optimal surface, i.e. the pointwise minimum of all optimal
// surfaces (optimal surfaces of a per-cell objective form a lattice under pointwise min/max, so
// it is itself optimal and unique). Every algorithm breaks ties towards smaller rows; the claim
// is exact whenever sums are exact in double (e.g. integer-valued fields), and holds up to
// rounding of the compared sums otherwise.
//
// Reference: Goren et al., "A general criterion for liquefaction in granular layers with
// heterogeneous pore pressure" (criterion <P> >= sigma_n on a separating surface);
// Wu & Chen, ICALP 2002 (optimal net surfaces); Dinkelbach, Management Science 13(7), 1967.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/field.hpp"

namespace liqcrit {

// What to do with masked (NaN) cells.
enum class MaskPolicy {
  kImpassable,   // no surface may pass through a masked cell (the default)
  kFillValue,    // treat masked cells as holding SurfaceOptions::fillValue (Pa)
  kFillRowMean,  // treat masked cells as holding the mean of the valid cells of their row (the
                 // planar profile value), so K = 0 reproduces computePlanar on masked frames
};

enum class SurfaceObjective { kProjected, kArcLength };

struct SurfaceOptions {
  int slope = 1;                      // K along x, rows per column; >= 0
  std::optional<int> slopeY;          // Ky along y (3D); unset: same as the x bound
  std::optional<double> maxAngleDeg;  // if set, K = floor(tan(angle) dx / dz) (and Ky with dy)
  std::optional<bool> periodic;       // unset: each axis's own periodic flag; set: x (and y)
  MaskPolicy mask = MaskPolicy::kImpassable;
  double fillValue = 0.0;  // Pa, used by MaskPolicy::kFillValue
  SurfaceObjective objective = SurfaceObjective::kProjected;

  // Throws InputError listing every problem at once (one line).
  void validate() const;
};

// K from a maximum angle (degrees, in [0, 90)) and the spacings along the surface (d_along) and
// across the layer (dz): K = floor(tan(angle) * d_along / dz + 1e-9). Rounding down keeps every
// grid surface within the physical angle; the 1e-9 absorbs tan() rounding (45 deg, dx = dz -> 1).
int slopeFromAngle(double angleDeg, double dAlong, double dz);
// The angle a bound of K rows per column represents: atan(K dz / d_along), degrees.
double angleFromSlope(int k, double dAlong, double dz);

struct SurfaceResult {
  bool admissible = false;             // false: no surface avoids the impassable cells
  double average = kMissing;           // Pa, the objective's value (NaN when not admissible)
  double projectedAverage = kMissing;  // Pa, projected average of the same surface
  std::vector<int> rows;               // 2D: row per column (Nx); 3D: row per (y, x), [j * Nx + i]
  std::vector<double> z;               // m, centre of each row in `rows`
  int slope = 0;                       // Kx used (rows per column)
  int slopeY = 0;                      // Ky used (3D; 0 in 2D)
  double slopeAngleDeg = 0.0;          // atan(Kx dz / dx), degrees
  double slopeAngleYDeg = 0.0;         // atan(Ky dz / dy), degrees (3D)
  bool periodic = true;                // closure across x (and y) used
  std::string objective;               // "projected" or "arc-length"
  std::string algorithm;               // which exact algorithm produced it
  std::size_t filledCells = 0;         // masked cells given a value by the mask policy
  int iterations = 0;                  // Dinkelbach iterations (arc length), min-cut solves (3D)
};

// --- 2D ---------------------------------------------------------------------------------------

// The default exact 2D search: divide and conquer over start rows (non-crossing lemma) for the
// periodic projected objective, one DP for wall to wall, Dinkelbach for arc length. Reuse one
// object for many frames of one grid: buffers are kept between calls.
class GraphSurfaceSearch2D {
 public:
  explicit GraphSurfaceSearch2D(SurfaceOptions options);  // validates
  const SurfaceResult& run(const FieldView& f);
  const SurfaceOptions& options() const { return options_; }

  struct Workspace;  // buffers (defined in the .cpp)
  ~GraphSurfaceSearch2D();
  GraphSurfaceSearch2D(GraphSurfaceSearch2D&&) noexcept;
  GraphSurfaceSearch2D& operator=(GraphSurfaceSearch2D&&) noexcept;

 private:
  SurfaceOptions options_;
  SurfaceResult result_;
  std::unique_ptr<Workspace> ws_;
};

SurfaceResult searchSurface2D(const FieldView& f, const SurfaceOptions& options);
// The simple exact reference: one DP per start row (O(K Nx Nz^2)), any objective.
SurfaceResult searchSurface2DReference(const FieldView& f, const SurfaceOptions& options);
// The oracle: enumerates every admissible surface (throws InputError beyond ~2e7 surfaces).
SurfaceResult searchSurface2DExhaustive(const FieldView& f, const SurfaceOptions& options);

// --- bounds, hierarchy, decision --------------------------------------------------------------

// layer mean <= planar best (K = 0) <= surface(K) <= surface(K+1) <= column-max mean <= max P
// holds for frames without masked cells (and with MaskPolicy::kFillRowMean for the K = 0 link);
// with impassable masked cells the planar link uses the best fully valid row instead.
struct SurfaceBounds {
  double layerMean = kMissing;      // Pa
  double planarBest = kMissing;     // Pa, best row average of the effective field (K = 0 surface)
  double columnMaxMean = kMissing;  // Pa, mean over columns of the column maximum (K = infinity)
  double maxP = kMissing;           // Pa
  bool admissible = false;          // every column has a passable cell (else no surface at all)
  // 3D only (NaN in 2D): exact 2D surfaces of the y-averaged field (a lower bound: surfaces
  // constant along y) and the mean over y of each x-row's exact 2D surface (an upper bound:
  // the y coupling dropped); likewise with x and y swapped. Lower = max, upper = min.
  double invariantLower = kMissing;
  double decoupledUpper = kMissing;
};
SurfaceBounds surfaceBounds(const FieldView& f, const SurfaceOptions& options);

struct Decision {
  bool decided = false;     // false only in 3D when the bounds do not decide (see decide3D)
  bool liquefied = false;   // best surface average >= sigmaN
  std::string certificate;  // "no-admissible-surface", "planar-lower-bound",
                            // "invariant-lower-bound", "column-max-upper-bound",
                            // "decoupled-upper-bound", "exact-search", "undecided"
  double lowerBound = kMissing, upperBound = kMissing;  // Pa, the proven bracket
  std::optional<SurfaceResult> surface;                 // when the exact search ran
};
// Decides average >= sigmaN for the projected objective: cheap bounds first, the exact 2D search
// only when sigmaN lies inside the bracket. 3D frames: bounds only (decided=false when they do not
// decide); liqcrit_surface3d's decide3D adds the exact min-cut.
Decision decide(const FieldView& f, double sigmaN, const SurfaceOptions& options);

}  // namespace liqcrit
