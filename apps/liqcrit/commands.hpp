// Subcommand entry points; argv[0] is the command name. Each returns the process exit code and
// throws liqcrit::InputError for bad input (main prints it on one line).
#pragma once

namespace liqcrit::app {

int runAnalyze(int argc, char** argv);
int runSimulate(int argc, char** argv);
int runStudy(int argc, char** argv);
int runValidate(int argc, char** argv);

}  // namespace liqcrit::app
