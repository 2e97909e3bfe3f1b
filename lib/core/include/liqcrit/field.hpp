// Field model: a rectilinear grid of cell centres and pressure frames on it.
//
// Axes (docs/physics.md section 2): x (and y in 3D) along the layer, z across it from the bottom (z
// = 0 side) to the top. Values are stored row-major as [z][x] (2D) or [z][y][x] (3D), at cell
// centres, in Pa. A missing (masked) cell is stored as quiet NaN; every algorithm treats NaN as
// "no value", never as a number. The core never reads files: io/ builds these objects.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace liqcrit {

inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
inline bool isMissing(double v) {
  return std::isnan(v);
}

// One axis: cell-centre coordinates (strictly increasing), in metres.
struct Axis {
  std::string name;             // "x", "y" or "z" (or the file's own name)
  std::vector<double> centres;  // strictly increasing, m
  bool periodic = false;        // wraps around (x and y default to periodic, z never)

  std::size_t size() const { return centres.size(); }
  // Mean spacing (uniform grids: the spacing); 1 for a one-cell axis.
  double spacing() const;
  // Width of cell i, from midpoints between centres (edge cells mirror their inner half).
  double cellWidth(std::size_t i) const;
  // Builds a uniform axis of n cells of width d starting at origin (first centre origin + d/2).
  static Axis uniform(std::string name, std::size_t n, double d, double origin = 0.0,
                      bool periodic = false);
};

// The grid of a frame: 2D has no y axis (y.size() == 0).
struct Grid {
  Axis z, y, x;

  int rank() const { return y.size() == 0 ? 2 : 3; }
  std::size_t nz() const { return z.size(); }
  std::size_t ny() const { return y.size() == 0 ? 1 : y.size(); }
  std::size_t nx() const { return x.size(); }
  std::size_t cells() const { return nz() * ny() * nx(); }
  std::size_t rowCells() const { return ny() * nx(); }  // cells in one z row (plane)
  std::size_t index(std::size_t k, std::size_t j, std::size_t i) const {
    return (k * ny() + j) * nx() + i;
  }
  static Grid uniform2D(std::size_t nz, std::size_t nx, double dz, double dx,
                        bool periodicX = true);
  static Grid uniform3D(std::size_t nz, std::size_t ny, std::size_t nx, double dz, double dy,
                        double dx, bool periodicX = true, bool periodicY = true);
};

// Non-owning view of one frame: what every criterion reads.
struct FieldView {
  const Grid* grid = nullptr;
  const double* values = nullptr;  // grid->cells() values, [z][y][x], NaN = missing

  double operator()(std::size_t k, std::size_t i) const { return values[k * grid->nx() + i]; }
  double operator()(std::size_t k, std::size_t j, std::size_t i) const {
    return values[grid->index(k, j, i)];
  }
  std::size_t size() const { return grid->cells(); }
};

// One owning frame of a series.
struct Frame {
  std::size_t index = 0;         // position in the source series
  std::optional<double> time;    // s, when the source knows it
  std::optional<double> sigmaN;  // Pa, when the source carries it
  std::vector<double> values;    // [z][y][x], Pa, NaN = missing

  FieldView view(const Grid& g) const { return FieldView{&g, values.data()}; }
};

// Count of non-missing values.
std::size_t countValid(const FieldView& f);

// The limits within which every criterion's sums and lengths stay finite in double:
//   |P| * cells < kMaxPressureSum (Pa), every axis's centres finite and strictly increasing,
//   spacing in (0, kMaxSpacing] m.
inline constexpr double kMaxPressureSum = 1e300;
inline constexpr double kMaxSpacing = 1e100;
// Throws InputError (one line, naming the axis or the largest value) when the frame is outside
// those limits; the criteria call it before any sum, so no overflow yields a wrong number.
void checkFieldLimits(const FieldView& f);
// The same with the largest |P| over the valid cells already known (a pass that reads every
// value anyway computes it, e.g. the surface search's transpose), so that no second pass is made.
void checkFieldLimits(const FieldView& f, double largestAbs);
// The largest |P| over the valid cells (0 when none): what checkFieldLimits compares.
double largestMagnitude(const FieldView& f);

}  // namespace liqcrit
