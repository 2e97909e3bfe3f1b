// Walls as a component: the glued grains' size is a scene key (walls.grain_diameter), validated
// with the rest, and the walls it builds are closed rows of grains of that size, clear of the free
// grains; a layer between rough walls shears.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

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
