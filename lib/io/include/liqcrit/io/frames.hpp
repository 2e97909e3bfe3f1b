// Reading pressure-map series from files: netCDF (classic and netCDF-4), plain HDF5 and CSV.
//
// A FrameSource is opened once (metadata, coordinates, sigma_n) and then reads one frame at a
// time, so a long series never has to fit in memory. Values come back in Pa as double with
// missing cells as NaN (from NaN, _FillValue or missing_value), after scale_factor/add_offset
// and unit conversion (Pa, kPa, MPa, bar). Every problem is an InputError naming the file and the
// variable, dimension or attribute.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/field.hpp"

namespace liqcrit::io {

struct ReadOptions {
  std::string variable;              // variable (netCDF) or dataset path (HDF5); empty: discover
  std::vector<std::string> dims;     // explicit dimension roles, e.g. {"time","z","x"} (HDF5)
  std::optional<bool> periodic;      // override: periodic in x (and y); default: the file's
                                     // `periodic` attribute, else no (docs/io.md)
  std::optional<std::string> units;  // override of the pressure units (Pa, kPa, MPa, bar, ...)
  std::size_t maxFrameCells = 0;     // refuse larger frames (0: a 32nd of the physical memory
                                     // over 32 bytes a cell, at most 2^31)
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  const std::string& path() const { return path_; }
  const std::string& variable() const { return variable_; }  // the variable actually read
  const std::string& format() const { return format_; }      // "netcdf", "hdf5" or "csv"
  const Grid& grid() const { return grid_; }
  std::size_t frameCount() const { return frameCount_; }
  // Times of the frames (s) when the file has a time coordinate; empty otherwise.
  const std::vector<double>& times() const { return times_; }
  // sigma_n from the file (Pa): one value, one per frame, or none.
  const std::vector<double>& sigmaN() const { return sigmaN_; }

  // The units the pressure values were given in (the --units override, else the file's; empty
  // when none: read as Pa) and Pa per one of them.
  const std::string& pressureUnits() const { return pressureUnits_; }
  double unitFactor() const { return unitFactor_; }

  // Things the reader assumed that the user should know (one line each, naming the file and
  // the variable): e.g. a pressure variable without units read as Pa.
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Reads frame `index` (0-based, < frameCount()).
  virtual Frame read(std::size_t index) = 0;

 protected:
  std::string path_, variable_, format_;
  Grid grid_;
  std::size_t frameCount_ = 0;
  std::vector<double> times_;
  std::vector<double> sigmaN_;
  std::vector<std::string> warnings_;
  std::string pressureUnits_;
  double unitFactor_ = 1.0;
};

// Call first in a program that reads or writes files through liqcrit (before any other HDF5 or
// netCDF call): keeps libhdf5 from crashing at exit after a failed write, silences its stack
// traces (liqcrit reports every error itself). A reader of runs in progress passes false: HDF5
// file locking is then off for this process (HDF5_USE_FILE_LOCKING=FALSE unless already set).
void prepareLibraries(bool readsOnlyFinishedFiles = true);

// Opens a file by content (netCDF/HDF5 signature; otherwise CSV if it parses as a numeric grid).
std::unique_ptr<FrameSource> openFrames(const std::string& path, const ReadOptions& options = {});

// sigma_n (Pa) of frame `k`: `given` (a command-line or keyword value) wins, then the file (one
// value, or one per frame). The one place every path resolves sigma_n: analyze, Python and the
// run reader (run_reader.hpp) go through it or through sigmaNFromAttributes below. Throws
// InputError naming the source when there is none, or when it is not a positive finite number.
double frameSigmaN(const std::optional<double>& given, const FrameSource& source, std::size_t k);

// sigma_n (Pa) from the attributes `sigma_n` (a number, or a text such as "2.4 MPa") and
// `sigma_n_units` (empty: Pa), as every reader reads them. `where` names the attribute.
double sigmaNFromAttributes(const std::optional<double>& number,
                            const std::optional<std::string>& text, const std::string& units,
                            const std::string& where);
// The same for one value or one per frame (`frameCount`); empty when neither form is present.
std::vector<double> sigmaNFromAttributes(const std::optional<std::vector<double>>& numbers,
                                         const std::optional<std::string>& text,
                                         const std::string& units, std::size_t frameCount,
                                         const std::string& where);

// A `periodic` attribute as text ("yes"/"true"/"1", "no"/"false"/"0"); empty for anything else.
// The readers and the Python module read it through this.
std::optional<bool> periodicFromText(const std::string& text);

// A duration: a number in seconds, or a number and a time unit ("0.02 s", "20 ms", "2 min").
// Throws InputError naming `where` otherwise.
double parseDuration(const std::string& text, const std::string& where);

// A length: a number in metres, or a number and a length unit ("0.004", "4 mm", "0.4 cm").
// Throws InputError naming `where` otherwise.
double parseLength(const std::string& text, const std::string& where);

// A coarse-graining (liqcrit/coarse_grain.hpp) as the command line, Python and the scene key
// `criterion.coarse_grain` give it: "none", "model" or a LENGTH (parseLength; positive).
// Throws InputError naming `where` and the value otherwise. `model` is not checked against a
// file here (run_reader.hpp checkModelDiscretisation).
CoarseGrain parseCoarseGrain(const std::string& text, const std::string& where);

// Converts a pressure value in `units` to Pa; throws InputError for units it cannot convert.
// Empty units are taken as Pa.
double pressureUnitFactor(const std::string& units, const std::string& where);

// A pressure as text: a number in Pa, or a number and a unit ("2.4e6", "2.4 MPa", "2400 kPa").
// Throws InputError naming `where` otherwise.
double parsePressure(const std::string& text, const std::string& where);

}  // namespace liqcrit::io
