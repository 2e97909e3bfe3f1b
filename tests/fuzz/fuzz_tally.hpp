// Printed when a fuzz target exits: how many inputs ended in a clean one-line error (the
// contract for a bad input) and how many were accepted.
#pragma once

#include <cstdio>

namespace liqcrit::fuzz {

struct Tally {
  unsigned long long inputs = 0, cleanErrors = 0;
  ~Tally() {
    std::fprintf(stderr, "liqcrit fuzz: %llu inputs, %llu clean errors, %llu accepted\n", inputs,
                 cleanErrors, inputs - cleanErrors);
  }
};

}  // namespace liqcrit::fuzz
