// liqcrit: one executable, subcommands `analyze`, `simulate`, `study` and `validate` (README.md;
// docs/analyze.md, docs/simulator.md, docs/studies.md, docs/validation.md). Each is parsing plus
// one library call; main turns an InputError into one line and exit code 2.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "command_line.hpp"
#include "commands.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"

namespace {

void printUsage(std::ostream& os) {
  os << "liqcrit: liquefaction criterion for heterogeneous pore-pressure maps\n\n"
        "usage:\n"
        "  liqcrit analyze INPUT [options]      search pressure maps for separating surfaces\n"
        "  liqcrit simulate SCENE.ini [options] run the reference grain + pore-fluid simulator\n"
        "  liqcrit study STUDY.ini [options]    many runs from one study file (--jobs N, MPI)\n"
        "  liqcrit validate RUN.nc... [options] score the in-run criteria against friction drops\n"
        "  liqcrit COMMAND --help               options of a command\n"
        "  liqcrit --version\n";
}

}  // namespace

int main(int argc, char** argv) {
  // analyze may read a run that `simulate` is still writing.
  liqcrit::io::prepareLibraries(!(argc >= 2 && std::strcmp(argv[1], "analyze") == 0));
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    printUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "--version") {
      std::cout << "liqcrit " << LIQCRIT_VERSION << "\n";
      return 0;
    }
    if (command == "analyze") return liqcrit::app::runAnalyze(argc - 1, argv + 1);
    if (command == "simulate") return liqcrit::app::runSimulate(argc - 1, argv + 1);
    if (command == "validate") return liqcrit::app::runValidate(argc - 1, argv + 1);
#ifdef LIQCRIT_HAVE_SIMULATOR
    if (command == "study") return liqcrit::app::runStudy(argc - 1, argv + 1);
#endif
    std::cerr << "liqcrit: unknown command '" << liqcrit::shortened(command)
              << "' (expected analyze, simulate, study or validate)\n";
    return 2;
  } catch (const liqcrit::InputError& e) {
    std::cerr << "liqcrit: " << liqcrit::app::shortenedArguments(e.what(), argc, argv) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "liqcrit: " << liqcrit::shortened(command) << ": "
              << liqcrit::app::shortenedArguments(e.what(), argc, argv) << "\n";
    return 1;
  }
}
