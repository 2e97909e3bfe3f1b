// In-run criteria (in_run_criteria.hpp): the core's criteria on one pressure map.
#include "in_run_criteria.hpp"

#include <cmath>
#include <stdexcept>

#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/surface.hpp"

namespace liqcrit::sim {

namespace {
std::array<std::string, InRunCriteria::kCount> fromList(bool series) {
  const std::vector<std::string> list = inRunCriteria();
  if (list.size() != InRunCriteria::kCount)
    throw std::logic_error("the criteria list has " + std::to_string(list.size()) +
                           " in-run criteria; the simulator keeps " +
                           std::to_string(InRunCriteria::kCount));
  std::array<std::string, InRunCriteria::kCount> out;
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = series ? criterionEntry(list[k]).runSeries : list[k];
  return out;
}
std::size_t positionOf(const std::string& name) {
  const auto& n = InRunCriteria::names();
  for (std::size_t k = 0; k < n.size(); ++k)
    if (n[k] == name) return k;
  throw std::logic_error("the criteria list has no in-run criterion " + name);
}
}  // namespace

const std::array<std::string, InRunCriteria::kCount>& InRunCriteria::names() {
  static const std::array<std::string, kCount> n = fromList(false);
  return n;
}

const std::array<std::string, InRunCriteria::kCount>& InRunCriteria::series() {
  static const std::array<std::string, kCount> s = fromList(true);
  return s;
}

bool InRunCriteria::fluidWritesValue(std::size_t k) {
  return series()[k] == "p_mean" || series()[k] == "p_max";
}

InRunCriteria::InRunCriteria(std::size_t nz, std::size_t nx, double dz, double dx, int slope,
                             const CoarseGrain& coarseGrain)
    : grid_(Grid::uniform2D(nz, nx, dz, dx, true)),
      coarseGrain_(coarseGrain),
      planar_(positionOf("planar")),
      surface_(positionOf("surface")) {
  CriteriaOptions co;
  co.surface.slope = slope;
  const auto& n = names();
  criteria_ = makeCriteria(std::vector<std::string>(n.begin(), n.end()), grid_, co);
}

std::array<double, InRunCriteria::kCount> InRunCriteria::evaluate(const std::vector<double>& map,
                                                                  double sigmaN) {
  if (!lastMap_.empty() && sigmaN == lastSigmaN_ && map == lastMap_) return lastBest_;
  std::array<double, kCount> best{};
  FieldView f{&grid_, map.data()};
  if (!coarseGrain_.isNone()) {
    coarseGrain(coarseGrain_, f, filtered_);
    f.values = filtered_.data();
  }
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
  const std::vector<double>& v = fieldOf(*criteria_[planar_], records_[planar_], "best_row");
  return v.empty() || std::isnan(v[0]) ? -1 : static_cast<int>(v[0]);
}

std::vector<int> InRunCriteria::surfaceRows(bool* periodic) const {
  const std::vector<double>& rows = fieldOf(*criteria_[surface_], records_[surface_], "rows");
  const std::vector<double>& closed = fieldOf(*criteria_[surface_], records_[surface_], "periodic");
  std::vector<int> out;
  for (double r : rows) {
    if (std::isnan(r)) return {};
    out.push_back(static_cast<int>(r));
  }
  if (periodic) *periodic = !closed.empty() && closed[0] == 1.0;
  return out;
}

}  // namespace liqcrit::sim
