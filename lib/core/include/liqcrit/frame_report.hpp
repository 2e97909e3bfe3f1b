// Everything the criteria compute for one frame: their records, in the criteria's order.
// analyze's table, JSON, netCDF and figure, and validate's event map, all read these records.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/criterion.hpp"
#include "liqcrit/field.hpp"

namespace liqcrit {

struct FrameReport {
  std::size_t index = 0;
  std::optional<double> time;
  double sigmaN = 0.0;
  double tolerance = kDefaultTolerance;
  std::vector<const Criterion*> criteria;  // same order as records
  std::vector<CriterionRecord> records;

  const CriterionRecord* find(const std::string& name) const {
    for (const CriterionRecord& r : records)
      if (r.name == name) return &r;
    return nullptr;
  }
  // Field `field` of criterion `name` (nullptr when either is absent).
  const std::vector<double>* field(const std::string& name, const std::string& field) const {
    for (std::size_t c = 0; c < records.size(); ++c)
      if (records[c].name == name) return records[c].field(criteria[c]->fields(), field);
    return nullptr;
  }
  // The category name a category field holds ("" when absent or missing).
  std::string category(const std::string& name, const std::string& fieldName) const {
    for (std::size_t c = 0; c < records.size(); ++c) {
      if (records[c].name != name) continue;
      const auto& specs = criteria[c]->fields();
      for (std::size_t s = 0; s < specs.size() && s < records[c].fields.size(); ++s) {
        const std::vector<double>& v = records[c].fields[s];
        if (specs[s].name == fieldName && !v.empty() && !isMissing(v[0]))
          return specs[s].categories.at(static_cast<std::size_t>(v[0]));
      }
    }
    return "";
  }
  double scalar(const std::string& name, const std::string& fieldName) const {
    const std::vector<double>* v = field(name, fieldName);
    return v && !v->empty() ? (*v)[0] : kMissing;
  }
};

}  // namespace liqcrit
