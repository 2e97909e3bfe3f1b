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

#include "liqcrit/coarse_grain.hpp"

namespace liqcrit::io {

// The fluid discretisation of `liqcrit simulate` that coarse-graining `model` inverts (tent
// grain <-> grid kernel with its wall fold, central pressure gradient with wall ghosts equal to
// the boundary cell; docs/physics.md section 3.7). Run files with a grid fluid carry it as the
// global attribute `fluid_discretisation`; runs written before the attribute existed had the
// same discretisation (unchanged since the adjoint gradient) and carry `fluid_model = "grid"`.
inline constexpr const char* kFluidDiscretisation =
    "tent kernel folded at the walls; central pressure gradient, wall ghost = boundary cell";

// Throws InputError, one line naming `path` and the missing or unexpected attribute, unless the
// file is a run with a grid fluid of that discretisation: global attribute `fluid_model` =
// "grid", and `fluid_discretisation`, when present, equal to kFluidDiscretisation. `where`
// names the option ("--coarse-grain model").
void checkModelDiscretisation(const std::string& path, const std::string& where);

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
  // The coarse-graining stated by the attributes PREFIX, PREFIX_length (results_writer.hpp
  // setCoarseGrainAttributes), e.g. "criterion_coarse_grain"; nullopt without PREFIX (runs
  // written before it existed read none). Throws InputError naming the attribute when its
  // value is not one liqcrit writes.
  std::optional<CoarseGrain> coarseGrain(const std::string& prefix) const;

 private:
  std::string path_;
  int ncid_ = -1;
};

}  // namespace liqcrit::io
