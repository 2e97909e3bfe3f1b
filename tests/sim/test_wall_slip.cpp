// Wall slip (docs/simulator.md "Velocity profile and wall slip"): a small dry layer sheared
// between the shipped walls (glued grains of the free grains' sizes) lets its first free row
// slide faster than the no-slip (linear) value, and between rough walls (walls.grain_diameter =
// 2.5 mm) holds it at or below that value while the bulk shears, with or without friction on
// the free-wall contacts (walls.friction). The measured slips of the full-size scenes are in
// the docs and the scenes' headers; this is the small, fast version.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "dem_support.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/velocity_profile.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

class ProfileObserver : public ShearObserver {
 public:
  ProfileObserver(VelocityProfile& p, double from) : profile_(p), from_(from) {}
  void series(const World& w, const SeriesRecord& r) override {
    profile_.sample(w, r.time >= from_);
  }

 private:
  VelocityProfile& profile_;
  double from_;
};

// The layer: 12 columns x 16 rows of the paper's grains, dry, sheared for `duration` s; the
// profile over the second half. `wallDiameter` 0: the shipped walls.
ProfileSummary shearSmallLayer(double wallDiameter, std::uint64_t seed, double duration,
                               std::optional<double> wallFriction = std::nullopt) {
  SceneDef scene = test::smallLayerScene();
  scene.seed = seed;
  scene.grains.columns = 12;
  scene.grains.rows = 16;
  scene.walls.grain_diameter = wallDiameter;
  scene.walls.friction = wallFriction;
  scene.shear.duration = duration;
  scene.output.frame_interval = 0.0;
  World w(scene, generateLoosePacking(scene));
  compact(w);
  VelocityProfile profile(w, w.diagnostics().wallHeight);
  ProfileObserver obs(profile, 0.5 * duration);
  shear(w, obs);
  return summarise(meanOf(profile.run()), scene.shear.velocity);
}

// 0.03 s of shear (a shear strain of about 1.3), the profile over the second half, seed 1.
// Measured on this layer (0.03 s): shipped walls 5.32 / 0.13 (seed 1), 1.33 / -0.04 (seed 2)
// at the bottom / top; 2.5 mm walls 0.056 / 0.112 and 0.071 / 0.294. The rough walls hold their
// first row at or below the no-slip value (the shear sits in the bulk); the shipped walls let it
// slide, here at the bottom.
TEST(WallSlip, ShippedWallsSlipRoughWallsDoNot) {
  constexpr double kDuration = 0.03, kRoughWall = 2.5e-3;
  constexpr double kNoSlipMargin = 1.1;  // first row at most 10% faster than no slip
  const ProfileSummary shipped = shearSmallLayer(0.0, 1, kDuration);
  const ProfileSummary rough = shearSmallLayer(kRoughWall, 1, kDuration);
  std::printf("slip bottom / top: shipped walls %.3f / %.3f, 2.5 mm walls %.3f / %.3f\n",
              shipped.slipBottom, shipped.slipTop, rough.slipBottom, rough.slipTop);
  std::printf("slip length bottom / top (mm): shipped %.3f / %.3f, 2.5 mm %.3f / %.3f\n",
              shipped.slipLengthBottom * 1e3, shipped.slipLengthTop * 1e3,
              rough.slipLengthBottom * 1e3, rough.slipLengthTop * 1e3);
  EXPECT_LE(rough.slipBottom, kNoSlipMargin);
  EXPECT_LE(rough.slipTop, kNoSlipMargin);
  // The layer still shears in its bulk between the rough walls.
  EXPECT_GT(rough.shearRateBulk, 0.5 * rough.shearRateNominal);
  // The shipped walls slip measurably: the mean of the two walls is above 1.5.
  EXPECT_GT(0.5 * (shipped.slipBottom + shipped.slipTop), 1.5);
}

// The 2.5 mm walls' bumps alone stop the slide: with frictionless free-wall contacts
// (walls.friction = 0) the first row stays within 10% above no slip at both walls, while the
// shipped walls' first row, frictionless, slides (the mean of the two walls above 1.5).
// Measured (seed 1, 0.03 s): 2.5 mm walls 1.04 / 0.23 at the bottom / top (0.056 / 0.112 with
// contact.friction: friction deepens the hold), shipped walls -0.30 / 14.8.
TEST(WallSlip, RoughWallsHoldTheirFirstRowWithoutFriction) {
  constexpr double kDuration = 0.03, kRoughWall = 2.5e-3;
  constexpr double kNoSlipMargin = 1.1;
  const ProfileSummary rough = shearSmallLayer(kRoughWall, 1, kDuration, 0.0);
  const ProfileSummary shipped = shearSmallLayer(0.0, 1, kDuration, 0.0);
  std::printf("walls.friction = 0: slip bottom / top: shipped %.3f / %.3f, 2.5 mm %.3f / %.3f\n",
              shipped.slipBottom, shipped.slipTop, rough.slipBottom, rough.slipTop);
  EXPECT_LE(rough.slipBottom, kNoSlipMargin);
  EXPECT_LE(rough.slipTop, kNoSlipMargin);
  EXPECT_GT(0.5 * (shipped.slipBottom + shipped.slipTop), 1.5);
}

}  // namespace
}  // namespace liqcrit::sim
