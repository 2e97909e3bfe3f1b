// parseStudy and expandStudy against hand-written study files: the product and zip orders,
// integer ranges, and bad keys reported once, by name, in one InputError.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/study/study_file.hpp"
#include "study_test_util.hpp"

namespace liqcrit::test {
namespace {

using study::expandStudy;
using study::parseStudy;

std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// The message of the InputError that `f` throws (empty when it throws none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyFile, ProductPutsTheFirstAxisOutermost) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const std::string path = dir.write("s.ini",
                                     "[study]\nscene = small.ini\n[vary]\nseed = 1:5:2\n"
                                     "contact.friction = 0.3, 0.4\n[set]\nshear.duration = 1e-3\n");
  const study::StudyDef st = parseStudy(path);
  EXPECT_EQ(st.path, path);
  EXPECT_EQ(st.scenePath, dir.file("small.ini"));
  EXPECT_EQ(st.output, "s");  // the file's stem
  EXPECT_FALSE(st.zip);
  ASSERT_EQ(st.axes.size(), 2u);
  EXPECT_EQ(st.axes[0].key, "seed");
  EXPECT_EQ(st.axes[0].values, (std::vector<std::string>{"1", "3", "5"}));
  EXPECT_EQ(st.axes[1].values, (std::vector<std::string>{"0.3", "0.4"}));
  EXPECT_EQ(st.sets, (std::vector<std::string>{"shear.duration=1e-3"}));

  const std::vector<study::Variant> v = expandStudy(st);
  ASSERT_EQ(v.size(), 6u);
  // Variant 1 changes the last key; variant 2 the first.
  EXPECT_EQ(v[0].label(), "seed=1 contact.friction=0.3");
  EXPECT_EQ(v[1].label(), "seed=1 contact.friction=0.4");
  EXPECT_EQ(v[2].label(), "seed=3 contact.friction=0.3");
  EXPECT_EQ(v[5].label(), "seed=5 contact.friction=0.4");
  EXPECT_EQ(v[5].index, 5u);
  EXPECT_EQ(v[3].overrides,
            (std::vector<std::string>{"shear.duration=1e-3", "seed=3", "contact.friction=0.4"}));
  // Each variant's scene carries its overrides.
  EXPECT_EQ(v[3].scene.seed, 3u);
  EXPECT_DOUBLE_EQ(v[3].scene.contact.friction, 0.4);
  EXPECT_DOUBLE_EQ(v[3].scene.shear.duration, 1e-3);
  EXPECT_GT(v[3].cost.steps, 0.0);
  EXPECT_DOUBLE_EQ(v[3].cost.grains, v[0].cost.grains);
}

TEST(StudyFile, ZipPairsTheIthValues) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const study::StudyDef st = parseStudy(
      dir.write("z.ini",
                "[study]\nscene = small.ini\ncombine = zip\noutput = out/z\n[vary]\nseed = 7:9\n"
                "output.packing = a.pack, b.pack, c.pack\n"));
  EXPECT_TRUE(st.zip);
  // Paths in the study file are relative to its folder; the labels keep them as written.
  EXPECT_EQ(st.output, dir.file("out/z"));
  const std::vector<study::Variant> v = expandStudy(st);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1].label(), "seed=8 output.packing=b.pack");
  EXPECT_EQ(v[2].scene.seed, 9u);
  EXPECT_EQ(v[2].scene.output.packing, dir.file("c.pack"));
}

TEST(StudyFile, NoAxesIsOneBaseVariant) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const std::vector<study::Variant> v =
      expandStudy(parseStudy(dir.write("b.ini", "[study]\nscene = small.ini\n")));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].label(), "base");
  EXPECT_EQ(v[0].scene.seed, 3u);
}

// A line that holds one of Boost.Program_options' own placeholders made its error message
// substitute that line into itself forever (a fuzzing finding: parseStudy hung). It is a syntax
// error by its line number, as in scene files.
TEST(StudyFile, ALineHoldingABoostPlaceholderIsASyntaxErrorByItsNumber) {
  ScratchDir dir;
  for (const std::string line : {"%invalid_line%", "x %canonical_option% y", "%value%"}) {
    const std::string path = dir.write("p.ini", "[study]\n" + line + "\n");
    const std::string msg = errorOf([&] { parseStudy(path); });
    EXPECT_EQ(msg, "study " + path + ": syntax: line 2 is not 'key = value' or '[section]'")
        << line;
  }
}

TEST(StudyFile, BadKeyIsReportedOnceByName) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const std::string path =
      dir.write("s.ini", "[study]\nscene = small.ini\n[vary]\ngrains.colour = 1, 2\nseed = 1:2\n");
  const std::string msg = errorOf([&] { parseStudy(path); });
  EXPECT_EQ(msg.rfind("study " + path + ": ", 0), 0u) << msg;
  EXPECT_EQ(occurrences(msg, "grains.colour"), 1u) << msg;
  EXPECT_NE(msg.find("[vary] grains.colour: not a scene key"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(StudyFile, EveryProblemComesInOneMessage) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const std::string msg = errorOf([&] {
    parseStudy(dir.write("s.ini",
                         "[study]\nscene = small.ini\nbogus = 1\ncombine = mix\n[vary]\n"
                         "seed = 5:1\ncontact.friction = 0.3,,0.4\n"));
  });
  for (const char* needle :
       {"[study] bogus: unknown key", "combine = mix: expected product or zip",
        "[vary] seed = 5:1: a range is FIRST:LAST", "an empty value in the list"})
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " in: " << msg;
}

TEST(StudyFile, RangesAndListsAreChecked) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const struct {
    const char* body;
    const char* needle;
  } cases[] = {
      {"[vary]\nseed = 1:2\n", "[study] scene: missing"},
      {"[study]\nscene = nope.ini\n", "[study] scene: scene "},
      {"[study]\nscene = small.ini\n[vary]\nseed = 1:4:0\n", "seed = 1:4:0: a range"},
      {"[study]\nscene = small.ini\n[vary]\nseed = 1:x\n", "seed = 1:x: a range"},
      {"[study]\nscene = small.ini\n[vary]\nseed = 0:200000\n", "more than 100000 values"},
      {"[study]\nscene = small.ini\ncombine = zip\n[vary]\nseed = 1:3\n"
       "contact.friction = 0.3, 0.4\n",
       "[vary] contact.friction: 2 values, but combine = zip needs as many as seed (3)"},
      {"[study]\nscene = small.ini\n[set]\nseed = 2\n[vary]\nseed = 1:2\n",
       "seed: both in [set] and in [vary]"},
      {"[bogus]\nx = 1\n", "bogus.x: unknown section"},
  };
  for (const auto& c : cases) {
    const std::string path = dir.write("s.ini", c.body);
    const std::string msg = errorOf([&] { parseStudy(path); });
    EXPECT_NE(msg.find(c.needle), std::string::npos) << c.body << " -> " << msg;
  }
  EXPECT_EQ(errorOf([&] { parseStudy(dir.file("absent.ini")); }),
            "study " + dir.file("absent.ini") + ": no such file");
}

TEST(StudyFile, InvalidVariantsAreListedWithTheirParameters) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const study::StudyDef st = parseStudy(dir.write("s.ini",
                                                  "[study]\nscene = small.ini\n[vary]\n"
                                                  "contact.friction = 0.3, -1\n"));
  const std::string msg = errorOf([&] { expandStudy(st); });
  EXPECT_NE(msg.find("1 of 2 variants are invalid: variant 1 (contact.friction=-1)"),
            std::string::npos)
      << msg;
}

// A bad [set] value makes every variant invalid with the same message: it is told once.
TEST(StudyFile, ABadSetValueIsReportedOnce) {
  ScratchDir dir;
  dir.write("small.ini", kSmallScene);
  const study::StudyDef st = parseStudy(dir.write("s.ini",
                                                  "[study]\nscene = small.ini\n[set]\n"
                                                  "contact.friction = -1\n[vary]\nseed = 1:4\n"));
  const std::string msg = errorOf([&] { expandStudy(st); });
  EXPECT_NE(msg.find("4 of 4 variants are invalid: every variant: "), std::string::npos) << msg;
  std::size_t count = 0;
  for (std::size_t at = msg.find("contact.friction"); at != std::string::npos;
       at = msg.find("contact.friction", at + 1))
    ++count;
  EXPECT_EQ(count, 1u) << msg;
}

}  // namespace
}  // namespace liqcrit::test
