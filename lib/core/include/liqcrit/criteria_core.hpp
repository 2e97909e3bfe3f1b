// The criteria of the core library (liqcrit/criterion.hpp for the record and the verdict).
// Each factory returns a Criterion set up for one grid; liqcrit/criteria.hpp (target
// liqcrit_criteria) holds the list that the applications use, with the 3D surface added.
//
//   p_mean       layer mean <P> of the valid cells                        (the paper's <P>)
//   p_max        the largest cell value and its cell                        (the paper's max P)
//   planar       best horizontal plane max_k <P>_h(z_k), its profile and the z-intervals where
//                the profile reaches sigma_n (1 - tolerance)                (eq. Criterion2)
//   surface      exact best graph surface within the slope bound (projected average), or,
//                with `decide`, the verdict proven by bounds, searched only when they cannot
//   arc          the same family with arc-length weights (2D diagnostic)
//   percolation  the percolation level: the highest t for which {P >= t} separates the bottom
//                of the layer from its top (liqcrit/percolation.hpp); it percolates at sigma_n
//                (1 - tolerance) exactly when the level reaches that value
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include "liqcrit/criterion.hpp"
#include "liqcrit/surface.hpp"

namespace liqcrit {

std::unique_ptr<Criterion> makeMeanCriterion();
std::unique_ptr<Criterion> makeMaxCriterion();
std::unique_ptr<Criterion> makePlanarCriterion();
std::unique_ptr<Criterion> makePercolationCriterion();

// The surface criteria share one record layout (surfaceFieldSpecs) whatever the search behind
// them: the exact search, or the bound-based decision with the exact search as its fallback.
struct SurfaceSearch {
  std::function<SurfaceResult(const FieldView&)> search;           // the exact search
  std::function<Decision(const FieldView&, double level)> decide;  // set: decision mode
};
const std::vector<FieldSpec>& surfaceFieldSpecs();
std::unique_ptr<Criterion> makeSurfaceCriterion(std::string name, std::string longName,
                                                SurfaceSearch search);
// The 2D searches of the core: the projected surface (exact, or decided when `decide`) and the
// arc-length diagnostic. Options are validated here.
std::unique_ptr<Criterion> makeSurfaceCriterion2D(const SurfaceOptions& options, bool decide);
std::unique_ptr<Criterion> makeArcCriterion(const SurfaceOptions& options);

// The percolation level of a frame (Pa): the largest t such that S(t) = {valid cells, P >= t}
// separates the bottom row from the top one, i.e. the least, over the face-connected paths from
// the bottom row to the top row, of the largest value on the path (masked cells count as -inf).
// NaN when masked cells alone join the two rows. percolates(f, t).percolates == (t <= level).
// The queue of the bottleneck search: a radix heap on large maps, a binary heap on small ones
// (kAuto: below 4096 cells); both give the same level.
enum class PercolationQueue { kAuto, kBinaryHeap, kRadixHeap };
double percolationLevel(const FieldView& f, PercolationQueue queue = PercolationQueue::kAuto);

}  // namespace liqcrit
