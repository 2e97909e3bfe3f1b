// `analyze --isolate`: the analysis runs in a child process with a time and memory limit, so
// that a damaged or hostile file that makes a library crash or loop (libhdf5 on some damaged
// global heaps, docs/io.md) costs one line and exit 2, never the calling service.
#pragma once

#include <string>

namespace liqcrit::app {

struct IsolateLimits {
  double seconds = 600.0;  // wall-clock limit of the child
  double bytes = 0.0;      // address-space limit of the child (0: half the physical memory;
                           // not enforceable in AddressSanitizer builds)
};

// Forks. In the child: applies the limits and returns -1 (the caller goes on with the work).
// In the parent: waits, and returns the child's exit code, or throws InputError naming `what`
// when the child was stopped by a signal (crash, time limit) or ran out of memory.
int forkIsolated(const IsolateLimits& limits, const std::string& what);

}  // namespace liqcrit::app
