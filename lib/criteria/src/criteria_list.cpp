#include "liqcrit/criteria.hpp"

#include <algorithm>
#include <sstream>

#include "liqcrit/criteria_core.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/surface3d.hpp"

namespace liqcrit {

namespace {

std::unique_ptr<Criterion> makeSurface(const Grid& grid, const CriteriaOptions& o) {
  if (grid.rank() == 2) return makeSurfaceCriterion2D(o.surface, o.decide);
  o.surface.validate();
  SurfaceSearch s;
  const SurfaceOptions so = o.surface;
  s.search = [so](const FieldView& f) { return searchSurface3D(f, so); };
  if (o.decide)
    s.decide = [so](const FieldView& f, double level) { return decide3D(f, level, so); };
  return makeSurfaceCriterion(
      "surface", "best separating-surface average pore pressure (projected, 3D)", std::move(s));
}

}  // namespace

const std::vector<CriterionEntry>& criterionList() {
  // clang-format off
  static const std::vector<CriterionEntry> list{
    {"p_mean", "layer mean <P> (always)", 0, true, true,
     [](const Grid&, const CriteriaOptions&) { return makeMeanCriterion(); }, "p_mean"},
    {"p_max", "maximum P and its cell (always)", 0, true, true,
     [](const Grid&, const CriteriaOptions&) { return makeMaxCriterion(); }, "p_max"},
    {"planar", "best horizontal plane <P>_h(z), profile and intervals (always)", 0, true, true,
     [](const Grid&, const CriteriaOptions&) { return makePlanarCriterion(); }, "planar_best", true},
    {"surface", "exact best surface within the slope bound (3D: minimum cut)", 0, false, true,
     makeSurface, "surface_best", true},
    {"arc", "arc-length-weighted best surface (2D diagnostic)", 2, false, false,
     [](const Grid&, const CriteriaOptions& o) { return makeArcCriterion(o.surface); }, "", true},
    {"percolation", "percolation level of the set P >= t", 0, false, true,
     [](const Grid&, const CriteriaOptions&) { return makePercolationCriterion(); }, "", true},
  };
  // clang-format on
  return list;
}

const CriterionEntry& criterionEntry(const std::string& name) {
  const auto& all = criterionList();
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const CriterionEntry& e) { return e.name == name; });
  if (it == all.end()) throw InputError("unknown criterion '" + shortened(name) + "'");
  return *it;
}

std::vector<std::string> inRunCriteria() {
  std::vector<std::string> names;
  for (const CriterionEntry& e : criterionList())
    if (!e.runSeries.empty()) names.push_back(e.name);
  return names;
}

std::vector<std::string> selectCriteria(const std::string& list, int rank) {
  const auto& all = criterionList();
  std::vector<bool> on(all.size(), false);
  for (std::size_t e = 0; e < all.size(); ++e)
    on[e] = all[e].always ||
            (list.empty() && all[e].byDefault && (all[e].rank == 0 || all[e].rank == rank));
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item == "all") {
      for (std::size_t e = 0; e < all.size(); ++e)
        if (all[e].rank == 0 || all[e].rank == rank) on[e] = true;
      continue;
    }
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const CriterionEntry& e) { return e.name == item; });
    if (it == all.end()) {
      std::string names;
      for (const auto& e : all) names += e.name + ", ";
      throw InputError("--criteria: unknown criterion '" + shortened(item) + "' (expected " +
                       names + "or all)");
    }
    if (it->rank != 0 && it->rank != rank)
      throw InputError("--criteria " + shortened(item) + ": defined for " +
                       std::to_string(it->rank) + "D maps only");
    on[static_cast<std::size_t>(it - all.begin())] = true;
  }
  std::vector<std::string> names;
  for (std::size_t e = 0; e < all.size(); ++e)
    if (on[e]) names.push_back(all[e].name);
  return names;
}

std::vector<std::unique_ptr<Criterion>> makeCriteria(const std::vector<std::string>& names,
                                                     const Grid& grid,
                                                     const CriteriaOptions& options) {
  std::vector<std::unique_ptr<Criterion>> out;
  for (const std::string& n : names) out.push_back(criterionEntry(n).make(grid, options));
  return out;
}

std::vector<CriterionRecord> evaluateCriteria(std::vector<std::unique_ptr<Criterion>>& criteria,
                                              const FieldView& f, const CriterionContext& c) {
  checkFieldLimits(f);
  std::vector<CriterionRecord> out;
  out.reserve(criteria.size());
  for (auto& cr : criteria) out.push_back(cr->evaluate(f, c));
  return out;
}

}  // namespace liqcrit
