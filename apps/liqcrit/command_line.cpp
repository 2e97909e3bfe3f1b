#include "command_line.hpp"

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

}  // namespace liqcrit::app
