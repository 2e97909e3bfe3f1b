// Running a study (docs/studies.md): every variant of a study file as its own `liqcrit simulate`
// process, on a local pool (jobs) or over MPI ranks, resumable after any kill.
//
// Every variant writes DIR/variant_NNNN.nc with a checkpoint beside it. When a variant ends, its
// result (status, one-line error, wall time, summary metrics) is written to
// DIR/variant_NNNN.result and the index DIR/study.nc is rewritten. Longest expected variants
// start first. Under MPI, rank 0 hands variants out one at a time and runs its own share
// between requests; the results do not depend on the rank count or the order (each run is
// deterministic and independent).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "liqcrit/study/study_file.hpp"

namespace liqcrit::study {

struct StudyOptions {
  std::string studyPath;  // the study file
  std::string out;        // output folder (empty: the study file's [study] output)
  int jobs = 1;           // variants run at once on this machine (without MPI)
  bool resume = false;    // skip finished variants, continue the others from their checkpoints
  bool dryRun = false;    // list the variants and their estimated cost, run nothing
  bool quiet = false;     // no progress lines (the summary still comes when something failed)
  double checkpointInterval = 300.0;  // wall seconds between checkpoints of each run
  // The liqcrit executable started per variant (`EXE simulate ...`); empty: this process's own
  // (/proc/self/exe), which is right only inside `liqcrit` itself.
  std::string executable;

  // Throws one InputError naming every problem ("--jobs 0: expected 1 to 8; ...").
  void validate() const;
};

// Where a study reports (a null stream: not printed). The library prints nothing else.
struct StudyHooks {
  std::ostream* listing = nullptr;   // the dry run's table (the command: stdout); null: none
  std::ostream* progress = nullptr;  // progress, warnings, the summary (the command: stderr)
};

// Runs (or, with dryRun, lists) the study; returns the process exit code: 0, or 128 + the
// signal when SIGINT or SIGTERM stopped it (continue with resume). Installs handlers for both
// for its duration. Throws InputError for a bad study file, bad options or an unusable folder.
int runStudy(const StudyOptions& options, const StudyHooks& hooks);

// Estimated wall seconds of one variant on one core (the dry run's last column; the order in
// which variants start).
double estimatedSeconds(const Variant& v);

// The dry run's table: every variant with its estimated steps, grains, memory and time.
void printDryRun(const std::vector<Variant>& variants, const std::string& out, std::ostream& os);

}  // namespace liqcrit::study
