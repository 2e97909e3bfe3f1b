// The list of criteria: one table that the command line, the writers, the simulator and the
// Python module all read. A new criterion is its core file, one entry in criterionList()
// (src/criteria_list.cpp) and its tests; every output then carries its record.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "liqcrit/criterion.hpp"
#include "liqcrit/surface.hpp"

namespace liqcrit {

struct CriteriaOptions {
  SurfaceOptions surface;  // slope bound, mask policy, periodicity override
  bool decide = false;     // surface criterion by bounds first (exact search only when needed)
};

struct CriterionEntry {
  std::string name;     // the --criteria name and the output prefix
  std::string summary;  // one line for --help
  int rank = 0;         // 0: 2D and 3D maps; 2: 2D only
  bool always = false;  // computed whatever the selection (cheap, and the table's anchors)
  bool byDefault = false;
  std::function<std::unique_ptr<Criterion>(const Grid&, const CriteriaOptions&)> make;
  // In simulator runs: the series of its best average at each record ("" when runs do not
  // compute it). `runSeries + "_peak"` is the largest of the in-run evaluations since the
  // previous record, the series that validate scores.
  std::string runSeries = {};
  // A sufficient criterion (the paper's: a separating set whose average reaches sigma_n): its
  // verdict goes to analyze's `liquefied` column. The others (the layer mean, the largest
  // cell) are diagnostics, shown apart as reaching sigma_n or not.
  bool sufficient = false;
};

const std::vector<CriterionEntry>& criterionList();

// The entry named `name`; throws InputError for an unknown name.
const CriterionEntry& criterionEntry(const std::string& name);

// The criteria that simulator runs evaluate in-run (those with a runSeries), in list order.
std::vector<std::string> inRunCriteria();

// Parses a comma list of names ("all": every criterion defined for `rank`; empty: the default
// set) into the names to compute, in list order, the `always` ones included. Throws InputError
// naming an unknown name or one not defined for the rank.
std::vector<std::string> selectCriteria(const std::string& list, int rank);

// The criteria `names` set up for `grid` (options validated).
std::vector<std::unique_ptr<Criterion>> makeCriteria(const std::vector<std::string>& names,
                                                     const Grid& grid,
                                                     const CriteriaOptions& options);

// Every criterion's record for one frame, in the criteria's order.
std::vector<CriterionRecord> evaluateCriteria(std::vector<std::unique_ptr<Criterion>>& criteria,
                                              const FieldView& f, const CriterionContext& c);

}  // namespace liqcrit
