// In-run criteria (in_run_criteria.hpp): the core's criteria on one pressure map.
#include "in_run_criteria.hpp"

#include <cmath>

#include "liqcrit/criteria_core.hpp"
#include "liqcrit/surface.hpp"

namespace liqcrit::sim {

InRunCriteria::InRunCriteria(std::size_t nz, std::size_t nx, double dz, double dx, int slope)
    : grid_(Grid::uniform2D(nz, nx, dz, dx, true)) {
  SurfaceOptions so;
  so.slope = slope;
  criteria_.push_back(makeMeanCriterion());
  criteria_.push_back(makeMaxCriterion());
  criteria_.push_back(makePlanarCriterion());
  criteria_.push_back(makeSurfaceCriterion2D(so, false));
}

std::array<double, InRunCriteria::kCount> InRunCriteria::evaluate(const std::vector<double>& map,
                                                                  double sigmaN) {
  if (!lastMap_.empty() && sigmaN == lastSigmaN_ && map == lastMap_) return lastBest_;
  std::array<double, kCount> best{};
  const FieldView f{&grid_, map.data()};
  const CriterionContext c{sigmaN};
  for (std::size_t k = 0; k < kCount; ++k) {
    records_[k] = criteria_[k]->evaluate(f, c);
    best[k] = records_[k].best;
  }
  lastMap_ = map;
  lastSigmaN_ = sigmaN;
  lastBest_ = best;
  return best;
}

namespace {
// The integer-valued field `name` of criterion k's last record (NaN: missing).
const std::vector<double>& fieldOf(const Criterion& c, const CriterionRecord& r,
                                   const std::string& name) {
  static const std::vector<double> none;
  const std::vector<double>* v = r.field(c.fields(), name);
  return v ? *v : none;
}
}  // namespace

int InRunCriteria::planeRow() const {
  const std::vector<double>& v = fieldOf(*criteria_[2], records_[2], "best_row");
  return v.empty() || std::isnan(v[0]) ? -1 : static_cast<int>(v[0]);
}

std::vector<int> InRunCriteria::surfaceRows(bool* periodic) const {
  const std::vector<double>& rows = fieldOf(*criteria_[3], records_[3], "rows");
  const std::vector<double>& closed = fieldOf(*criteria_[3], records_[3], "periodic");
  std::vector<int> out;
  for (double r : rows) {
    if (std::isnan(r)) return {};
    out.push_back(static_cast<int>(r));
  }
  if (periodic) *periodic = !closed.empty() && closed[0] == 1.0;
  return out;
}

}  // namespace liqcrit::sim
