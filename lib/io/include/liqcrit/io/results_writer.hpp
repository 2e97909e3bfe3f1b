// `analyze --out FILE.nc`: per-frame results as CF netCDF-4, one record per analysed frame,
// appended and synced as frames are analysed (a killed run keeps every frame written so far).
//
// Dimensions: frame (unlimited), z, x (and y in 3D). Variables over `frame`: frame_index, time,
// sigma_n, layer_mean, p_max, planar_best_average, planar_best_z, planar_margin,
// planar_liquefied, planar_profile(frame, z); with surfaces: surface_best_average,
// surface_margin, surface_liquefied, surface_slope, surface_z(frame, [y,] x) and
// surface_row(frame, [y,] x). Missing values are NaN (floats) or -1 (rows) with _FillValue set.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/field.hpp"

namespace liqcrit::io {

struct ResultsWriterOptions {
  bool withSurface = false;
  std::string source;    // input file, stored as an attribute
  std::string variable;  // input variable
  std::string surfaceObjective = "projected";
  std::string history;  // command line, stored as the CF `history` attribute
};

struct FrameResults {
  std::size_t index = 0;
  std::optional<double> time;
  double sigmaN = kMissing;
  double layerMean = kMissing, pMax = kMissing;
  double planarBest = kMissing, planarBestZ = kMissing, planarMargin = kMissing;
  bool planarLiquefied = false;
  const std::vector<double>* profile = nullptr;  // nz values
  // Surface (when withSurface): rows and z per column (2D: nx, 3D: ny*nx); empty = none found.
  double surfaceBest = kMissing, surfaceMargin = kMissing;
  bool surfaceLiquefied = false;
  int surfaceSlope = 0;
  const std::vector<int>* surfaceRows = nullptr;
};

class ResultsWriter {
 public:
  ResultsWriter(const std::string& path, const Grid& grid, const ResultsWriterOptions& options);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  void append(const FrameResults& r);
  void close();

 private:
  void check(int status, const std::string& what) const;
  std::string path_;
  const Grid& grid_;
  ResultsWriterOptions options_;
  int ncid_ = -1;
  std::size_t records_ = 0;
  int vIndex_, vTime_, vSigma_, vMean_, vMax_, vBest_, vBestZ_, vMargin_, vLiq_, vProfile_;
  int vSBest_ = -1, vSMargin_ = -1, vSLiq_ = -1, vSSlope_ = -1, vSZ_ = -1, vSRow_ = -1;
};

}  // namespace liqcrit::io
