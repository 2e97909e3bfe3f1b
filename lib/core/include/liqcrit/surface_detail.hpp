// Internals shared by the 2D search in liqcrit_core and the 3D min-cut in liqcrit_surface3d:
// the resolved problem (slope bounds, periodicity, the effective field after the mask policy).
// Not part of the user-facing API; include liqcrit/surface.hpp instead.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "liqcrit/surface.hpp"

namespace liqcrit::detail {

inline constexpr double kImpassable = -std::numeric_limits<double>::infinity();

// A validated description turned into what the engines read. Values are stored column-major,
// value[c * nz + k] with column c = j * nx + i, so that one column is contiguous. The 2D fast
// search may instead read the frame in place (resolveProblem with inPlace, a 2D frame without
// masked cells): `value` is then empty and at(c, k) reads the frame's row-major values; a
// one-shot search on a large map then touches no copy of it (on 1024 x 1024, 8 MB of first-touch
// page faults and a transpose saved). Code that reads `value` directly needs the copy.
struct SurfaceProblem {
  const Grid* grid = nullptr;
  std::size_t nz = 0, ny = 1, nx = 0;
  int kx = 0, ky = 0;        // bounds as requested / converted (reported)
  int kxEff = 0, kyEff = 0;  // min(K, nz - 1): larger bounds allow nothing more
  bool periodicX = true, periodicY = true;
  double dz = 1.0, dx = 1.0, dy = 1.0;  // m
  std::vector<double> value;            // Pa, kImpassable for impassable cells
  std::size_t filledCells = 0;
  // What at() reads: value (colStride = nz, rowStride = 1) or the frame (1, nx).
  const double* data = nullptr;
  std::size_t colStride = 0, rowStride = 1;
  double maxAbs = 0.0;  // the largest |value| over the passable cells

  std::size_t columns() const { return nx * ny; }
  bool inPlace() const { return value.empty(); }
  const double* column(std::size_t c) const { return value.data() + c * nz; }  // copy only
  double at(std::size_t c, std::size_t k) const { return data[c * colStride + k * rowStride]; }
};

// Resolves options against the frame (throws InputError for bad options or an empty grid).
// inPlace: a 2D frame without missing cells is read where it is (see SurfaceProblem); any other
// frame, and every call without it, gets the column-major copy.
void resolveProblem(const FieldView& f, const SurfaceOptions& options, SurfaceProblem& out,
                    bool inPlace = false);

// (1 / columns) * sum over columns in storage order (j outer, i inner) of value(rows[c], c);
// kImpassable when the surface touches an impassable cell.
double projectedAverage(const SurfaceProblem& p, const std::vector<int>& rows);

// Fills z, slope, angles, periodicity, filledCells and projectedAverage of r from r.rows (and
// clears rows/z when r.admissible is false).
void finishResult(const SurfaceProblem& p, SurfaceResult& r);

}  // namespace liqcrit::detail
