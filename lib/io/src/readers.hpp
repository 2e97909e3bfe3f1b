// The format readers behind openFrames (internal to liqcrit::io).
#pragma once

#include <memory>
#include <string>

#include "liqcrit/io/frames.hpp"

namespace liqcrit::io::detail {

std::unique_ptr<FrameSource> openNetcdf(const std::string& path, const ReadOptions& options);
std::unique_ptr<FrameSource> openHdf5(const std::string& path, const ReadOptions& options);
std::unique_ptr<FrameSource> openCsv(const std::string& path, const ReadOptions& options);

// True when an HDF5 file carries netCDF-4 metadata (_NCProperties, or netCDF's dimension
// bookkeeping attributes). Throws InputError when HDF5 cannot open it at all.
bool isNetcdf4(const std::string& path);
// isNetcdf4, with the file left open in HDF5 until the returned handle goes: a reader that opens
// the same file meanwhile (nc_open, H5Fopen) shares HDF5's state of it (the superblock read and
// the metadata cache) instead of building it again.
struct CheckedHdf5 {
  bool netcdf4 = false;
  std::shared_ptr<void> file;  // closes the file
};
CheckedHdf5 checkHdf5(const std::string& path);
// Throws InputError when an HDF5 file keeps data outside itself (external raw storage, virtual
// datasets, external or user-defined links). isNetcdf4 calls it on every HDF5 file.
void refuseOutsideData(const std::string& path);
// Called once before any HDF5 or netCDF use (io::prepareLibraries).
void prepareHdf5();

// Classic/64-bit-offset/CDF5 files: netCDF reads missing bytes of a cut file as zeros, so the
// header is parsed here and the file size compared with the data it describes. Throws
// InputError for a truncated file; silently accepts a header it cannot parse (netCDF decides).
void checkClassicSize(const std::string& path);

// What openFrames checks before libnetcdf sees a file, for the readers that open netCDF files
// themselves (RunReader): a classic header against the file's size (checkClassicSize: a damaged
// name length or dimension otherwise reaches libnetcdf's allocator), and an HDF5 file's data
// outside itself (isNetcdf4). Throws InputError naming the path; a file of another kind is left
// to nc_open to refuse.
void checkNetcdfBeforeOpening(const std::string& path);

}  // namespace liqcrit::io::detail
