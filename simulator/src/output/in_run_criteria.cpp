// In-run criteria (in_run_criteria.hpp): the core's criteria on one pressure map.
#include "in_run_criteria.hpp"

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
  std::array<double, kCount> best{};
  const FieldView f{&grid_, map.data()};
  const CriterionContext c{sigmaN};
  for (std::size_t k = 0; k < kCount; ++k) best[k] = criteria_[k]->evaluate(f, c).best;
  return best;
}

}  // namespace liqcrit::sim
