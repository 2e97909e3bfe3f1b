// libFuzzer target for one reader (LIQCRIT_FUZZ_EXTENSION: csv, nc or h5): the input bytes are
// written to a file, opened by content detection, and every frame (up to 4) goes through the
// whole criteria list. A clean InputError is the expected outcome for a bad file; anything
// else (a crash, a sanitizer report, another exception, a hang) is a finding.
//   build: cmake --preset fuzz && cmake --build --preset fuzz;  run: scripts/fuzz.sh
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_scratch.hpp"
#include "fuzz_tally.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"

#ifndef LIQCRIT_FUZZ_EXTENSION
#define LIQCRIT_FUZZ_EXTENSION "bin"
#endif

namespace {

void analyse(const std::string& path) {
  using namespace liqcrit;
  io::ReadOptions ro;
  // The fuzzer's limit, not the machine's: 2^16 cells keep the criteria on an accepted 3D frame
  // (the min-cut surface, under ASan) well inside the 20 s timeout; the parsing is the target.
  ro.maxFrameCells = 1u << 16;
  auto src = io::openFrames(path, ro);
  const Grid& grid = src->grid();
  CriteriaOptions co;
  auto criteria = makeCriteria(selectCriteria("all", grid.rank()), grid, co);
  const std::size_t frames = std::min<std::size_t>(src->frameCount(), 4);
  for (std::size_t k = 0; k < frames; ++k) {
    Frame f = src->read(k);
    if (countValid(f.view(grid)) == 0) continue;
    CriterionContext c;
    c.sigmaN = !src->sigmaN().empty() && src->sigmaN()[0] > 0 ? src->sigmaN()[0] : 1e6;
    evaluateCriteria(criteria, f.view(grid), c);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  liqcrit::io::prepareLibraries();
  return 0;
}

namespace {
liqcrit::fuzz::Tally gTally;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gTally.started();
  const std::string& path = liqcrit::fuzz::scratchFile(LIQCRIT_FUZZ_EXTENSION);
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    analyse(path);
  } catch (const liqcrit::InputError&) {
    ++gTally.cleanErrors;
    // the contract: a one-line error for a bad file
  }
  return 0;
}
