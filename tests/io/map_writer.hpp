// Test support: writing pressure-map series as CF netCDF-4 (the tests and the frame-read
// benchmark make their inputs with it; users write maps with their own tools, docs/io.md).
//
// Layout (what openFrames, xarray, h5py and ParaView read back):
//   dimensions  time (unlimited), z, (y,) x
//   x, (y,) z   cell centres, double, units "m", axis X/Y/Z, long_name; x and y carry
//               periodic = "true"|"false" (liqcrit's own attribute, read back by openFrames)
//   time(time)  s, axis T, standard_name "time" (written only when some frame has a time)
//   <variable>(time, z, (y,) x)   default `pore_pressure`: units, long_name, _FillValue for
//               missing cells; Int16 storage adds scale_factor/add_offset. Chunks are one frame.
//   sigma_n(time)  Pa, written when any frame carries sigma_n (missing ones take
//               MapWriteOptions::sigmaN, else _FillValue)
//   global      Conventions = "CF-1.8", source = "liqcrit", title, sigma_n (Pa) with
//               sigma_n_units = "Pa" when MapWriteOptions::sigmaN is set, and any extra
//               text attributes.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "liqcrit/field.hpp"

namespace liqcrit::test {

enum class MapStorage {
  kFloat64,  // exact
  kFloat32,  // relative rounding 6e-8
  kInt16,    // packed with scale_factor/add_offset over packRange: absolute error <= range/131066
};

struct MapWriteOptions {
  std::string variable = "pore_pressure";
  std::string units = "Pa";  // written units; values (in Pa) are converted (kPa, MPa, bar, ...)
  std::string longName = "excess pore pressure";
  std::string title;              // global `title`, omitted when empty
  std::string timeName = "time";  // name of the time dimension and coordinate
  std::optional<double> sigmaN;   // Pa: global attribute sigma_n
  MapStorage storage = MapStorage::kFloat64;
  int deflateLevel = 0;  // 0 (none) to 9; gzip through netCDF-4/HDF5
  // Int16 storage: the range (Pa) the 65533 levels cover. writeMapSeriesNetcdf computes it from
  // the frames when unset; MapSeriesWriter needs it up front.
  std::optional<std::pair<double, double>> packRange;
  std::vector<std::pair<std::string, std::string>> attributes;  // extra global text attributes

  // Every problem at once, one message each; empty when the options are usable.
  std::vector<std::string> validate() const;
};

// Streams frames to a file one at a time (a long series never has to be in memory).
class MapSeriesWriter {
 public:
  // Creates (overwrites) `path`. Throws InputError for invalid options or grid, or when the file
  // cannot be created.
  MapSeriesWriter(std::string path, const Grid& grid, MapWriteOptions options = {});
  ~MapSeriesWriter();  // closes the file if close() was not called (errors then ignored)
  MapSeriesWriter(const MapSeriesWriter&) = delete;
  MapSeriesWriter& operator=(const MapSeriesWriter&) = delete;

  // Appends one frame (values in Pa, NaN = missing) at the next time index.
  void append(const FieldView& frame, std::optional<double> time = std::nullopt,
              std::optional<double> sigmaN = std::nullopt);
  void append(const Frame& frame);
  // Flushes and closes; throws InputError on a write failure.
  void close();

  std::size_t framesWritten() const { return written_; }

 private:
  void check(int status, const std::string& what) const;
  void ensureSigmaVar();
  void ensureTimeVar();

  std::string path_;
  Grid grid_;
  MapWriteOptions options_;
  double unitFactor_ = 1.0;  // Pa per written unit
  double scale_ = 1.0, offset_ = 0.0;
  int ncid_ = -1, varid_ = -1, timeDim_ = -1, timeVar_ = -1, sigmaVar_ = -1;
  std::size_t written_ = 0;
};

// Writes a whole series at once. Frames use their own time and sigmaN when set.
void writeMapSeriesNetcdf(const std::string& path, const Grid& grid,
                          const std::vector<Frame>& frames, const MapWriteOptions& options = {});

}  // namespace liqcrit::test
