#include "command_line.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "liqcrit/error.hpp"

namespace po = boost::program_options;

namespace liqcrit::app {

po::variables_map parseCommandLine(int argc, char** argv, const po::options_description& visible,
                                   const char* positionalName, std::string& positionalValue,
                                   const std::string& command) {
  po::options_description hidden;
  hidden.add_options()(positionalName, po::value(&positionalValue));
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description pos;
  pos.add(positionalName, 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(command + ": " + e.what() + " (see liqcrit " + command + " --help)");
  }
  return vm;
}

std::string readText(const std::string& path, const char* what) {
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

}  // namespace liqcrit::app
