#include "liqcrit/io/output_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "liqcrit/error.hpp"

namespace liqcrit::io {

void checkOutputPath(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path == "-") return;
  const std::string head = option + " " + path + ": ";
  if (path.empty()) throw InputError(option + ": empty file name");
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) throw InputError(head + "is a directory (give a file name)");
  fs::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::exists(dir, ec))
    throw InputError(head + "directory " + dir.string() + " does not exist");
  if (!fs::is_directory(dir, ec)) throw InputError(head + dir.string() + " is not a directory");
  if (fs::exists(p, ec)) {
    if (::access(path.c_str(), W_OK) != 0)
      throw InputError(head + "cannot be written (" + std::strerror(errno) + ")");
  } else if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError(head + "cannot create a file in " + dir.string() + " (" +
                     std::strerror(errno) + ")");
  }
}

}  // namespace liqcrit::io
