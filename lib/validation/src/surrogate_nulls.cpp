// The map nulls (validation.hpp): on every pressure frame but the first, the best surface's
// excess over the best plane against that of surrogate maps made by liqcrit::surrogates
// (surrogates.hpp says what each keeps and destroys):
//   shuffle-rows  each row shifted circularly at random (biased where rows are correlated:
//                 docs/validation.md gives the measurement)
//   phase         multivariate phase randomisation, with a rank p-value per frame
//   iaaft         multivariate IAAFT (each row's values kept), likewise, counting collapses
#include <memory>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/criteria_core.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surface.hpp"
#include "liqcrit/surrogates/surrogates.hpp"
#include "liqcrit/validation/validation.hpp"

namespace liqcrit::validation {

namespace {

// Calls f(grid, frame, run, first) for every pore_pressure frame but the first (the prepared
// packing) of every run with a fluid, coarse-grained as the run's in-run criteria were
// (RunSeries::coarseGrain); `first`: the run's first such frame (a new grid).
template <class PerFrame>
void forEachMap(const std::vector<RunSeries>& runs, PerFrame f) {
  for (const RunSeries& r : runs) {
    if (r.dry) continue;  // no maps
    io::ReadOptions ro;
    ro.variable = "pore_pressure";
    std::unique_ptr<io::FrameSource> src = io::openFrames(r.path, ro);
    const Grid& g = src->grid();
    if (g.rank() != 2) throw InputError("run " + r.path + ": pore_pressure is not 2D");
    std::vector<double> scaled;
    for (std::size_t fr = 1; fr < src->frameCount(); ++fr) {
      Frame frame = src->read(fr);
      if (!r.coarseGrain.isNone()) {  // at the scale of the run's in-run criteria
        coarseGrain(r.coarseGrain, frame.view(g), scaled);
        frame.values.swap(scaled);
      }
      f(g, frame, r, fr == 1);
    }
  }
}

// Sums over frames -> means.
void meansOverFrames(SurrogateNullResult& fn) {
  if (fn.frames == 0) return;
  fn.realExcess /= fn.frames, fn.nullExcess /= fn.frames, fn.realLiquefied /= fn.frames;
  fn.nullLiquefied /= fn.frames, fn.planeLiquefied /= fn.frames;
}

}  // namespace

RowShuffleResult rowShuffleNull(const std::vector<RunSeries>& runs, const ValidationOptions& o) {
  RowShuffleResult fn;
  fn.shufflesPerFrame = o.shuffleDraws;
  Rng srng(o.seed, 0x73687566);  // "shuf"
  std::unique_ptr<Criterion> planar, surface;
  std::unique_ptr<surrogates::SurrogateMaker> maker;
  std::vector<double> shuffled;
  forEachMap(runs, [&](const Grid& g, const Frame& fr, const RunSeries& r, bool first) {
    if (first) {  // criteria and maker per run, for its grid
      planar = makePlanarCriterion();
      surface = makeSurfaceCriterion2D(SurfaceOptions{}, false);
      maker = std::make_unique<surrogates::SurrogateMaker>(
          g.nz(), g.nx(), surrogates::SurrogateOptions{surrogates::Method::kShuffleRows});
    }
    const CriterionContext ctx{r.sigmaN, o.tolerance};
    const auto liquefied = [&](double best) {
      return verdict(best, r.sigmaN, o.tolerance).liquefied;
    };
    const double p = planar->evaluate(fr.view(g), ctx).best;
    const double s = surface->evaluate(fr.view(g), ctx).best;
    double nullS = 0, nullL = 0;
    for (int m = 0; m < o.shuffleDraws; ++m) {
      maker->make(fr.values.data(), srng, shuffled);  // one below(nx) per row, as before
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
  });
  meansOverFrames(fn);
  return fn;
}

SurrogateNullResult phaseNull(const std::vector<RunSeries>& runs, const ValidationOptions& o) {
  return surrogateNull(runs, o, surrogates::Method::kPhase);
}

SurrogateNullResult surrogateNull(const std::vector<RunSeries>& runs, const ValidationOptions& o,
                                  surrogates::Method method) {
  SurrogateNullResult fn;
  fn.shufflesPerFrame = o.phaseDraws;
  // Own streams: "phas" and "iaaf", so that each null's draws do not depend on the others.
  Rng prng(o.seed, method == surrogates::Method::kIaaft ? 0x69616166 : 0x70686173);
  std::unique_ptr<surrogates::ExcessTester> tester;
  double atMost05 = 0, pSum = 0;
  forEachMap(runs, [&](const Grid& g, const Frame& fr, const RunSeries& r, bool first) {
    if (first)  // the run's grid
      tester = std::make_unique<surrogates::ExcessTester>(g, surrogates::SurrogateOptions{method});
    const surrogates::ExcessTest t =
        tester->test(fr.values.data(), r.sigmaN, o.tolerance, o.phaseDraws, prng);
    const auto liquefied = [&](double best) {
      return verdict(best, r.sigmaN, o.tolerance).liquefied;
    };
    fn.frames += 1;
    fn.realExcess += t.excess;
    fn.nullExcess += t.mean;
    fn.realLiquefied += liquefied(t.surface);
    fn.nullLiquefied += t.liquefiedShare;
    fn.planeLiquefied += liquefied(t.plane);
    atMost05 += t.pValue <= 0.05;
    fn.collapsed += static_cast<double>(t.collapsed);
    pSum += t.pValue;
  });
  if (fn.frames > 0) fn.shareP05 = atMost05 / fn.frames, fn.meanP = pSum / fn.frames;
  meansOverFrames(fn);
  return fn;
}

}  // namespace liqcrit::validation
