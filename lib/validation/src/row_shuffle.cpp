// The row-shuffle null (validation.hpp): on every pressure frame, the best surface of the map
// against the best surface of maps with each row shifted circularly at random. Row means, hence
// the best plane, are unchanged, while the vertical structure that a connected surface could
// follow is destroyed. docs/validation.md states its bias on fields whose rows are correlated.
#include <memory>

#include "liqcrit/criteria_core.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surface.hpp"
#include "liqcrit/validation/validation.hpp"

namespace liqcrit::validation {

RowShuffleResult rowShuffleNull(const std::vector<RunSeries>& runs, const ValidationOptions& o) {
  RowShuffleResult fn;
  fn.shufflesPerFrame = o.shuffleDraws;
  Rng srng(o.seed, 0x73687566);  // "shuf"
  for (const RunSeries& r : runs) {
    if (r.dry) continue;  // no maps
    io::ReadOptions ro;
    ro.variable = "pore_pressure";
    std::unique_ptr<io::FrameSource> src = io::openFrames(r.path, ro);
    const Grid& g = src->grid();
    if (g.rank() != 2) throw InputError("run " + r.path + ": pore_pressure is not 2D");
    std::unique_ptr<Criterion> planar = makePlanarCriterion();
    std::unique_ptr<Criterion> surface = makeSurfaceCriterion2D(SurfaceOptions{}, false);
    const CriterionContext ctx{r.sigmaN, o.tolerance};
    const auto liquefied = [&](double best) {
      return verdict(best, r.sigmaN, o.tolerance).liquefied;
    };
    std::vector<double> shuffled;
    for (std::size_t f = 1; f < src->frameCount(); ++f) {  // frame 0: the prepared packing
      const Frame fr = src->read(f);
      const double p = planar->evaluate(fr.view(g), ctx).best;
      const double s = surface->evaluate(fr.view(g), ctx).best;
      double nullS = 0, nullL = 0;
      const std::size_t nz = g.nz(), nx = g.nx();
      shuffled.resize(fr.values.size());
      for (int m = 0; m < o.shuffleDraws; ++m) {
        for (std::size_t k = 0; k < nz; ++k) {
          const std::size_t shift = srng.below(nx);
          for (std::size_t i = 0; i < nx; ++i)
            shuffled[k * nx + (i + shift) % nx] = fr.values[k * nx + i];
        }
        const double ns = surface->evaluate(FieldView{&g, shuffled.data()}, ctx).best;
        nullS += ns;
        nullL += liquefied(ns);
      }
      fn.frames += 1;
      fn.realExcess += (s - p) / r.sigmaN;
      fn.nullExcess += (nullS / o.shuffleDraws - p) / r.sigmaN;
      fn.realLiquefied += liquefied(s);
      fn.nullLiquefied += nullL / o.shuffleDraws;
      fn.planeLiquefied += liquefied(p);
    }
  }
  // Sums over frames -> means.
  if (fn.frames > 0) {
    fn.realExcess /= fn.frames, fn.nullExcess /= fn.frames, fn.realLiquefied /= fn.frames;
    fn.nullLiquefied /= fn.frames, fn.planeLiquefied /= fn.frames;
  }
  return fn;
}

}  // namespace liqcrit::validation
