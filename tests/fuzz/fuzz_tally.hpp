// Printed when a fuzz target exits: how many inputs ended in a clean one-line error (the
// contract for a bad input) and how many were accepted. A process that a finding ends prints
// no exit line; the "so far" line, every 100 inputs, gives its counts up to then.
#pragma once

#include <cstdio>

namespace liqcrit::fuzz {

struct Tally {
  unsigned long long inputs = 0, cleanErrors = 0;
  // Counts an input (call first in LLVMFuzzerTestOneInput).
  void started() {
    if (inputs > 0 && inputs % 100 == 0)
      std::fprintf(stderr, "liqcrit fuzz so far: %llu inputs, %llu clean errors, %llu accepted\n",
                   inputs, cleanErrors, inputs - cleanErrors);
    ++inputs;
  }
  ~Tally() {
    std::fprintf(stderr, "liqcrit fuzz: %llu inputs, %llu clean errors, %llu accepted\n", inputs,
                 cleanErrors, inputs - cleanErrors);
  }
};

}  // namespace liqcrit::fuzz
