// The layer mean and the maximum as criteria (the paper's <P> and max P; docs/physics.md section
// 3).
//   p_mean: best = mean of the valid cells [Pa]; geometry: the count of valid cells
//   p_max:  best = max over valid cells [Pa];    geometry: the centre of the lowest such cell
#include <stdexcept>

#include "liqcrit/criteria_core.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/planar.hpp"

namespace liqcrit {

namespace {

void requireValid(const BasicMetrics& b) {
  if (b.validCells == 0) throw InputError("every cell of the frame is missing");
}

class MeanCriterion final : public Criterion {
 public:
  const std::string& name() const override { return name_; }
  const std::string& longName() const override { return longName_; }
  const std::vector<FieldSpec>& fields() const override { return specs_; }
  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    const BasicMetrics b = computeBasicMetrics(f);
    requireValid(b);
    CriterionRecord r;
    r.name = name_;
    r.best = b.mean;
    const Verdict v = verdict(r.best, c.sigmaN, c.tolerance);
    r.margin = v.margin;
    r.effectiveStress = v.effectiveStress;
    r.liquefied = v.liquefied;
    r.fields = {{static_cast<double>(b.validCells)}};
    return r;
  }

 private:
  std::string name_ = "p_mean", longName_ = "layer mean pore pressure";
  std::vector<FieldSpec> specs_{{"valid_cells",
                                 FieldShape::kScalar,
                                 FieldKind::kInteger,
                                 "1",
                                 "valid (unmasked) cells",
                                 {},
                                 0}};
};

class MaxCriterion final : public Criterion {
 public:
  const std::string& name() const override { return name_; }
  const std::string& longName() const override { return longName_; }
  const std::vector<FieldSpec>& fields() const override { return specs_; }
  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    const BasicMetrics b = computeBasicMetrics(f);
    requireValid(b);
    CriterionRecord r;
    r.name = name_;
    r.best = b.max;
    const Verdict v = verdict(r.best, c.sigmaN, c.tolerance);
    r.margin = v.margin;
    r.effectiveStress = v.effectiveStress;
    r.liquefied = v.liquefied;
    const Grid& g = *f.grid;
    r.fields = {{g.z.centres[b.maxK]},
                {g.rank() == 3 ? g.y.centres[b.maxJ] : kMissing},
                {g.x.centres[b.maxI]},
                {static_cast<double>(b.maxK)}};
    return r;
  }

 private:
  std::string name_ = "p_max", longName_ = "maximum pore pressure";
  std::vector<FieldSpec> specs_{
      {"z", FieldShape::kScalar, FieldKind::kReal, "m", "height of the maximum", {}, 0},
      {"y", FieldShape::kScalar, FieldKind::kReal, "m", "y of the maximum", {}, 3},
      {"x", FieldShape::kScalar, FieldKind::kReal, "m", "x of the maximum", {}, 0},
      {"row", FieldShape::kScalar, FieldKind::kInteger, "1", "row of the maximum", {}, 0}};
};

class PlanarCriterion final : public Criterion {
 public:
  const std::string& name() const override { return name_; }
  const std::string& longName() const override { return longName_; }
  const std::vector<FieldSpec>& fields() const override { return specs_; }
  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    const double level = liquefactionLevel(c.sigmaN, c.tolerance);
    const PlanarResult p = computePlanar(f, level);
    CriterionRecord r;
    r.name = name_;
    r.best = p.bestAverage;
    const Verdict v = verdict(r.best, c.sigmaN, c.tolerance);
    r.margin = v.margin;
    r.effectiveStress = v.effectiveStress;
    r.liquefied = v.liquefied;
    std::vector<double> iv;
    for (const ZInterval& z : p.intervals) iv.insert(iv.end(), {z.begin, z.end});
    const bool found = !isMissing(p.bestAverage);
    r.fields = {
        {found ? static_cast<double>(p.bestRow) : kMissing}, {p.bestZ}, p.profile, std::move(iv)};
    return r;
  }

 private:
  std::string name_ = "planar", longName_ = "best horizontal-plane average pore pressure";
  std::vector<FieldSpec> specs_{
      {"best_row", FieldShape::kScalar, FieldKind::kInteger, "1", "row of the best plane", {}, 0},
      {"best_z", FieldShape::kScalar, FieldKind::kReal, "m", "height of the best plane", {}, 0},
      {"profile",
       FieldShape::kRows,
       FieldKind::kReal,
       "Pa",
       "horizontal-plane average pore pressure <P>_h(z)",
       {},
       0},
      {"intervals",
       FieldShape::kIntervals,
       FieldKind::kReal,
       "m",
       "z-intervals where <P>_h(z) >= sigma_n (1 - tolerance)",
       {},
       0}};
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
