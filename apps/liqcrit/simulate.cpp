// `liqcrit simulate`: not built yet (the reference simulator is issue work in progress).
#include <iostream>

#include "commands.hpp"
#include "liqcrit/error.hpp"

namespace liqcrit::app {

int runSimulate(int, char**) {
  throw InputError("simulate: the reference simulator is not available in this build yet");
}

}  // namespace liqcrit::app
