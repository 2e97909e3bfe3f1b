#include "commands.hpp"
#include "liqcrit/error.hpp"

namespace liqcrit::app {

int runAnalyze(int, char**) { throw InputError("analyze: not built yet"); }

}  // namespace liqcrit::app
