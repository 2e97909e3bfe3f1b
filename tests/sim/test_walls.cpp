// Walls as a component: the glued grains' size is a scene key (walls.grain_diameter), validated
// with the rest, and the walls it builds are closed rows of grains of that size, clear of the free
// grains; a layer between rough walls shears. The free-wall contacts' friction (walls.friction)
// is validated with the scene, set on exactly the free-wall pairs of the list and kept across
// neighbour rebuilds, and a disc sliding on a wall grain slows at the analytic rate it gives.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "../../simulator/src/contact/pair_law_data.hpp"
#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim {
namespace {

using test::refusal;

TEST(Walls, GrainDiameterIsValidatedWithTheScene) {
  EXPECT_EQ(refusal("walls.grain_diameter=0"), "");
  EXPECT_EQ(refusal("walls.grain_diameter=3e-3"), "");
  for (const char* bad : {"walls.grain_diameter=1e-4", "walls.grain_diameter=-1",
                          "walls.grain_diameter=0.05", "walls.grain_diameter=nan"}) {
    const std::string m = refusal(bad);
    EXPECT_NE(m.find("t.ini"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("walls.grain_diameter"), std::string::npos) << bad << ": " << m;
  }
}

TEST(Walls, FrictionIsValidatedWithTheScene) {
  EXPECT_EQ(refusal("walls.friction=contact"), "");
  EXPECT_EQ(refusal("walls.friction=0"), "");
  EXPECT_EQ(refusal("walls.friction=1.5"), "");
  for (const char* bad :
       {"walls.friction=-0.1", "walls.friction=11", "walls.friction=nan", "walls.friction=rough"}) {
    const std::string m = refusal(bad);
    EXPECT_NE(m.find("t.ini"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("walls.friction"), std::string::npos) << bad << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << bad << ": " << m;
  }
  SceneDef scene = loadScene("", {"walls.friction=1.5"}, "t.ini");
  ASSERT_TRUE(scene.walls.friction.has_value());
  EXPECT_DOUBLE_EQ(*scene.walls.friction, 1.5);
  EXPECT_NE(formatScene(scene).find("friction = 1.5"), std::string::npos);
  EXPECT_FALSE(loadScene("", {}, "t.ini").walls.friction.has_value());
}

// Every pair of the list: walls.friction between a free grain and a glued one, contact.friction
// between two free grains, after the compaction and after the shear has rebuilt the list.
TEST(Walls, FrictionSitsOnTheFreeWallPairsAcrossRebuilds) {
  SceneDef scene = test::smallLayerScene();
  scene.contact.friction = 0.4;
  scene.walls.friction = 1.25;
  World w(scene, generateLoosePacking(scene));
  auto check = [&](const char* when) {
    auto& s = w.state();
    const auto* law = dynamic_cast<const PairLawDataFor<LinearSpringDashpot>*>(s.pairs.law.get());
    ASSERT_NE(law, nullptr);
    std::size_t wallPairs = 0, freePairs = 0;
    for (std::size_t k = 0; k < s.pairs.i.size(); ++k) {
      const bool wall = s.pairs.i[k] >= s.nFree || s.pairs.j[k] >= s.nFree;
      EXPECT_EQ(law->constants[k].friction, wall ? 1.25 : 0.4) << when << " pair " << k;
      ++(wall ? wallPairs : freePairs);
    }
    EXPECT_GT(wallPairs, 0u) << when;
    EXPECT_GT(freePairs, 0u) << when;
  };
  for (int k = 0; k < 20000; ++k) w.step();
  check("after the compaction");
  w.setPhase(Phase::kShear);
  for (int k = 0; k < 4000; ++k) w.step();
  check("after the shear");
}

// A checkpoint keeps gamma_n per pair (its format as before the key); the loaded World puts
// walls.friction back on its wall pairs and runs on as the saved one does.
TEST(Walls, FrictionSurvivesACheckpoint) {
  SceneDef scene = test::smallLayerScene();
  scene.walls.friction = 1.25;
  World saved(scene, generateLoosePacking(scene));
  for (int k = 0; k < 20000; ++k) saved.step();
  CheckpointWriter out;
  saved.saveState(out);
  const auto dir =
      std::filesystem::temp_directory_path() / ("liqcrit-test-walls-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "walls.checkpoint").string();
  out.save(path);
  World loaded(scene, generateLoosePacking(scene));
  CheckpointReader in(path);
  loaded.loadState(in);
  std::filesystem::remove_all(dir);
  auto& s = loaded.state();
  const auto* law = dynamic_cast<const PairLawDataFor<LinearSpringDashpot>*>(s.pairs.law.get());
  ASSERT_NE(law, nullptr);
  std::size_t wallPairs = 0;
  for (std::size_t k = 0; k < s.pairs.j.size(); ++k)
    if (s.pairs.j[k] >= s.nFree) {
      EXPECT_EQ(law->constants[k].friction, 1.25) << k;
      ++wallPairs;
    }
  EXPECT_GT(wallPairs, 0u);
  for (int k = 0; k < 2000; ++k) {
    saved.step();
    loaded.step();
  }
  EXPECT_EQ(saved.stateHash(), loaded.stateHash());
}

// A disc sliding on a flat wall grain under gravity slows at mu_w g until it rolls, at
// t* = v0 / (3 mu_w g) (I = m r^2 / 2), with mu_w = walls.friction, not contact.friction.
TEST(Walls, DiscSlidingOnAWallGrainFeelsTheWallsFriction) {
  SceneDef scene = test::unitScene(0.5, 0.2, 20.0);
  scene.grains.gravity = 9.81;
  scene.walls.friction = 0.6;
  const double r = 0.5e-3, v0 = 0.1, big = 10.0;
  const double m = scene.grains.density * M_PI * r * r;
  const double overlap =
      m * scene.grains.gravity / (scene.contact.stiffness_number * scene.shear.normal_stress);
  Packing p;
  p.lx = 100.0;
  p.grains.push_back(test::grain(50.0, r - overlap, v0, 0.0, r));
  p.grains.push_back(test::grain(50.0, -big, 0.0, 0.0, big, GrainKind::kBottom));
  World w(scene, p);
  const double tStar = v0 / (3.0 * 0.6 * scene.grains.gravity);
  double tRoll = -1.0;
  while (w.time() < 2.0 * tStar) {
    w.step();
    const GrainSnapshot s = w.snapshot();
    if (tRoll < 0.0 && std::abs(s.vx[0] + s.spin[0] * r) < 1e-4 * v0) tRoll = w.time();
  }
  // The slide-to-roll time within 1% (the contact law test's tolerance for the same transient).
  EXPECT_TRUE(liqcrit::test::relClose(tRoll, tStar, 1e-2)) << tRoll << " vs " << tStar;
}

// Glued grains of one size: ceil(lx / D) per wall, overlapping their neighbours (closed), on the
// centre lines; every free grain clear of them.
TEST(Walls, FixedDiameterWallsAreClosedRowsClearOfTheFreeGrains) {
  SceneDef scene = test::smallLayerScene();
  scene.walls.grain_diameter = 2.5e-3;
  const Packing p = generateLoosePacking(scene);
  const std::size_t expected = static_cast<std::size_t>(std::ceil(p.lx / 2.5e-3));
  for (GrainKind kind : {GrainKind::kBottom, GrainKind::kTop}) {
    std::vector<double> xs;
    for (const PackedGrain& g : p.grains)
      if (g.kind == kind) {
        EXPECT_DOUBLE_EQ(g.radius, 1.25e-3);
        EXPECT_DOUBLE_EQ(g.z, kind == GrainKind::kBottom ? p.bottomZ : p.topZ);
        xs.push_back(g.x);
      }
    ASSERT_EQ(xs.size(), expected);
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const double next = k + 1 < xs.size() ? xs[k + 1] : xs[0] + p.lx;
      EXPECT_LE(next - xs[k], 2.5e-3 * (1.0 + 1e-12));  // neighbours touch or overlap
    }
  }
  for (const PackedGrain& f : p.grains) {
    if (f.kind != GrainKind::kFree) continue;
    for (const PackedGrain& g : p.grains) {
      if (g.kind == GrainKind::kFree) continue;
      double dx = std::abs(f.x - g.x);
      dx = std::min(dx, p.lx - dx);
      EXPECT_GE(std::hypot(dx, f.z - g.z), f.radius + g.radius) << f.x << " " << f.z;
    }
  }
}

// A short shear between rough walls: compaction and shear run, and the stress is carried.
TEST(Walls, LayerBetweenRoughWallsShears) {
  SceneDef scene = test::smallLayerScene();
  scene.walls.grain_diameter = 2.5e-3;
  World w(scene, generateLoosePacking(scene));
  for (int k = 0; k < 20000; ++k) w.step();
  w.setPhase(Phase::kShear);
  w.takeWallForceAverage();
  for (int k = 0; k < 4000; ++k) w.step();
  const WallForceAverage f = w.takeWallForceAverage();
  EXPECT_TRUE(std::isfinite(f.shearForce));
  EXPECT_GT(f.normalForce, 0.0);
  EXPECT_GT(f.shearForce, 0.0);
}

}  // namespace
}  // namespace liqcrit::sim
