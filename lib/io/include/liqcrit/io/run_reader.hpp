// Reading the series and attributes of a simulator run file (liqcrit_schema "run", written by
// `liqcrit simulate`; docs/simulator.md lists its variables), or of any netCDF file laid out the
// same way (one record dimension, 1D series over it).
//
// This is the door through which validate, study and Python read run files: nothing outside
// liqcrit_io calls the netCDF library. Pressure maps of a run are read with openFrames().
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace liqcrit::io {

class RunReader {
 public:
  // Opens `path` for reading. Throws InputError "run PATH: cannot open (not a netCDF run
  // file?)" when netCDF cannot open it. What the file is (schema()) is for the caller to check.
  explicit RunReader(const std::string& path);
  ~RunReader();
  RunReader(const RunReader&) = delete;
  RunReader& operator=(const RunReader&) = delete;

  const std::string& path() const { return path_; }
  // The file's liqcrit_schema attribute ("run", "results", "validation", "study"), if any.
  std::optional<std::string> schema() const;

  bool hasVariable(const std::string& name) const;
  // A 1D variable as doubles, as stored (run files are written unpacked), or nullopt when the
  // file has no such variable. Throws InputError naming the file and the variable when
  // it is not 1D or cannot be read.
  std::optional<std::vector<double>> series(const std::string& name) const;
  // Global attributes: a number (the first value of a numeric attribute) or a text.
  std::optional<double> numberAttribute(const std::string& name) const;
  std::optional<std::string> textAttribute(const std::string& name) const;
  // sigma_n (Pa) from the global attributes `sigma_n` and `sigma_n_units` (units default to Pa;
  // a text such as "2.4 MPa" is accepted), as analyze reads it. nullopt without the attribute.
  std::optional<double> sigmaN() const;

 private:
  std::string path_;
  int ncid_ = -1;
};

}  // namespace liqcrit::io
