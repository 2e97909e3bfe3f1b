// The verdict and the record accessors (liqcrit/criterion.hpp).
#include "liqcrit/criterion.hpp"

namespace liqcrit {

double liquefactionLevel(double sigmaN, double tolerance) {
  return sigmaN * (1.0 - tolerance);
}

// One comparison decides: best >= sigma_n (1 - tolerance), which is sigma_n - best <=
// tolerance * sigma_n. The bound-based decisions compare against the same level, so a verdict
// proven by a bound and one computed from the exact value cannot disagree by rounding.
Verdict verdict(double best, double sigmaN, double tolerance) {
  Verdict v;
  if (isMissing(best)) return v;
  v.margin = (best - sigmaN) / sigmaN;
  v.effectiveStress = sigmaN - best;
  v.liquefied = best >= liquefactionLevel(sigmaN, tolerance);
  return v;
}

CriterionRecord makeRecord(const std::string& name, double best, const CriterionContext& c) {
  CriterionRecord r;
  r.name = name;
  r.best = best;
  const Verdict v = verdict(best, c.sigmaN, c.tolerance);
  r.margin = v.margin;
  r.effectiveStress = v.effectiveStress;
  r.liquefied = v.liquefied;
  return r;
}

std::size_t intervalSlots(const Grid& grid) {
  return (grid.nz() + 1) / 2;
}

std::size_t fieldSize(FieldShape shape, const Grid& grid) {
  switch (shape) {
    case FieldShape::kScalar:
      return 1;
    case FieldShape::kRows:
      return grid.nz();
    case FieldShape::kColumns:
      return grid.rowCells();
    case FieldShape::kIntervals:
      return 2 * intervalSlots(grid);
  }
  return 1;
}

const std::vector<double>* CriterionRecord::field(const std::vector<FieldSpec>& specs,
                                                  const std::string& fieldName) const {
  for (std::size_t s = 0; s < specs.size() && s < fields.size(); ++s)
    if (specs[s].name == fieldName) return &fields[s];
  return nullptr;
}

}  // namespace liqcrit
