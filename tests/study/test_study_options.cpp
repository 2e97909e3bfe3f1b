// StudyOptions::validate reports every problem at once; a dry run lists without running.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "liqcrit/error.hpp"
#include "liqcrit/study/run_study.hpp"
#include "study_test_util.hpp"

namespace liqcrit::test {
namespace {

TEST(StudyOptions, DefaultsWithAStudyFileAreValid) {
  study::StudyOptions o;
  o.studyPath = "s.ini";
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.jobs, 1);
  EXPECT_EQ(o.checkpointInterval, 300.0);
}

TEST(StudyOptions, EveryProblemInOneMessage) {
  study::StudyOptions o;
  o.jobs = 0;
  o.checkpointInterval = -1.0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("study: no study file given"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--jobs 0: expected 1 to "), std::string::npos) << msg;
    EXPECT_NE(msg.find("--checkpoint-interval: must be > 0 seconds"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(StudyOptions, DryRunListsTheVariantsAndWritesNothing) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  study::StudyOptions o;
  o.studyPath = dir.write("s.ini", "[study]\nscene = small.ini\n[vary]\nseed = 1:3\n");
  o.out = dir.file("out");
  o.dryRun = true;
  std::ostringstream listing, progress;
  study::StudyHooks hooks;
  hooks.listing = &listing;
  hooks.progress = &progress;
  EXPECT_EQ(study::runStudy(o, hooks), 0);
  EXPECT_EQ(listing.str().rfind("3 variants -> " + o.out + "\n", 0), 0u) << listing.str();
  EXPECT_NE(listing.str().find("seed=3"), std::string::npos) << listing.str();
  EXPECT_NE(listing.str().find("total estimated: "), std::string::npos) << listing.str();
  EXPECT_TRUE(progress.str().empty()) << progress.str();
  EXPECT_FALSE(std::filesystem::exists(o.out));
}

}  // namespace
}  // namespace liqcrit::test
