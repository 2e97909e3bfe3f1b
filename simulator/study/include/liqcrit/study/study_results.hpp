// What a study keeps per variant (a small text file beside its run, written when the variant
// ends) and the study index (CF netCDF over a `variant` dimension, rewritten after each
// variant). Both are replaced atomically (temporary file + rename), so a killed study leaves the
// results it had.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "liqcrit/study/study_file.hpp"

namespace liqcrit::study {

enum class VariantStatus : std::uint8_t { kPending = 0, kDone = 1, kFailed = 2 };

// Summary metrics of one run (NaN where the run has no such data: a dry run has no pressure).
struct RunSummary {
  double meanMuA = 0.0;          // mean of mu_a over the shear records
  double eventCount = 0.0;       // intervals of records with mu_a < kEventMuA
  double timeMaxAbove = 0.0;     // s: records with p_max >= sigma_n, times the series interval
  double planar[3] = {0, 0, 0};  // best plane / sigma_n over the frames: median, 0.9, max
  double surface[3] = {0, 0, 0};
};
inline constexpr double kEventMuA = 0.01;

struct VariantResult {
  VariantStatus status = VariantStatus::kPending;
  std::string error;  // the failed run's one-line message
  double wallSeconds = 0.0;
  RunSummary summary;
};

// The run file, log, result and checkpoint of variant `index` in `dir`.
std::string variantStem(const std::string& dir, std::size_t index);

// Reads the summary metrics of a finished run file (throws InputError naming the file).
RunSummary summariseRun(const std::string& runPath);

// Result text: decimal numbers with 17 significant digits (they read back to the same double;
// the hexadecimal floats of older studies are still read); parse returns false on anything
// malformed. An older study's "failed" variant whose error is "killed by signal N" reads as
// pending (a kill is retried on --resume).
std::string formatResult(const VariantResult& r);
bool parseResult(const std::string& text, VariantResult& r);
void writeResult(const std::string& path, const VariantResult& r);

// Writes `dir`/study.nc: every variant's parameters, status, error, wall time and summary.
void writeStudyIndex(const std::string& dir, const StudyDef& study,
                     const std::vector<Variant>& variants,
                     const std::vector<VariantResult>& results);

}  // namespace liqcrit::study
