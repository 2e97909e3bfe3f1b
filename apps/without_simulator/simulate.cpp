// `liqcrit simulate` in a build configured with -DLIQCRIT_BUILD_SIMULATOR=OFF.
#include "../liqcrit/commands.hpp"
#include "liqcrit/error.hpp"

namespace liqcrit::app {

int runSimulate(int, char**) {
  throw InputError(
      "simulate: this liqcrit was built without the simulator (configure with "
      "-DLIQCRIT_BUILD_SIMULATOR=ON)");
}

}  // namespace liqcrit::app
