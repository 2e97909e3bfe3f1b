// libFuzzer target over validate's run reader: the input bytes are written to a run file (.nc),
// read as `liqcrit validate RUN.nc` reads it (validation::readRunSeries through io::RunReader:
// the schema, the series over `time`, sigma_n, the in-run criteria's peaks, the per-frame
// tractions), and an accepted run is scored by validateRuns with few bootstrap replicates and
// null draws (events, episodes, scores: what a damaged series reaches first) and written as
// validate's JSON (to memory). A clean
// InputError is the expected outcome for a bad run file; anything else (a crash, a sanitizer
// report, another exception, a hang) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_scratch.hpp"
#include "fuzz_tally.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/validation/report.hpp"
#include "liqcrit/validation/run_series.hpp"
#include "liqcrit/validation/validation.hpp"

namespace {

liqcrit::fuzz::Tally gTally;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  liqcrit::io::prepareLibraries();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gTally.started();
  using namespace liqcrit;
  const std::string& path = liqcrit::fuzz::scratchFile("nc");
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    validation::ValidationOptions o;
    o.boot = 20;
    o.nullDraws = 10;
    o.validate();
    const std::vector<validation::RunSeries> runs = {validation::readRunSeries(path, o.tolerance)};
    const validation::ValidationResult result = validation::validateRuns(runs, o);
    std::ostringstream json;
    validation::writeJson(json, result, o, nullptr);
  } catch (const InputError&) {
    ++gTally.cleanErrors;
  }
  return 0;
}
