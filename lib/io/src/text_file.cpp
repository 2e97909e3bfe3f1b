#include "liqcrit/io/text_file.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "liqcrit/error.hpp"

namespace liqcrit::io {

std::string readTextFile(const std::string& path, const char* what) {
  namespace fs = std::filesystem;
  const std::string head = std::string(what) + " " + path + ": ";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(head + "no such file");
  if (fs::is_directory(st)) throw InputError(head + "is a directory, not a file");
  if (!fs::is_regular_file(st)) throw InputError(head + "is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size == 0) throw InputError(head + "is empty");
  if (size > (std::uintmax_t{64} << 20)) throw InputError(head + "is larger than 64 MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(head + "cannot open");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace liqcrit::io
