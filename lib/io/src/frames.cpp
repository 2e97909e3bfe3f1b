// openFrames: format detection by content, then the matching reader.
//
// netCDF classic/64-bit-offset/CDF5 files start with "CDF" and a version byte; HDF5 files (and so
// netCDF-4) with the 8-byte HDF5 signature at offset 0 (or 512, 1024, ... after a user block).
// An HDF5 file with netCDF-4 metadata goes to the netCDF reader, any other to the HDF5 reader.
// Anything else that is text is tried as a CSV grid; binary content is rejected.
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "readers.hpp"

namespace liqcrit::io {
namespace {

constexpr std::array<unsigned char, 8> kHdf5Signature = {0x89, 'H',  'D',  'F',
                                                         '\r', '\n', 0x1a, '\n'};

bool hasHdf5Signature(std::ifstream& in, std::uintmax_t size) {
  for (std::uintmax_t off = 0; off + 8 <= size; off = off == 0 ? 512 : off * 2) {
    std::array<unsigned char, 8> b{};
    in.clear();
    in.seekg(static_cast<std::streamoff>(off));
    in.read(reinterpret_cast<char*>(b.data()), 8);
    if (in.gcount() == 8 && b == kHdf5Signature) return true;
    if (off >= (std::uintmax_t{1} << 30)) break;
  }
  return false;
}

bool looksBinary(const std::vector<char>& head) {
  std::size_t control = 0;
  for (char ch : head) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == 0) return true;
    if (c < 32 && c != '\t' && c != '\n' && c != '\r' && c != '\f') ++control;
  }
  return control * 20 > head.size();
}

}  // namespace

namespace detail {

void checkNetcdfBeforeOpening(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // nc_open says why
  std::array<char, 4> head{};
  in.read(head.data(), 4);
  const bool classic = in.gcount() == 4 && head[0] == 'C' && head[1] == 'D' && head[2] == 'F' &&
                       (head[3] == 1 || head[3] == 2 || head[3] == 5);
  try {
    if (classic) {
      checkClassicSize(path);
      return;
    }
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && hasHdf5Signature(in, size) && !isNetcdf4(path))
      throw InputError(path + ": an HDF5 file without netCDF-4 metadata, not a netCDF file");
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": not enough memory to open it (corrupt dimensions?)");
  }
}

}  // namespace detail

void prepareLibraries(bool readsOnlyFinishedFiles) {
  // HDF5 file locking refuses to open a file another process is writing (a run in progress):
  // a reader turns it off for itself, so that a run's records can be analysed as they come.
  if (!readsOnlyFinishedFiles) setenv("HDF5_USE_FILE_LOCKING", "FALSE", 0);
  detail::prepareHdf5();
}

std::unique_ptr<FrameSource> openFrames(const std::string& path, const ReadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path + ": no such file");
  if (fs::is_directory(st)) throw InputError(path + ": is a directory, not a pressure-map file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size == 0) throw InputError(path + ": file is empty (not netCDF, HDF5 or CSV)");
  std::vector<char> head(static_cast<std::size_t>(std::min<std::uintmax_t>(size, 4096)));
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  try {
    if (head.size() >= 4 && head[0] == 'C' && head[1] == 'D' && head[2] == 'F' &&
        (head[3] == 1 || head[3] == 2 || head[3] == 5)) {
      detail::checkClassicSize(path);
      return detail::openNetcdf(path, options);
    }
    if (hasHdf5Signature(in, size)) {
      in.close();
      // Held open while the reader opens the file again (it then shares HDF5's state of it).
      const detail::CheckedHdf5 checked = detail::checkHdf5(path);
      return checked.netcdf4 ? detail::openNetcdf(path, options) : detail::openHdf5(path, options);
    }
    if (looksBinary(head))
      throw InputError(path +
                       ": not a netCDF, HDF5 or CSV file (binary content without a "
                       "netCDF or HDF5 signature)");
    in.close();
    return detail::openCsv(path, options);
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": not enough memory to open it (corrupt dimensions?)");
  }
}

}  // namespace liqcrit::io
