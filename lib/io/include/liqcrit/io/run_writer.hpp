// RunWriter: a generic, incremental CF netCDF-4 writer for simulator runs.
//
// Define dimensions (length 0 = unlimited, i.e. a record dimension such as `time` or `frame`)
// and variables with their CF attributes, then append records one at a time. Every record
// call can be followed by sync() (nc_sync), so a run that is killed leaves a valid file that
// holds every record written so far. Definitions may be added after data was written (the
// file re-enters define mode as netCDF-4 allows), so later stages can add their variables.
//
//   io::RunWriter w("run.nc", "run");
//   w.addDimension("time", 0);
//   io::VariableSpec v;  v.name = "mu_a";  v.dims = {"time"};  v.units = "1";
//   w.addVariable(v);
//   w.setAttribute("seed", 7LL);
//   w.writeRecord("mu_a", 0, {{0.3}});  w.sync();
//
// Values are given as double and converted by netCDF to the variable's type. Errors throw
// liqcrit::InputError naming the file and the variable.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace liqcrit::io {

enum class VarType { kDouble, kFloat, kInt, kByte, kString };  // kString: NC_STRING

struct VariableSpec {
  std::string name;
  std::vector<std::string> dims;  // outermost first; a record dimension must come first
  VarType type = VarType::kDouble;
  std::string units;                                            // CF `units` (empty: none)
  std::string longName;                                         // CF `long_name`
  std::string standardName;                                     // CF `standard_name` (empty: none)
  std::vector<std::pair<std::string, std::string>> attributes;  // further text attributes
  bool fill = true;  // set _FillValue (NaN for float types, the netCDF default otherwise)
  std::optional<long long> integerFill;  // _FillValue of an integer variable (e.g. -1)
};

// A double variable with its CF units and long name, the rest as VariableSpec's defaults.
inline VariableSpec doubleVariable(std::string name, std::vector<std::string> dims,
                                   std::string units, std::string longName) {
  VariableSpec v;
  v.name = std::move(name);
  v.dims = std::move(dims);
  v.units = std::move(units);
  v.longName = std::move(longName);
  return v;
}

class RunWriter {
 public:
  // Creates (overwrites) a netCDF-4 file carrying liqcrit_schema = `schema` and its
  // liqcrit_schema_version (liqcrit/io/schema.hpp).
  RunWriter(const std::string& path, const std::string& schema);
  ~RunWriter();  // closes; never throws
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void addDimension(const std::string& name, std::size_t length);
  void addVariable(const VariableSpec& spec);
  void setAttribute(const std::string& name, const std::string& value);  // global attributes
  void setAttribute(const std::string& name, double value);
  void setAttribute(const std::string& name, long long value);
  void setVariableAttribute(const std::string& var, const std::string& name,
                            const std::string& value);
  void setVariableAttribute(const std::string& var, const std::string& name, double value);
  // A numeric attribute array in the variable's own type (e.g. CF flag_values).
  void setVariableAttribute(const std::string& var, const std::string& name,
                            std::span<const int> values);

  // Whole contents of a variable without a record dimension.
  void write(const std::string& var, std::span<const double> values);
  // Record `record` of a variable whose first dimension is a record dimension; `values`
  // covers the remaining dimensions (row-major).
  void writeRecord(const std::string& var, std::size_t record, std::span<const double> values);

  // Element `index` of a one-dimensional text (VarType::kString) variable.
  void writeText(const std::string& var, std::size_t index, const std::string& text);
  void sync();   // flush to disk (nc_sync)
  void close();  // idempotent; marks the file complete (liqcrit_complete = "yes") first
  const std::string& path() const { return path_; }
  bool hasVariable(const std::string& var) const;

 private:
  int varId(const std::string& var) const;
  // The lengths of variable `id`'s dimensions (the record dimension: its records so far).
  std::vector<std::size_t> dimensionLengths(int id, const std::string& var) const;
  void defineMode(bool on);
  void check(int status, const std::string& what) const;

  std::string path_;
  int ncid_ = -1;
  bool defining_ = true;
  // Per variable written by writeRecord: its id and one record's shape (count[0] = 1), looked up
  // once. A variable's id and its fixed dimensions never change once defined, and the record
  // dimension's length is not needed to write a record: the lookups (the unlimited dimension's
  // length scans every variable using it) were a fifth of a series record's cost.
  struct RecordShape {
    int id = -1;
    std::vector<std::size_t> start, count;
    std::size_t values = 1;
  };
  std::unordered_map<std::string, RecordShape> recordShapes_;
};

// Copies into `to` the data of the run file `from` that both define: of the variables over the
// record dimension `time` the first `seriesRecords` records, over `frame` the first
// `frameRecords`, and every other variable whole (continuing a run from a checkpoint).
void copyRunData(const std::string& from, RunWriter& to, std::size_t seriesRecords,
                 std::size_t frameRecords);

}  // namespace liqcrit::io
