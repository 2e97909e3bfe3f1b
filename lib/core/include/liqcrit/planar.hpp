// Basic metrics and the planar criterion (docs/physics.md section 3).
//
//   layer mean  <P>    = mean of all valid cells                                   [Pa]
//   maximum     max P  and the cell where it sits                                   [Pa]
//   profile     <P>_h(z_k) = mean of the valid cells of row k (a y-x plane in 3D)   [Pa]
//   liquefied   max_k <P>_h(z_k) >= sigma_n;  margin = (best - sigma_n) / sigma_n  [-]
//
// Reference: Goren et al., "A general criterion for liquefaction in granular layers with
// heterogeneous pore pressure" (the paper of docs/physics.md), eq. Criterion2: <P>_h(z) = sigma_n.
//
// Masked cells (NaN) are left out of every mean. A row without valid cells has a NaN profile
// value and breaks the piecewise-linear profile: no interval is interpolated across it.
// Means are unweighted cell means (for a non-uniform x spacing they are not width-weighted).
#pragma once

#include <cstddef>
#include <vector>

#include "liqcrit/field.hpp"

namespace liqcrit {

struct BasicMetrics {
  std::size_t validCells = 0;
  double mean = kMissing;                    // Pa; NaN when no cell is valid
  double max = kMissing;                     // Pa
  std::size_t maxK = 0, maxJ = 0, maxI = 0;  // cell indices of the maximum (j = 0 in 2D)
};

BasicMetrics computeBasicMetrics(const FieldView& f);

// A closed z-interval [begin, end] (m) where the piecewise-linear profile is >= sigma_n.
struct ZInterval {
  double begin = 0.0;
  double end = 0.0;
};

struct PlanarResult {
  std::vector<double> profile;        // Pa per row; NaN for a row without valid cells
  std::vector<std::size_t> rowValid;  // valid cells per row
  std::size_t bestRow = 0;            // lowest row attaining the best average
  double bestAverage = kMissing;      // Pa; NaN when no row is valid
  double bestZ = kMissing;            // m, centre of bestRow
  std::vector<ZInterval> intervals;   // increasing, disjoint
  bool liquefied = false;             // bestAverage >= sigma_n
  double margin = kMissing;           // (bestAverage - sigma_n) / sigma_n
};

// Row means of a frame (NaN for empty rows); rowValid receives the valid counts when non-null.
std::vector<double> rowProfile(const FieldView& f, std::vector<std::size_t>* rowValid = nullptr);

// The intervals of z (row centres zc, values p, NaN = gap) where the linear interpolant of p is
// >= threshold. Crossings are interpolated linearly inside each segment.
std::vector<ZInterval> profileIntervals(const std::vector<double>& zc, const std::vector<double>& p,
                                        double threshold);

// sigmaN must be > 0 (the caller validates it).
PlanarResult computePlanar(const FieldView& f, double sigmaN);

}  // namespace liqcrit
