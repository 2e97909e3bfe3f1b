// libFuzzer target over study files, as `liqcrit study STUDY.ini --dry-run` reads them: the input
// bytes are written to a study file, parsed (parseStudy: sections, keys, [vary] lists and
// ranges, paths confined and resolved, the base scene read), expanded (expandStudy: every
// variant's scene loaded and validated) and listed (printDryRun). No variant is run and nothing
// is written but the study file itself. A clean InputError is the expected outcome for a bad
// study; anything else (a crash, a sanitizer report, another exception, a hang) is a finding.
//
// The study file lies in SCRATCH/studies/ beside SCRATCH/scenes/, a copy of the shipped scenes
// (datasets/scenes), so that the seeds' `scene = ../scenes/drained.ini` resolves. Studies of
// more than 1000 variants (and at most the library's limit of 100000, which it refuses before
// loading any) are skipped as clean: validating that many scenes is the library's known cost,
// not a defect, and would only spend the timeout.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "fuzz_tally.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/study/run_study.hpp"
#include "liqcrit/study/study_file.hpp"

#ifndef LIQCRIT_FUZZ_SCENES
#define LIQCRIT_FUZZ_SCENES "datasets/scenes"
#endif

namespace {

namespace fs = std::filesystem;

liqcrit::fuzz::Tally gTally;

// SCRATCH: the folder scripts/fuzz.sh names (LIQCRIT_FUZZ_SCRATCH; a fixed path keeps a run
// repeatable, since messages quote it), else a folder of its own in /tmp.
const fs::path& scratch() {
  static const fs::path p = [] {
    if (const char* named = std::getenv("LIQCRIT_FUZZ_SCRATCH"); named != nullptr && *named)
      return fs::path(named);
    char dir[] = "/tmp/liqcrit-fuzz-study-XXXXXX";
    if (::mkdtemp(dir) == nullptr) return fs::path("/tmp/liqcrit-fuzz-study");
    return fs::path(dir);
  }();
  return p;
}

std::string studyPath() {
  return (scratch() / "studies" / "input.ini").string();
}

// The variants a study would have, without loading any (saturating at the library's limit + 1).
std::size_t variantCount(const liqcrit::study::StudyDef& st) {
  constexpr std::size_t kBeyond = 100001;
  if (st.axes.empty()) return 1;
  if (st.zip) return st.axes.front().values.size();
  std::size_t n = 1;
  for (const liqcrit::study::StudyAxis& a : st.axes) {
    if (a.values.empty() || n > kBeyond / a.values.size()) return kBeyond;
    n *= a.values.size();
  }
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::error_code ec;
  fs::create_directories(scratch() / "studies", ec);
  fs::create_directories(scratch() / "scenes", ec);
  for (const auto& e : fs::directory_iterator(LIQCRIT_FUZZ_SCENES, ec))
    if (e.path().extension() == ".ini")
      fs::copy_file(e.path(), scratch() / "scenes" / e.path().filename(),
                    fs::copy_options::overwrite_existing, ec);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gTally.started();
  using namespace liqcrit;
  const std::string path = studyPath();
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    const study::StudyDef st = study::parseStudy(path);
    const std::size_t n = variantCount(st);
    if (n > 1000 && n <= 100000) throw InputError("too many variants to fuzz");
    const std::vector<study::Variant> variants = study::expandStudy(st);
    if (variants.size() != n) std::abort();  // expandStudy makes exactly the study's variants
    std::ostringstream listing;
    study::printDryRun(variants, st.output, listing);
  } catch (const InputError&) {
    ++gTally.cleanErrors;
  }
  return 0;
}
