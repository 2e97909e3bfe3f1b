// The layer mean, the maximum and the best plane as criteria (the paper's <P>, max P and
// <P>_h(z); docs/physics.md section 3).
//   p_mean: best = mean of the valid cells [Pa];   geometry: the count of valid cells
//   p_max:  best = max over valid cells [Pa];      geometry: the centre of the lowest such cell
//   planar: best = max_k <P>_h(z_k) [Pa];          geometry: best row and z, the profile and
//           the z-intervals where it reaches sigma_n (1 - tolerance)
#include "liqcrit/criteria_core.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/planar.hpp"

namespace liqcrit {

namespace {

using S = FieldShape;
using K = FieldKind;

BasicMetrics validMetrics(const FieldView& f) {
  const BasicMetrics b = computeBasicMetrics(f);
  if (b.validCells == 0) throw InputError("every cell of the frame is missing");
  return b;
}

class MeanCriterion final : public CriterionBase {
 public:
  MeanCriterion()
      : CriterionBase(
            "p_mean", "layer mean pore pressure",
            {{"valid_cells", S::kScalar, K::kInteger, "1", "valid (unmasked) cells", {}, 0}}) {}
  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    const BasicMetrics b = validMetrics(f);
    CriterionRecord r = makeRecord(name(), b.mean, c);
    r.fields = {{static_cast<double>(b.validCells)}};
    return r;
  }
};

class MaxCriterion final : public CriterionBase {
 public:
  MaxCriterion()
      : CriterionBase("p_max", "maximum pore pressure",
                      {{"z", S::kScalar, K::kReal, "m", "height of the maximum", {}, 0},
                       {"y", S::kScalar, K::kReal, "m", "y of the maximum", {}, 3},
                       {"x", S::kScalar, K::kReal, "m", "x of the maximum", {}, 0},
                       {"row", S::kScalar, K::kInteger, "1", "row of the maximum", {}, 0}}) {}
  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    const BasicMetrics b = validMetrics(f);
    CriterionRecord r = makeRecord(name(), b.max, c);
    const Grid& g = *f.grid;
    r.fields = {{g.z.centres[b.maxK]},
                {g.rank() == 3 ? g.y.centres[b.maxJ] : kMissing},
                {g.x.centres[b.maxI]},
                {static_cast<double>(b.maxK)}};
    return r;
  }
};

class PlanarCriterion final : public CriterionBase {
 public:
  PlanarCriterion()
      : CriterionBase("planar", "best horizontal-plane average pore pressure",
                      {{"best_row", S::kScalar, K::kInteger, "1", "row of the best plane", {}, 0},
                       {"best_z", S::kScalar, K::kReal, "m", "height of the best plane", {}, 0},
                       {"profile",
                        S::kRows,
                        K::kReal,
                        "Pa",
                        "horizontal-plane average pore pressure <P>_h(z)",
                        {},
                        0},
                       {"intervals",
                        S::kIntervals,
                        K::kReal,
                        "m",
                        "z-intervals where <P>_h(z) >= sigma_n (1 - tolerance)",
                        {},
                        0}}) {}
  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    const PlanarResult p = computePlanar(f, liquefactionLevel(c.sigmaN, c.tolerance));
    CriterionRecord r = makeRecord(name(), p.bestAverage, c);
    std::vector<double> iv;
    for (const ZInterval& z : p.intervals) iv.insert(iv.end(), {z.begin, z.end});
    const bool found = !isMissing(p.bestAverage);
    r.fields = {
        {found ? static_cast<double>(p.bestRow) : kMissing}, {p.bestZ}, p.profile, std::move(iv)};
    return r;
  }
};

}  // namespace

std::unique_ptr<Criterion> makeMeanCriterion() {
  return std::make_unique<MeanCriterion>();
}
std::unique_ptr<Criterion> makeMaxCriterion() {
  return std::make_unique<MaxCriterion>();
}
std::unique_ptr<Criterion> makePlanarCriterion() {
  return std::make_unique<PlanarCriterion>();
}

}  // namespace liqcrit
