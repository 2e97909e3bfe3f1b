// Coarse-graining along z (coarse_grain.hpp): (S P)(k, c) = sum_m w_km P(m, c) / sum_m w_km
// over the valid cells of column c; Pa in, Pa out. LENGTH: tent of FWHM LENGTH in z; model: the
// simulator's 1-2-1 with the wall ghost folded onto the boundary row (docs/physics.md 3.7).
#include "liqcrit/coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "liqcrit/error.hpp"

namespace liqcrit {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

double tentWeight(double distance, double fwhm) {
  return std::max(0.0, 1.0 - std::abs(distance) / fwhm);
}

}  // namespace

std::string CoarseGrain::method() const {
  switch (kind) {
    case Kind::kModel:
      return "model";
    case Kind::kLength:
      return "length";
    case Kind::kNone:
      break;
  }
  return "none";
}

std::string CoarseGrain::value() const {
  return kind == Kind::kLength ? number(length) : method();
}

std::string CoarseGrain::describe() const {
  switch (kind) {
    case Kind::kModel:
      return "model (1-2-1 in z, wall rows 3-1)";
    case Kind::kLength:
      return "tent in z, FWHM " +
             (length < 0.1 ? number(length * 1e3) + " mm" : number(length) + " m");
    case Kind::kNone:
      break;
  }
  return "none";
}

void CoarseGrain::validate(const std::string& where) const {
  if (kind == Kind::kLength && !(length > 0.0 && std::isfinite(length)))
    throw InputError(where + " " + number(length) +
                     " m: a coarse-graining length must be a positive number of metres");
}

std::vector<CoarseGrainRow> coarseGrainRows(const CoarseGrain& cg, const Axis& z) {
  const std::size_t nz = z.size();
  std::vector<CoarseGrainRow> rows(nz);
  for (std::size_t k = 0; k < nz; ++k) {
    CoarseGrainRow& r = rows[k];
    switch (cg.kind) {
      case CoarseGrain::Kind::kNone:
        r.first = k;
        r.weights = {1.0};
        break;
      case CoarseGrain::Kind::kModel:
        if (nz == 1) {
          r.first = 0;
          r.weights = {1.0};
        } else if (k == 0) {
          r.first = 0;
          r.weights = {kModelWallWeight, kModelNeighbourWeight};
        } else if (k + 1 == nz) {
          r.first = k - 1;
          r.weights = {kModelNeighbourWeight, kModelWallWeight};
        } else {
          r.first = k - 1;
          r.weights = {kModelNeighbourWeight, kModelCentreWeight, kModelNeighbourWeight};
        }
        break;
      case CoarseGrain::Kind::kLength: {
        // Centres are strictly increasing: the rows within LENGTH of z_k are one band.
        const double zk = z.centres[k];
        std::size_t lo = k, hi = k;
        while (lo > 0 && tentWeight(z.centres[lo - 1] - zk, cg.length) > 0.0) --lo;
        while (hi + 1 < nz && tentWeight(z.centres[hi + 1] - zk, cg.length) > 0.0) ++hi;
        r.first = lo;
        for (std::size_t m = lo; m <= hi; ++m)
          r.weights.push_back(tentWeight(z.centres[m] - zk, cg.length));
        break;
      }
    }
  }
  return rows;
}

void coarseGrain(const CoarseGrain& cg, const FieldView& in, std::vector<double>& out) {
  const Grid& g = *in.grid;
  const std::size_t n = g.rowCells(), cells = g.cells();
  out.resize(cells);
  if (cg.isNone() || g.nz() == 0) {
    std::copy(in.values, in.values + cells, out.begin());
    return;
  }
  const std::vector<CoarseGrainRow> rows = coarseGrainRows(cg, g.z);
  std::vector<double> norm(n);
  for (std::size_t k = 0; k < g.nz(); ++k) {
    const CoarseGrainRow& r = rows[k];
    double* acc = out.data() + k * n;
    std::fill(acc, acc + n, 0.0);
    std::fill(norm.begin(), norm.end(), 0.0);
    // Row-wise: each source row is one contiguous plane, added with its weight where valid
    // (branch-free: a masked cell adds 0 to both sums).
    for (std::size_t j = 0; j < r.weights.size(); ++j) {
      const double w = r.weights[j];
      const double* src = in.values + (r.first + j) * n;
      for (std::size_t c = 0; c < n; ++c) {
        const bool valid = !std::isnan(src[c]);
        acc[c] += valid ? w * src[c] : 0.0;
        norm[c] += valid ? w : 0.0;
      }
    }
    const double* self = in.values + k * n;
    for (std::size_t c = 0; c < n; ++c) acc[c] = std::isnan(self[c]) ? kMissing : acc[c] / norm[c];
  }
}

std::vector<double> coarseGrainReference(const CoarseGrain& cg, const FieldView& in) {
  const Grid& g = *in.grid;
  const std::size_t nz = g.nz(), n = g.rowCells();
  std::vector<double> out(g.cells(), kMissing);
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t k = 0; k < nz; ++k) {
      const double self = in.values[k * n + c];
      if (std::isnan(self)) continue;
      double sum = 0.0, weights = 0.0;
      const auto add = [&](double w, double v) {
        if (std::isnan(v) || w == 0.0) return;
        sum += w * v;
        weights += w;
      };
      if (cg.kind == CoarseGrain::Kind::kNone) {
        add(1.0, self);
      } else if (cg.kind == CoarseGrain::Kind::kLength) {
        for (std::size_t m = 0; m < nz; ++m)
          add(tentWeight(g.z.centres[m] - g.z.centres[k], cg.length), in.values[m * n + c]);
      } else {
        // The column padded with one ghost row beyond each wall, equal to the boundary row (the
        // simulator's gradient ghost), then 1-2-1.
        const auto padded = [&](long m) {
          const long last = static_cast<long>(nz) - 1;
          const long row = std::clamp(m, 0L, last);
          return in.values[static_cast<std::size_t>(row) * n + c];
        };
        const long kk = static_cast<long>(k);
        add(0.25, padded(kk - 1));
        add(0.5, padded(kk));
        add(0.25, padded(kk + 1));
      }
      out[k * n + c] = sum / weights;
    }
  }
  return out;
}

}  // namespace liqcrit
