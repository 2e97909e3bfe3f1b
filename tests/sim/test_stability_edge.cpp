// The stability edge of the time step (docs/work-precision.md "Stability edge"): on the shipped
// drained layer, 0.05 s of shear from a prepared packing blew up at 2 and 2.5 steps per contact
// (the run stopped: grains spread over kilometres) and went wrong at 3 (the grains' kinetic
// energy 6x that of finer steps from the first record, mean mu_a 0.04 against 0.27), while 4
// and 5 agreed with the finer steps. The scene check must refuse every setting that failed, in
// one line naming the key and the limit, before anything runs, and accept those that did not.
#include <gtest/gtest.h>

#include <string>

#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim {
namespace {

std::string refusalOfDrained(const std::string& set) {
  const std::string text = test::readFile(test::sourcePath("datasets/scenes/drained.ini"));
  EXPECT_FALSE(text.empty());
  try {
    loadScene(text, {set}, "drained.ini");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StabilityEdge, TheStepsPerContactThatFailedAreRefusedInOneLine) {
  for (const char* spc : {"2", "2.5", "3"}) {
    SCOPED_TRACE(spc);
    const std::string msg = refusalOfDrained(std::string("contact.steps_per_contact=") + spc);
    EXPECT_NE(msg.find(std::string("contact.steps_per_contact = ") + spc), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("stability limit"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(StabilityEdge, TheStepsPerContactThatRanWellAreAccepted) {
  for (const char* spc : {"4", "5", "10"}) {
    SCOPED_TRACE(spc);
    EXPECT_EQ(refusalOfDrained(std::string("contact.steps_per_contact=") + spc), "");
  }
}

}  // namespace
}  // namespace liqcrit::sim
