// Issue 26's test bed from the command line: the studies (datasets/studies/testbed_*.ini, and
// issue 21's grid_length.ini) are valid study files (`liqcrit study FILE --dry-run` parses,
// expands and validates every variant and lists them), and `simulate` prints the inertial number
// and the walls' slip at the end of the shear and records them in the run file.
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
      {"testbed_quasistatic_cavitation.ini", "seed=8"},
      {"testbed_quasistatic_cavitation_9_16.ini", "seed=16"},
      {"testbed_quasistatic_cavitation_17_24.ini", "seed=24"},
      {"testbed_walls_tight.ini", "seed=8 walls.grain_diameter=2.5e-3"},
      {"testbed_shipped_k14.ini", "seed=8 walls.grain_diameter=0"},
      {"grid_length.ini", "seed=4 fluid.grid_spacing=1e-3"},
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

TEST(TestbedStudies, SimulatePrintsAndRecordsTheInertialNumber) {
  const auto d = scratchDir("simulate_inertial");
  const CommandResult r =
      runShell(kExe + " simulate " + sourceDir() +
                   "/datasets/scenes/dry.ini --set grains.columns=8 --set grains.rows=6"
                   " --set shear.compaction_max_time=0.005 --set shear.duration=0.004 --out run.nc",
               d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("inertial number over the second half: bulk "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wall slip (first free row / no slip) bottom "), std::string::npos) << r.err;
  const CommandResult h = runShell("ncdump -h run.nc", d);
  ASSERT_EQ(h.exitCode, 0) << h.err;
  for (const char* name :
       {"double inertial_number(time)", "double velocity_profile(frame, profile_z)",
        ":inertial_number_bulk = ", ":inertial_number_nominal = ", ":wall_slip_bottom = "})
    EXPECT_NE(h.out.find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace liqcrit::test
