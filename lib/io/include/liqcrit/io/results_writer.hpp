// `analyze --out FILE.nc`: the criterion records of every analysed frame as CF netCDF-4
// (liqcrit_schema "results"), written through RunWriter one frame at a time and synced, so a
// killed run keeps every frame written so far.
//
// The schema is a table built from the criteria (liqcrit/criterion.hpp), nothing is hand-wired:
//   dimensions  frame (unlimited), z, [y,] x, interval ((Nz + 1) / 2), bound (2)
//   per frame   frame_index, time, sigma_n
//   per criterion NAME: NAME_best_average (Pa), NAME_margin (1), NAME_effective_stress (Pa),
//               NAME_liquefied (flag), and one variable NAME_FIELD per field of its geometry:
//               scalars over (frame), rows over (frame, z), columns over (frame, [y,] x),
//               intervals over (frame, interval, bound); integers use _FillValue -1, categories
//               are bytes with CF flag_values / flag_meanings.
//   global      liqcrit_schema, liqcrit_schema_version, tolerance, coarse_grain (none, model
//               or length), coarse_grain_length (m, a length only), coarse_grain_description,
//               source_file, source_variable, history
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/field.hpp"
#include "liqcrit/io/run_writer.hpp"

namespace liqcrit::io {

class RunWriter;

struct ResultsWriterOptions {
  std::string source;    // input file, stored as an attribute
  std::string variable;  // input variable
  std::string history;   // command line, stored as the CF `history` attribute
  double tolerance = kDefaultTolerance;
  CoarseGrain coarseGrain;  // the scale the criteria read the map at
};

// The attributes that state a coarse-graining (results files: PREFIX = "coarse_grain"; run files'
// in-run criteria: "criterion_coarse_grain"): PREFIX (its method: none, model or length),
// PREFIX_length (m, for a length only) and PREFIX_description (CoarseGrain::describe()).
void setCoarseGrainAttributes(RunWriter& w, const std::string& prefix, const CoarseGrain& cg);

struct FrameHeader {
  std::size_t index = 0;
  std::optional<double> time;  // s
  double sigmaN = kMissing;    // Pa
};

// One per-frame variable of a criterion in the results schema: its netCDF definition, which
// criterion (index into the list) and which part of its record (field index >= 0, or -1 best,
// -2 margin, -3 effective stress, -4 liquefied) it holds, and its CF flag_values.
struct ResultsVariable {
  VariableSpec spec;
  std::size_t criterion = 0;
  int field = -1;
  std::vector<int> flagValues;
};
// The criteria's variables of the results schema, in file order (the writer and the Python
// module build from this one table).
std::vector<ResultsVariable> resultsVariables(const Grid& grid,
                                              const std::vector<const Criterion*>& criteria);

// The CF flag_meanings word for a category name (CF allows letters, digits, '_', '.', '-').
std::string flagMeaning(const std::string& category);

class ResultsWriter {
 public:
  // `criteria` must outlive the writer; the records appended must come from them, in order.
  ResultsWriter(const std::string& path, const Grid& grid,
                const std::vector<const Criterion*>& criteria, const ResultsWriterOptions& options);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  void append(const FrameHeader& frame, const std::vector<CriterionRecord>& records);
  void close();

 private:
  std::unique_ptr<RunWriter> w_;
  const Grid& grid_;
  std::vector<const Criterion*> criteria_;
  std::size_t records_ = 0;
};

}  // namespace liqcrit::io
