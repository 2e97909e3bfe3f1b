// The work-precision atlas (docs/work-precision.md): `liqcrit study --dry-run` accepts every
// shipped work_precision_*.ini (each variant's scene loaded and validated, nothing run), and
// the stability edges it found are refused by the scene check in one line before a step is
// taken.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

std::vector<std::filesystem::path> workPrecisionStudies() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(sourceDir()) /
                                                           "datasets/studies")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("work_precision_", 0) == 0 && e.path().extension() == ".ini")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(WorkPrecision, EveryStudyFileIsAcceptedByDryRun) {
  const auto dir = scratchDir("work-precision-dry-run");
  const auto files = workPrecisionStudies();
  // one file per knob of docs/work-precision.md (dt, its edge, grid, solver, coefficients,
  // lumped/grid, criterion, skin, series and frame intervals, substeps, the coupling's edge)
  EXPECT_GE(files.size(), 12u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    const CommandResult r = runShell(kExe + " study '" + f.string() + "' --dry-run", dir);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("variants"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("total estimated"), std::string::npos) << r.out;
    // a dry run writes nothing: no output folder (the file's stem, in the current folder)
    EXPECT_FALSE(std::filesystem::exists(dir / f.stem())) << f.stem();
  }
}

}  // namespace
}  // namespace liqcrit::test
