#include "liqcrit/io/output_paths.hpp"

#include <limits.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "liqcrit/error.hpp"

namespace liqcrit::io {

void checkOutputPath(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path == "-") return;
  const std::string head = option + " " + shortened(path) + ": ";
  if (path.empty()) throw InputError(option + ": empty file name");
  std::error_code ec;
  const fs::path p(path);
  // Outputs are written as NAME.partial and renamed: the name needs room for the suffix. Without
  // this check libnetcdf reports a name that is too long as "Permission denied".
  const std::size_t suffix = std::strlen(".partial");
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  long nameMax = ::pathconf(fs::exists(parent, ec) ? parent.c_str() : ".", _PC_NAME_MAX);
  if (nameMax <= 0) nameMax = 255;
  const std::size_t name = p.filename().string().size();
  if (name + suffix > static_cast<std::size_t>(nameMax))
    throw InputError(head + "a file name of " + std::to_string(name) +
                     " characters is longer than this file system allows (" +
                     std::to_string(nameMax - static_cast<long>(suffix)) +
                     ", with room for the .partial suffix)");
  for (const fs::path& part : parent) {
    if (part.string().size() > static_cast<std::size_t>(nameMax))
      throw InputError(head + "a folder name of " + std::to_string(part.string().size()) +
                       " characters is longer than this file system allows (" +
                       std::to_string(nameMax) + ")");
  }
  if (path.size() + suffix >= PATH_MAX)
    throw InputError(head + "a path of " + std::to_string(path.size()) +
                     " characters is longer than the system allows (PATH_MAX " +
                     std::to_string(PATH_MAX) + ")");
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
