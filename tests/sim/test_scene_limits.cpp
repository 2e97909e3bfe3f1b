// Scenes that could never finish (or would exhaust the machine) are refused up front with the
// reason; a state that becomes NaN stops the run at once, naming when and which grain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

using test::refusal;

TEST(SceneLimits, NeverEndingOrOverflowingScenesAreRefusedWithTheReason) {
  const struct {
    const char* set;
    const char* needle;
  } cases[] = {
      {"grains.diameter_sd=1e6", "size_clip = redraw would never finish"},
      {"contact.time_step=1e-300", "above limits.max_steps"},
      {"contact.steps_per_contact=1e9", "above limits.max_steps"},
      {"grains.columns=10000", ""},  // alone: fine (70 rows)
      {"walls.top_mass_scale=1e-12", "walls.top_mass_scale = 1e-12"},
      {"grains.initial_spacing=1e6", "grains.initial_spacing = 1e+06"},
      {"shear.velocity=1e308", "shear.velocity = 1e+308"},
      {"contact.tangential_damping_ratio=1e308", "contact.tangential_damping_ratio = 1e+308"},
  };
  for (const auto& c : cases) {
    const std::string m = refusal(c.set);
    if (*c.needle == 0) {
      EXPECT_EQ(m, "") << c.set;
    } else {
      EXPECT_NE(m.find(c.needle), std::string::npos) << c.set << ": " << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_LT(m.size(), 400u) << "long numbers are shortened: " << m;
    }
  }
  // A window of one diameter with a non-zero spread: redraw could never land inside it.
  try {
    loadScene("[grains]\ndiameter_min = 0.001\ndiameter_max = 0.001\ndiameter_mean = 0.001\n", {},
              "t.ini");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("never finish"), std::string::npos) << e.what();
  }
  // Memory: 1e8 grains; and the limit is a key that raises it.
  const std::string big = "grains.rows=10000";
  const std::string m = [&] {
    try {
      loadScene("", {"grains.columns=10000", big}, "t.ini");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(m.find("above limits.max_memory"), std::string::npos) << m;
  EXPECT_NO_THROW(loadScene("", {"contact.steps_per_contact=1e9", "limits.max_steps=1e20"}, "t"));
}

TEST(SceneLimits, CostEstimateOfTheShippedSceneIsItsMeasuredStepCount) {
  SceneDef s = loadScene("", {}, "default");
  const SceneCost c = estimateCost(s);
  // (compaction_max_time + duration) / dt, with dt from the contact law.
  EXPECT_NEAR(c.steps, (s.shear.compaction_max_time + s.shear.duration) / c.timeStep,
              1e-9 * c.steps);
  EXPECT_GT(c.memoryBytes, 1e6);
  EXPECT_LT(c.memoryBytes, 1e8);
}

TEST(SceneLimits, ANanStateStopsTheRunNamingTheGrain) {
  SceneDef scene = loadScene("[grains]\ncolumns = 8\nrows = 4\n", {}, "t");
  Packing p = generateLoosePacking(scene);
  World w(scene, p);
  for (int k = 0; k < 10; ++k) w.step();
  Packing bad = w.packing();
  bad.grains[3].x = std::nan("");
  try {
    World broken(scene, bad);  // the first neighbour rebuild may already stop it
    for (int k = 0; k < 100; ++k) broken.step();
    ADD_FAILURE() << "a NaN position did not stop the run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("became unstable"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grain"), std::string::npos) << e.what();
  }
}

// One validation: a scene with bad grain and bad fluid values reports both, in one message,
// under the scene's key names; and every key a validation message names is a real scene key.
TEST(SceneValidation, OneMessageWithEveryProblemUnderSceneKeys) {
  std::string m;
  try {
    loadScene(
        "[contact]\nfriction = -1\n[fluid]\nmodel = grid\ngrid_spacing = 0\n"
        "compressibility = 1\n",
        {}, "bad.ini");
  } catch (const InputError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("scene bad.ini"), std::string::npos) << m;
  EXPECT_NE(m.find("contact.friction = -1"), std::string::npos) << m;
  EXPECT_NE(m.find("fluid.grid_spacing = 0"), std::string::npos) << m;
  EXPECT_NE(m.find("fluid.compressibility = 1"), std::string::npos) << m;
  EXPECT_EQ(m.find("cell_size"), std::string::npos) << m;

  const std::vector<std::string> keys = sceneKeys();
  const std::vector<std::vector<std::string>> bad = {
      {"contact.friction=-1", "fluid.model=grid", "fluid.grid_spacing=0"},
      {"fluid.model=grid", "fluid.viscosity=1e9", "fluid.kozeny_constant=0"},
      {"fluid.model=lumped", "fluid.boundary=drained"},
      {"fluid.model=grid", "fluid.permeability=1", "fluid.substeps=5000"},
      {"fluid.model=grid", "fluid.coefficient_tolerance=2", "fluid.lumped_ratio_max=-1"},
      {"grains.diameter_sd=1e6", "walls.top_mass_scale=0", "shear.velocity=1e9"},
      {"contact.steps_per_contact=1e9"},
      {"output.series_interval=1e-12"},
      {"grains.columns=1"},
      {"fluid.model=grid", "fluid.permeability=1e-18", "fluid.compressibility=1e-13",
       "fluid.grid_spacing=0.004", "contact.steps_per_contact=4"},  // an unstable coupling
  };
  for (const auto& sets : bad) {
    std::string msg;
    try {
      loadScene("", sets, "t.ini");
    } catch (const InputError& e) {
      msg = e.what();
    }
    ASSERT_FALSE(msg.empty()) << sets.front();
    // Every "section.key" token of the message.
    for (std::size_t at = 0; (at = msg.find('.', at)) != std::string::npos; ++at) {
      std::size_t b = at, e = at + 1;
      while (b > 0 && (std::islower(static_cast<unsigned char>(msg[b - 1])) || msg[b - 1] == '_'))
        --b;
      while (e < msg.size() && (std::islower(static_cast<unsigned char>(msg[e])) || msg[e] == '_'))
        ++e;
      if (b == at || e == at + 1) continue;  // not a word.word token (a number, "t.ini")
      const std::string token = msg.substr(b, e - b);
      if (token == "t.ini") continue;
      EXPECT_NE(std::find(keys.begin(), keys.end(), token), keys.end())
          << "'" << token << "' in: " << msg;
    }
  }
}

}  // namespace
}  // namespace liqcrit::sim
