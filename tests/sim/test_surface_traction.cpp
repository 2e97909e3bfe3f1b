// Tractions across a separating surface (simulator/src/output/surface_traction.hpp): hand values
// for the signs, the periodic wrap and the form drag; on a real packing the contact traction
// equals the slow reference (the contact forces on every grain of the upper block, summed); and
// in a settled dry layer the normal traction across any separating surface, flat or not, carries
// the top wall's load.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../simulator/src/output/surface_traction.hpp"
#include "../../simulator/src/world_state.hpp"
#include "contacts_support.hpp"
#include "dem_support.hpp"
#include "liqcrit/sim/protocol.hpp"

namespace liqcrit::sim {
namespace {

constexpr double kExact = 1e-12;  // relative: sums of a few terms
// Relative: the normal traction across a surface against the top wall's load, averaged over the
// same steps of a settled layer (what is left is the upper block's acceleration).
constexpr double kSettledBalance = 0.02;

using test::Contacts;

TEST(SurfaceTraction, HeightIsLinearBetweenColumnCentresAndPeriodic) {
  const SurfaceLine s{1.0, {0.0, 2.0, 4.0, 2.0}, true};
  EXPECT_NEAR(surfaceHeight(s, 0.5), 0.0, kExact);
  EXPECT_NEAR(surfaceHeight(s, 1.0), 1.0, kExact);
  EXPECT_NEAR(surfaceHeight(s, 2.5), 4.0, kExact);
  EXPECT_NEAR(surfaceHeight(s, 0.0), 1.0, kExact);    // between the last column and the first
  EXPECT_NEAR(surfaceHeight(s, 4.25), 0.5, kExact);   // x beyond L wraps
  EXPECT_NEAR(surfaceHeight(s, -0.75), 2.5, kExact);  // 3.25: 3/4 of the way from 4 to 2
}

TEST(SurfaceTraction, SignsFollowTheTopWallsStresses) {
  // L = 4; a flat plane at z = 1. Pair 0: grain 0 below, grain 1 above, force on 0 = (2, -5):
  // the lower grain is pushed down and along +x, so the upper block feels (-2, +5): t_n = 5/4,
  // t_s = 2/4. Pair 1: the same with the roles of i and j swapped (force on the upper grain 2
  // from grain 3 below: (-1, 3)). Pair 2 inside the lower block, pair 3 not touching.
  const SurfaceLine plane{1.0, std::vector<double>(4, 1.0), true};
  Contacts c;
  c.x = {0.5, 0.6, 2.5, 2.4, 3.0};
  c.z = {0.8, 1.2, 1.3, 0.7, 0.2};
  c.i = {0, 2, 0, 1};
  c.j = {1, 3, 4, 2};
  c.shift = {0, 0, 0, 0};
  c.fx = {2.0, -1.0, 7.0, 0.0};
  c.fz = {-5.0, 3.0, 9.0, 0.0};
  const ContactTraction t = contactTraction(plane, c.view());
  EXPECT_NEAR(t.normal, (5.0 + 3.0) / 4.0, kExact);
  EXPECT_NEAR(t.shear, (2.0 + 1.0) / 4.0, kExact);
  EXPECT_EQ(t.pairs, 2u);
}

TEST(SurfaceTraction, SideUsesTheWrappedPosition) {
  // A surface high near x = 0 and low elsewhere: a grain at x = 4.4 (unwrapped; 0.4 wrapped)
  // with z = 1.5 is below it there, but would be above it at x = 4.4 unwrapped-clamped.
  const SurfaceLine s{1.0, {2.0, 1.0, 1.0, 1.0}, true};
  Contacts c;
  c.x = {4.4, 4.4};
  c.z = {1.5, 3.0};
  c.i = {0};
  c.j = {1};
  c.shift = {0};
  c.fx = {0.0};
  c.fz = {-4.0};
  ASSERT_LT(c.z[0], surfaceHeight(s, c.x[0]));
  EXPECT_NEAR(contactTraction(s, c.view()).normal, 1.0, kExact);  // grain 0 below: crosses
  c.z[0] = 2.5;                                                   // now both above
  EXPECT_EQ(contactTraction(s, c.view()).pairs, 0u);
}

TEST(SurfaceTraction, FormDragIsTheIntegralOfPressureAlongTheHeight) {
  // A flat surface has none, whatever the pressure.
  EXPECT_EQ(formDrag({1.0, {3.0, 3.0, 3.0}, true}, {1.0, 5.0, 2.0}), 0.0);
  // A closed surface under a uniform pressure has none either.
  EXPECT_NEAR(formDrag({1.0, {0.0, 1.0, 3.0, 1.0}, true}, {7.0, 7.0, 7.0, 7.0}), 0.0, kExact);
  // Rising from column 0 to 1 under P = (4, 2): (4 + 2)/2 (1 - 0); flat from 1 to 2; falling
  // back to column 0 under (0, 4) on the closing segment: (0 + 4)/2 (0 - 1). L = 3.
  EXPECT_NEAR(formDrag({1.0, {0.0, 1.0, 1.0}, true}, {4.0, 2.0, 0.0}), (3.0 - 2.0) / 3.0, kExact);
  // An open surface has no closing segment.
  EXPECT_NEAR(formDrag({1.0, {0.0, 1.0, 1.0}, false}, {4.0, 2.0, 0.0}), 3.0 / 3.0, kExact);
}

// A settled small layer (dry), in the shear phase for a few steps.
World& settledLayer() {
  static World* w = [] {
    SceneDef scene = test::smallLayerScene();
    scene.grains.columns = 20;
    scene.grains.rows = 8;
    scene.shear.compaction_max_time = 0.05;
    auto* world = new World(scene, generateLoosePacking(scene));
    compact(*world);
    return world;
  }();
  return *w;
}

// A zigzag between two heights, and a flat plane, both inside the layer.
std::vector<SurfaceLine> surfacesInside(const World& w) {
  const auto& s = w.state();
  const double z0 = s.bottomZ, h = s.top.z - s.bottomZ;
  const std::size_t n = 10;
  SurfaceLine flat{s.lx / n, std::vector<double>(n, z0 + 0.5 * h), true};
  SurfaceLine zigzag{s.lx / n, std::vector<double>(n), true};
  for (std::size_t c = 0; c < n; ++c) zigzag.h[c] = z0 + (c % 2 ? 0.3 : 0.65) * h;
  return {flat, zigzag};
}

TEST(SurfaceTraction, EqualsTheContactForcesOnTheUpperBlock) {
  World& w = settledLayer();
  for (int k = 0; k < 50; ++k) w.step();
  const ContactForcesView c = w.contactForces();
  for (const SurfaceLine& line : surfacesInside(w)) {
    // Slow reference: the contact force on each grain above the line, from every pair; pairs
    // inside the upper block cancel in the sum.
    std::vector<double> gx(c.grains, 0.0), gz(c.grains, 0.0);
    for (std::size_t k = 0; k < c.pairs; ++k) {
      gx[c.i[k]] += c.fx[k];
      gz[c.i[k]] += c.fz[k];
      gx[c.j[k]] -= c.fx[k];
      gz[c.j[k]] -= c.fz[k];
    }
    double ux = 0.0, uz = 0.0, scale = 0.0;
    for (std::size_t g = 0; g < c.grains; ++g)
      if (c.z[g] > surfaceHeight(line, c.x[g])) {
        ux += gx[g];
        uz += gz[g];
        scale += std::abs(gz[g]);
      }
    const double lx = line.dx * static_cast<double>(line.h.size());
    const ContactTraction t = contactTraction(line, c);
    EXPECT_NEAR(t.normal, uz / lx, 1e-9 * scale / lx);
    EXPECT_NEAR(t.shear, -ux / lx, 1e-9 * scale / lx);
    EXPECT_GT(t.pairs, 5u);
  }
}

TEST(SurfaceTraction, SettledLayerCarriesTheWallLoadAcrossAnySurface) {
  World& w = settledLayer();
  w.takeWallForceAverage();
  std::vector<double> sum(2, 0.0);
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) {
    w.step();
    const std::vector<SurfaceLine> lines = surfacesInside(w);
    for (std::size_t q = 0; q < lines.size(); ++q)
      sum[q] += contactTraction(lines[q], w.contactForces()).normal;
  }
  const double wall = w.takeWallForceAverage().normalForce / w.lx();
  ASSERT_GT(wall, 0.5 * w.scene().shear.normal_stress);
  for (double s : sum) EXPECT_NEAR(s / steps / wall, 1.0, kSettledBalance);
}

}  // namespace
}  // namespace liqcrit::sim
