// validate's outputs: the table (stdout), JSON (liqcrit_schema "validation") and CF netCDF.
#pragma once

#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "liqcrit/validation/validation.hpp"

namespace liqcrit::validation {

// One variable of the netCDF output, over `criterion` or `event`: the columns that the netCDF
// writer and Python's liqcrit.validate() both take.
struct Column {
  std::string name, longName, units;
  enum class Type { kDouble, kInt, kFlag } type = Type::kDouble;
  std::vector<double> values;
};
std::vector<Column> criterionColumns(const ValidationResult& r);  // one value per criterion
std::vector<Column> eventColumns(const ValidationResult& r);      // one value per event
// The names of the criteria `r` scored, in its order (scoredNames of its runs).
std::vector<std::string> criterionNames(const ValidationResult& r);

void writeTable(std::FILE* out, const ValidationResult& r, const ValidationOptions& o);
// `controls`: the scores of the runs without fluid, scored apart (a `controls` object with its
// runs, events per second, criteria and events); nullptr when there are none beside `r`.
void writeJson(std::ostream& out, const ValidationResult& r, const ValidationOptions& o,
               const ValidationResult* controls = nullptr);
// The controls' table (runs without fluid), printed after the main one.
void writeControlsTable(std::FILE* out, const ValidationResult& controls,
                        const ValidationOptions& o);
// Writes PATH.partial, then renames it onto `path` (a killed run leaves no damaged PATH).
void writeNetcdf(const std::string& path, const ValidationResult& r, const ValidationOptions& o);

}  // namespace liqcrit::validation
