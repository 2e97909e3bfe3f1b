// `liqcrit analyze` as a library: read pressure maps frame by frame and write, for every
// criterion of the list (liqcrit/criteria.hpp), its record to a table, JSON, netCDF and a
// figure (docs/analyze.md). The command parses its options into AnalysisOptions and calls
// analyzeFile(); nothing here parses a command line.
#pragma once

#include <optional>
#include <string>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/surface.hpp"

namespace liqcrit::analysis {

struct AnalysisOptions {
  std::string input;
  std::string variable;                  // netCDF variable or HDF5 dataset; empty: discover
  std::string dims;                      // comma list of dimension roles; empty: by name
  std::optional<double> sigmaN;          // Pa; empty: the file's
  std::optional<std::string> units;      // pressure units overriding the file's
  std::string frames;                    // "A:B" (frame_range.hpp); empty: all
  std::string periodic;                  // "", "yes" or "no"; empty: the file's attribute
  std::string json, out, figure;         // outputs ("-": JSON to stdout, then no table)
  std::optional<long long> figureFrame;  // empty: the frame with the highest planar margin
  bool quiet = false;                    // no table
  std::string criteria;                  // comma list; empty: the default set
  int slope = 1;
  std::optional<int> slopeY;
  std::optional<double> maxAngle;
  std::string mask = "impassable";  // impassable, row-mean or fill:VALUE
  bool decide = false;
  double tolerance = kDefaultTolerance;
  // The scale the criteria read each map at (--coarse-grain none|model|LENGTH; docs/physics.md
  // section 3.7): model needs a run file's fluid discretisation (analyzeFile checks it first).
  CoarseGrain coarseGrain;
  std::string history;  // the command line, for the netCDF `history` attribute

  // Checks the values and the output paths (writable, none naming the input) before any work;
  // throws one InputError naming the option.
  void validate() const;
};

// The surface options the criteria use (slope, mask policy), validated.
SurfaceOptions surfaceOptions(const AnalysisOptions& o);

// Runs the analysis: the table on stdout (unless quiet), each output written frame by frame,
// the figure at the end. Warnings of the reader go to stderr, one line each; progress too when
// stderr is a terminal. Returns the exit code (0).
int analyzeFile(AnalysisOptions o);

}  // namespace liqcrit::analysis
