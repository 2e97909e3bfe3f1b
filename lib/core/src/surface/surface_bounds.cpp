// Cheap bounds on the best projected surface average and the decision built on them.
//
//   layer mean <= planar best (K = 0) <= surface(K) <= column-max mean (K = infinity) <= max P
//
// planar best: any flat row is an admissible surface, so it bounds surface(K) from below;
// column-max mean: a surface takes one cell per column, at most the column's maximum.
// 3D: surfaces constant along y are admissible (their average is the exact 2D optimum of the
// y-averaged field), and dropping the y coupling leaves independent 2D problems per x-row whose
// mean optimum bounds the 3D optimum from above; likewise with x and y swapped.
#include <algorithm>
#include <cmath>

#include "liqcrit/error.hpp"
#include "liqcrit/planar.hpp"
#include "liqcrit/surface_detail.hpp"

namespace liqcrit {

namespace {

using detail::kImpassable;
using detail::SurfaceProblem;

// Best 2D surface average over a derived (z, along) field on grid g given as [k][a] values with
// NaN for impassable cells; `search` carries the slope bound and periodicity of that direction.
double best2D(const Grid& g, std::vector<double>& values, GraphSurfaceSearch2D& search) {
  const SurfaceResult& r = search.run(FieldView{&g, values.data()});
  return r.admissible ? r.average : kImpassable;
}

// A 2D grid of the z axis and one axis along the layer.
Grid zAlong(const Axis& z, const Axis& along) {
  Grid g;
  g.z = z;
  g.x = along;
  return g;
}

void flatAndColumnBounds(const SurfaceProblem& p, SurfaceBounds& b) {
  const std::size_t nc = p.columns();
  b.admissible = true;
  double colSum = 0.0, maxP = kImpassable;
  for (std::size_t c = 0; c < nc; ++c) {
    double m = kImpassable;
    for (std::size_t k = 0; k < p.nz; ++k) m = std::max(m, p.at(c, k));
    if (m == kImpassable) b.admissible = false;
    colSum += m;
    maxP = std::max(maxP, m);
  }
  b.columnMaxMean = b.admissible ? colSum / static_cast<double>(nc) : kMissing;
  b.maxP = maxP == kImpassable ? kMissing : maxP;
  // Flat rows, summed in column order exactly as a K = 0 surface is.
  double best = kImpassable;
  for (std::size_t k = 0; k < p.nz; ++k) {
    double sum = 0.0;
    for (std::size_t c = 0; c < nc; ++c) sum += p.at(c, k);
    best = std::max(best, sum / static_cast<double>(nc));
  }
  b.planarBest = best == kImpassable ? kMissing : best;
}

void threeDBounds(const SurfaceProblem& p, SurfaceBounds& b) {
  const Grid& g = *p.grid;
  const std::size_t nz = p.nz, ny = p.ny, nx = p.nx;
  auto valueOrNaN = [](double v) { return v == kImpassable ? kMissing : v; };
  SurfaceOptions ox;
  ox.slope = p.kx;
  ox.periodic = p.periodicX;
  SurfaceOptions oy;
  oy.slope = p.ky;
  oy.periodic = p.periodicY;
  GraphSurfaceSearch2D sx(ox), sy(oy);
  const Grid gx = zAlong(g.z, g.x), gy = zAlong(g.z, g.y);
  std::vector<double> vx(nz * nx), vy(nz * ny);
  // Invariant surfaces: average over y (resp. x); an impassable cell blocks its whole line.
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t i = 0; i < nx; ++i) {
      double s = 0.0;
      for (std::size_t j = 0; j < ny; ++j) s += p.value[(j * nx + i) * nz + k];
      vx[k * nx + i] = valueOrNaN(s / static_cast<double>(ny));
    }
    for (std::size_t j = 0; j < ny; ++j) {
      double s = 0.0;
      for (std::size_t i = 0; i < nx; ++i) s += p.value[(j * nx + i) * nz + k];
      vy[k * ny + j] = valueOrNaN(s / static_cast<double>(nx));
    }
  }
  const double lx = best2D(gx, vx, sx);
  const double ly = best2D(gy, vy, sy);
  b.invariantLower = std::max(lx, ly) == kImpassable ? kMissing : std::max(lx, ly);
  // Decoupled rows: every x-row (fixed j) alone, and every y-row (fixed i) alone.
  double ux = 0.0, uy = 0.0;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t i = 0; i < nx; ++i)
        vx[k * nx + i] = valueOrNaN(p.value[(j * nx + i) * nz + k]);
    ux += best2D(gx, vx, sx);
  }
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j)
        vy[k * ny + j] = valueOrNaN(p.value[(j * nx + i) * nz + k]);
    uy += best2D(gy, vy, sy);
  }
  const double u = std::min(ux / static_cast<double>(ny), uy / static_cast<double>(nx));
  b.decoupledUpper = u == kImpassable ? kMissing : u;
}

}  // namespace

// flatAndColumnBounds reads through at(): a 2D frame without masked cells is read in place (no
// copy of the map: on 1024 x 1024 the 8 MB copy cost more than the bounds); 3D takes the copy.
SurfaceBounds surfaceBounds(const FieldView& f, const SurfaceOptions& options) {
  SurfaceProblem p;
  detail::resolveProblem(f, options, p, true);
  SurfaceBounds b;
  b.layerMean = computeBasicMetrics(f).mean;
  flatAndColumnBounds(p, b);
  if (p.grid->rank() == 3 && b.admissible) threeDBounds(p, b);
  return b;
}

namespace {
// A bound and the exact optimum sum the same cells in different orders, so they can differ by
// rounding. A bound proves the verdict only when it clears the level by more than that
// (kBoundRoundingRel relative, far above the ~1e-15 a sum of a million cells can drift);
// within it, the exact search decides.
constexpr double kBoundRoundingRel = 1e-12;
bool clearlyAtLeast(double bound, double level) {
  return bound >= level + kBoundRoundingRel * std::abs(level);
}
bool clearlyBelow(double bound, double level) {
  return bound < level - kBoundRoundingRel * std::abs(level);
}
}  // namespace

Decision decide(const FieldView& f, double sigmaN, const SurfaceOptions& options) {
  if (!(sigmaN > 0.0) || !std::isfinite(sigmaN))
    throw InputError("decide: sigma_n=" + std::to_string(sigmaN) + " must be > 0");
  Decision d;
  SurfaceProblem p;
  detail::resolveProblem(f, options, p, true);
  SurfaceBounds b;
  flatAndColumnBounds(p, b);
  d.decided = true;
  if (!b.admissible) {
    d.certificate = "no-admissible-surface";
    return d;
  }
  const bool projected = options.objective == SurfaceObjective::kProjected;
  if (projected) {
    d.lowerBound = b.planarBest;
    d.upperBound = b.columnMaxMean;
    if (!isMissing(b.planarBest) && clearlyAtLeast(b.planarBest, sigmaN)) {
      d.liquefied = true;
      d.certificate = "planar-lower-bound";
      return d;
    }
    if (clearlyBelow(b.columnMaxMean, sigmaN)) {
      d.certificate = "column-max-upper-bound";
      return d;
    }
  }
  if (p.grid->rank() == 3) {
    if (projected) {
      threeDBounds(p, b);
      if (!isMissing(b.invariantLower)) d.lowerBound = std::max(d.lowerBound, b.invariantLower);
      if (!isMissing(b.decoupledUpper)) d.upperBound = std::min(d.upperBound, b.decoupledUpper);
      if (!isMissing(b.invariantLower) && clearlyAtLeast(b.invariantLower, sigmaN)) {
        d.liquefied = true;
        d.certificate = "invariant-lower-bound";
        return d;
      }
      if (!isMissing(b.decoupledUpper) && clearlyBelow(b.decoupledUpper, sigmaN)) {
        d.certificate = "decoupled-upper-bound";
        return d;
      }
    }
    d.decided = false;
    d.certificate = "undecided";
    return d;
  }
  d.surface = searchSurface2D(f, options);
  d.certificate = "exact-search";
  d.liquefied = d.surface->admissible && d.surface->average >= sigmaN;
  if (d.surface->admissible) d.lowerBound = d.upperBound = d.surface->average;
  return d;
}

}  // namespace liqcrit
