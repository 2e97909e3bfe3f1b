// Options, slope conversion and the effective field shared by every surface search.
#include <cmath>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/planar.hpp"
#include "liqcrit/surface_detail.hpp"

namespace liqcrit {

void SurfaceOptions::validate() const {
  std::vector<std::string> problems;
  if (slope < 0) problems.push_back("slope=" + std::to_string(slope) + " must be >= 0");
  if (slope > 32767) problems.push_back("slope=" + std::to_string(slope) + " must be <= 32767");
  if (slopeY && (*slopeY < 0 || *slopeY > 32767))
    problems.push_back("slopeY=" + std::to_string(*slopeY) + " must be in [0, 32767]");
  if (maxAngleDeg && !(std::isfinite(*maxAngleDeg) && *maxAngleDeg >= 0.0 && *maxAngleDeg < 90.0)) {
    std::ostringstream s;
    s << "max-angle=" << *maxAngleDeg << " must be in [0, 90) degrees";
    problems.push_back(s.str());
  }
  if (mask == MaskPolicy::kFillValue && !std::isfinite(fillValue)) {
    std::ostringstream s;
    s << "fill value=" << fillValue << " must be finite";
    problems.push_back(s.str());
  }
  if (problems.empty()) return;
  std::string msg = "surface options: ";
  for (std::size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
  throw InputError(msg);
}

int slopeFromAngle(double angleDeg, double dAlong, double dz) {
  const double k = std::tan(angleDeg * M_PI / 180.0) * dAlong / dz;
  const double kf = std::floor(k + 1e-9);
  if (!(kf >= 0.0)) return 0;
  return kf > 32767.0 ? 32767 : static_cast<int>(kf);
}

double angleFromSlope(int k, double dAlong, double dz) {
  return std::atan(static_cast<double>(k) * dz / dAlong) * 180.0 / M_PI;
}

namespace detail {

void resolveProblem(const FieldView& f, const SurfaceOptions& options, SurfaceProblem& p,
                    bool inPlace) {
  options.validate();
  const Grid& g = *f.grid;
  if (g.nz() == 0 || g.nx() == 0 || (g.rank() == 3 && g.ny() == 0))
    throw InputError("surface search: the grid has no cells");
  p.grid = &g;
  p.nz = g.nz();
  p.ny = g.ny();
  p.nx = g.nx();
  p.dz = g.z.spacing();
  p.dx = g.x.spacing();
  p.dy = g.rank() == 3 ? g.y.spacing() : 1.0;
  p.periodicX = options.periodic.value_or(g.x.periodic);
  p.periodicY = g.rank() == 3 ? options.periodic.value_or(g.y.periodic) : false;
  if (options.maxAngleDeg) {
    p.kx = slopeFromAngle(*options.maxAngleDeg, p.dx, p.dz);
    p.ky = g.rank() == 3 ? slopeFromAngle(*options.maxAngleDeg, p.dy, p.dz) : 0;
  } else {
    p.kx = options.slope;
    p.ky = g.rank() == 3 ? options.slopeY.value_or(options.slope) : 0;
  }
  const int top = static_cast<int>(p.nz) - 1;
  p.kxEff = std::min(p.kx, top);
  p.kyEff = std::min(p.ky, top);

  const std::size_t nc = p.columns(), nz = p.nz;
  if (inPlace && g.rank() == 2) {
    // One pass for the limits and the missing cells; without any, the frame is read in place.
    double largest = 0.0;
    bool missing = false;
    const std::size_t n = nc * nz;
    for (std::size_t c = 0; c < n; ++c) {
      const double v = f.values[c];
      const double a = std::abs(v);
      largest = a > largest ? a : largest;  // NaN (missing) fails the comparison
      missing |= isMissing(v);
    }
    if (!missing) {
      checkFieldLimits(f, largest);
      p.value.clear();
      p.data = f.values;
      p.colStride = 1;
      p.rowStride = nc;
      p.filledCells = 0;
      p.maxAbs = largest;
      return;
    }
  }
  // Row means of the valid cells, for MaskPolicy::kFillRowMean.
  std::vector<double> rowMean;
  if (options.mask == MaskPolicy::kFillRowMean) rowMean = rowProfile(f);
  p.value.resize(nc * nz);
  p.filledCells = 0;
  // Transpose [k][c] -> [c][k] in cache-sized tiles; masked cells take the policy's value. The
  // pass also finds the largest |P| for checkFieldLimits (checked after it: the same message,
  // without a second pass over the map).
  double largest = 0.0, passable = 0.0;
  constexpr std::size_t kTile = 32;
  for (std::size_t k0 = 0; k0 < nz; k0 += kTile) {
    const std::size_t k1 = std::min(nz, k0 + kTile);
    for (std::size_t c0 = 0; c0 < nc; c0 += kTile) {
      const std::size_t c1 = std::min(nc, c0 + kTile);
      for (std::size_t k = k0; k < k1; ++k) {
        const double* row = f.values + k * nc;
        double* dst = p.value.data() + k;
        for (std::size_t c = c0; c < c1; ++c) {
          double v = row[c];
          const double a = std::abs(v);
          largest = a > largest ? a : largest;  // NaN (missing) fails the comparison
          if (isMissing(v)) [[unlikely]] {
            switch (options.mask) {
              case MaskPolicy::kImpassable:
                v = kImpassable;
                break;
              case MaskPolicy::kFillValue:
                v = options.fillValue;
                ++p.filledCells;
                break;
              case MaskPolicy::kFillRowMean:
                // A row without any valid cell stays impassable: there is no mean to fill with.
                v = isMissing(rowMean[k]) ? kImpassable : rowMean[k];
                if (!isMissing(rowMean[k])) ++p.filledCells;
                break;
            }
          }
          dst[c * nz] = v;
          if (v != kImpassable) passable = std::max(passable, std::abs(v));
        }
      }
    }
  }
  checkFieldLimits(f, largest);
  p.data = p.value.data();
  p.colStride = nz;
  p.rowStride = 1;
  p.maxAbs = passable;
}

double projectedAverage(const SurfaceProblem& p, const std::vector<int>& rows) {
  double sum = 0.0;
  const std::size_t nc = p.columns();
  for (std::size_t c = 0; c < nc; ++c) sum += p.at(c, static_cast<std::size_t>(rows[c]));
  return sum / static_cast<double>(nc);
}

void finishResult(const SurfaceProblem& p, SurfaceResult& r) {
  r.slope = p.kx;
  r.slopeY = p.ky;
  r.slopeAngleDeg = angleFromSlope(p.kx, p.dx, p.dz);
  r.slopeAngleYDeg = p.grid->rank() == 3 ? angleFromSlope(p.ky, p.dy, p.dz) : 0.0;
  r.periodic = p.periodicX;
  r.filledCells = p.filledCells;
  if (!r.admissible) {
    r.rows.clear();
    r.z.clear();
    r.average = kMissing;
    r.projectedAverage = kMissing;
    return;
  }
  r.z.resize(r.rows.size());
  for (std::size_t c = 0; c < r.rows.size(); ++c)
    r.z[c] = p.grid->z.centres[static_cast<std::size_t>(r.rows[c])];
  r.projectedAverage = projectedAverage(p, r.rows);
}

}  // namespace detail
}  // namespace liqcrit
