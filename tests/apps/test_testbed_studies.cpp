// The test-bed studies of issue 26 (datasets/studies/testbed_*.ini) are valid study files:
// `liqcrit study FILE --dry-run` parses, expands and validates every variant and lists them.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

TEST(TestbedStudies, DryRunAcceptsEachStudyFile) {
  const auto d = scratchDir("testbed_studies");
  const struct {
    const char* file;
    const char* lastVariant;  // the listing's last line names the last variant
  } cases[] = {
      {"testbed_rough_k.ini", "seed=16 fluid.permeability=1.2e-15"},
      {"testbed_roughness.ini", "walls.grain_diameter=2.5e-3 seed=8"},
      {"testbed_quasistatic.ini", "seed=8"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const CommandResult r = runShell(
        kExe + " study " + sourceDir() + "/datasets/studies/" + c.file + " --dry-run --out out", d);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE((r.out + r.err).find(c.lastVariant), std::string::npos) << r.out << r.err;
    EXPECT_NE((r.out + r.err).find("total estimated"), std::string::npos) << r.out << r.err;
  }
}

}  // namespace
}  // namespace liqcrit::test
