// validate --sensitivity (sensitivity.hpp).
#include "liqcrit/validation/sensitivity.hpp"

#include <cmath>

#include "liqcrit/validation/validation.hpp"

namespace liqcrit::validation {

namespace {

// The runs' liquefied series at another tolerance, from their peaks (as readRunSeries does).
std::vector<RunSeries> atTolerance(std::vector<RunSeries> runs, double tolerance) {
  for (RunSeries& r : runs)
    for (std::size_t c = 0; c < r.peak.size(); ++c)
      for (std::size_t k = 0; k < r.peak[c].size(); ++k)
        r.liquefied[c][k] =
            std::isfinite(r.peak[c][k]) && verdict(r.peak[c][k], r.sigmaN, tolerance).liquefied;
  return runs;
}

SensitivityRow rowOf(const std::string& parameter, double value, const std::vector<RunSeries>& runs,
                     const ValidationOptions& o) {
  SensitivityRow row;
  row.parameter = parameter;
  row.value = value;
  const ValidationResult v = validateRuns(runs, o);
  row.events = static_cast<double>(v.events.size());
  for (const CriterionResult& c : v.criteria) {
    SensitivityRow::Headline* h = c.name == "planar"    ? &row.plane
                                  : c.name == "surface" ? &row.surface
                                                        : nullptr;
    if (h) *h = {c.recall.value, c.baseRate, c.lift.value};
  }
  return row;
}

}  // namespace

std::vector<SensitivityRow> sensitivityOf(const std::vector<RunSeries>& runs,
                                          const ValidationOptions& options) {
  ValidationOptions base = options;  // point values only: no nulls, the fewest replicates
  base.null = "none";
  base.boot = 10;
  base.roc = base.leads = base.runBootstrap = base.sensitivity = false;
  std::vector<SensitivityRow> rows;
  for (double w : {0.5e-3, 1e-3, 2e-3, 5e-3}) {
    ValidationOptions o = base;
    o.window = w;
    rows.push_back(rowOf("window", w, runs, o));
  }
  for (double m : {0.005, 0.01, 0.02, 0.05}) {
    ValidationOptions o = base;
    o.muThreshold = m;
    rows.push_back(rowOf("mu_threshold", m, runs, o));
  }
  for (double t : {0.0, 0.02, 0.04, 0.1}) {
    ValidationOptions o = base;
    o.tolerance = t;
    rows.push_back(rowOf("tolerance", t, atTolerance(runs, t), o));
  }
  for (double d : {0.0, 2e-3, 5e-3, 10e-3}) {
    ValidationOptions o = base;
    o.decluster = d;
    rows.push_back(rowOf("decluster", d, runs, o));
  }
  return rows;
}

}  // namespace liqcrit::validation
