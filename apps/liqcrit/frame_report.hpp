// Everything `analyze` computes for one frame; shared by the table, JSON, netCDF and figure
// outputs so that each metric is computed once.
#pragma once

#include <cstddef>
#include <optional>

#include "liqcrit/field.hpp"
#include "liqcrit/percolation.hpp"
#include "liqcrit/planar.hpp"
#include "liqcrit/surface.hpp"

namespace liqcrit::app {

// The surface criterion for one surface: an admissible surface whose average reaches sigma_n,
// and its margin (average - sigma_n) / sigma_n.
inline bool surfaceLiquefied(const SurfaceResult& s, double sigmaN) {
  return s.admissible && s.average >= sigmaN;
}
inline double surfaceMargin(const SurfaceResult& s, double sigmaN) {
  return (s.average - sigmaN) / sigmaN;
}

struct FrameReport {
  std::size_t index = 0;
  std::optional<double> time;
  double sigmaN = 0.0;
  BasicMetrics basic;
  PlanarResult planar;
  std::optional<SurfaceResult> surface;  // exact best surface (projected average)
  std::optional<Decision> decision;      // --decide: the surface criterion by certificates
  std::optional<SurfaceResult> arc;      // arc-length-weighted diagnostic
  std::optional<PercolationResult> percolation;

  // The exact best surface, whether from the search or from the decision's exact fallback.
  const SurfaceResult* bestSurface() const {
    if (surface) return &*surface;
    if (decision && decision->surface) return &*decision->surface;
    return nullptr;
  }

  bool surfaceLiquefied() const {
    if (decision) return decision->liquefied;
    return surface && app::surfaceLiquefied(*surface, sigmaN);
  }
};

}  // namespace liqcrit::app
