// The null test of one map's surface excess over its plane against surrogate maps
// (surrogates.hpp ExcessTester).
#include <algorithm>

#include "liqcrit/criteria_core.hpp"
#include "liqcrit/surface.hpp"
#include "liqcrit/surrogates/surrogates.hpp"

namespace liqcrit::surrogates {

namespace {

// The q-quantile of v (sorted in place), interpolated linearly between order statistics.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

struct ExcessTester::Impl {
  const Grid* grid;
  SurrogateMaker maker;
  std::unique_ptr<Criterion> planar = makePlanarCriterion();
  std::unique_ptr<Criterion> surface = makeSurfaceCriterion2D(SurfaceOptions{}, false);
  std::vector<double> buffer;
  Impl(const Grid& g, SurrogateOptions o) : grid(&g), maker(g.nz(), g.nx(), o) {}
};

ExcessTester::ExcessTester(const Grid& grid, SurrogateOptions options)
    : impl_(std::make_unique<Impl>(grid, options)) {}
ExcessTester::~ExcessTester() = default;

ExcessTest ExcessTester::test(const double* values, double sigmaN, double tolerance, int surrogates,
                              Rng& rng) {
  Impl& m = *impl_;
  const CriterionContext ctx{sigmaN, tolerance};
  ExcessTest t;
  t.plane = m.planar->evaluate(FieldView{m.grid, values}, ctx).best;
  t.surface = m.surface->evaluate(FieldView{m.grid, values}, ctx).best;
  t.excess = (t.surface - t.plane) / sigmaN;
  std::size_t above = 0;
  for (int n = 0; n < surrogates; ++n) {
    const Draw d = m.maker.make(values, rng, m.buffer);
    t.collapsed += d.collapsed;
    const FieldView v{m.grid, m.buffer.data()};
    const double p = m.planar->evaluate(v, ctx).best, s = m.surface->evaluate(v, ctx).best;
    const double e = (s - p) / sigmaN;
    t.surrogateExcess.push_back(e);
    t.mean += e / surrogates;
    above += e >= t.excess;
    t.liquefiedShare += (sigmaN - s <= tolerance * sigmaN) / static_cast<double>(surrogates);
  }
  t.rank = 1 + above;
  t.pValue = static_cast<double>(t.rank) / (surrogates + 1.0);
  std::vector<double> v = t.surrogateExcess;
  t.q05 = quantile(v, 0.05), t.q50 = quantile(v, 0.5), t.q95 = quantile(v, 0.95);
  return t;
}

}  // namespace liqcrit::surrogates
