// Coarse-graining of a pressure map along z, before the criteria read it (`--coarse-grain`,
// scene key `criterion.coarse_grain`; docs/physics.md section 3.7).
//
//   (S P)(k, c) = sum_m w_km P(m, c) / sum_m w_km        (sums over the valid cells of column c)
//
// P in Pa at cell centres, k and m rows (z), c a column (x, or y and x in 3D); S P is in Pa.
// The filter acts along z only, per column: for the vertical force on a block of grains the
// grains filter the map in z, not in x (issue 21; docs/validation.md "Tractions").
//
// - none:   w_km = [k == m] (the map as it is).
// - LENGTH: a tent in z whose full width at half maximum is LENGTH (m),
//           w_km = max(0, 1 - |z_m - z_k| / LENGTH), z the cell-centre coordinates (any spacing,
//           uniform or not). LENGTH = 2 dz on a uniform grid is 1-2-1 in z.
// - model:  the simulator's own operator, the pressure the grains feel across a level: the
//           adjoint of its tent interpolation and its central pressure gradient with wall ghosts
//           equal to the boundary cell (docs/physics.md section 3.7 derives it). In index space,
//           w = (1/4, 1/2, 1/4) on rows k-1, k, k+1; on the wall rows the ghost folds onto the
//           boundary row, w = (3/4, 1/4). It assumes a uniform z spacing (the simulator's grid).
//
// Walls and masked cells: the weights that would fall beyond the first or last row (LENGTH) or
// on a masked cell (every kind) are dropped and the rest renormalised over the valid cells; a
// masked cell stays masked. A valid cell always has weight w_kk = max > 0, so the sum is never 0.
//
// coarseGrain() is the fast operator (per-row bands of weights built once, applied row-wise);
// coarseGrainReference() is the slow, direct reference the tests compare it with.
// Reference: Goren et al. (2011) assumption (3) (no highs below the grain scale); issue 21.
#pragma once

#include <string>
#include <vector>

#include "liqcrit/field.hpp"

namespace liqcrit {

struct CoarseGrain {
  enum class Kind { kNone, kModel, kLength };
  Kind kind = Kind::kNone;
  double length = 0.0;  // m, full width at half maximum of the tent (kLength only)

  static CoarseGrain none() { return {}; }
  static CoarseGrain model() { return {Kind::kModel, 0.0}; }
  static CoarseGrain tent(double fwhm) { return {Kind::kLength, fwhm}; }

  bool isNone() const { return kind == Kind::kNone; }
  // "none", "model" or "length": the method, as JSON and netCDF state it.
  std::string method() const;
  // The value a scene key or the command line takes back: "none", "model" or the length in m.
  std::string value() const;
  // One phrase for table headers and attributes: "none", "model (1-2-1 in z, wall rows 3-1)",
  // "tent in z, FWHM 4 mm".
  std::string describe() const;
  // Throws InputError naming `where` when the length is not a positive finite number.
  void validate(const std::string& where) const;
};

// The model operator's weights, as the derivation gives them (docs/physics.md section 3.7).
inline constexpr double kModelCentreWeight = 0.5, kModelNeighbourWeight = 0.25;
inline constexpr double kModelWallWeight = 0.75;  // boundary row (its own weight + the ghost's)

// The weights of one target row: rows [first, first + weights.size()).
struct CoarseGrainRow {
  std::size_t first = 0;
  std::vector<double> weights;
};

// The band of weights of every row of an axis (no normalisation; that is done per cell).
std::vector<CoarseGrainRow> coarseGrainRows(const CoarseGrain& cg, const Axis& z);

// Fast operator: `out` gets grid->cells() values, [z][y][x]; NaN stays NaN. With none, a copy.
void coarseGrain(const CoarseGrain& cg, const FieldView& in, std::vector<double>& out);

// Slow reference: for every cell, the weights from the definition above over every row of its
// column (LENGTH: from the coordinates; model: 1-2-1 over the column padded with ghost rows
// equal to the boundary rows), divided by their sum over the valid cells.
std::vector<double> coarseGrainReference(const CoarseGrain& cg, const FieldView& in);

}  // namespace liqcrit
