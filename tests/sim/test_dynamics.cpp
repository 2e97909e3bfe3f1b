// Conservation laws of the integrator + contact law, periodic wrap, and the Verlet list
// against its brute-force reference.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim {
namespace {

using liqcrit::test::relClose;

// Velocity Verlet without damping: the energy error stays O(dt^2); at 50 steps per contact the
// bounded fluctuation is well below this.
constexpr double kEnergyRel = 2e-4;
// Sums of ~1e2 terms of order 1 that cancel: round-off.
constexpr double kMomentumAbs = 1e-14;

// n random discs (radius 0.4-0.6 mm) in a square region of a periodic box, random velocities.
Packing gas(std::uint64_t seed, int n, double lx, double x0, double width, double speed) {
  Rng rng(seed, 9);
  Packing p;
  p.lx = lx;
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  const double pitch = width / side;
  for (int k = 0; k < n; ++k) {
    const double r = 0.4e-3 + 0.2e-3 * rng.uniform();
    const double jitter = 0.5 * (pitch - 2.0 * r);
    p.grains.push_back(
        test::grain(x0 + (k % side + 0.5) * pitch + jitter * (2 * rng.uniform() - 1),
                    0.002 + (k / side + 0.5) * pitch + jitter * (2 * rng.uniform() - 1),
                    speed * rng.normal(), speed * rng.normal(), r));
  }
  return p;
}

TEST(Dynamics, EnergyIsConservedWithoutDampingOrFriction) {
  SceneDef scene = test::unitScene(1.0, 0.0, 50.0);
  scene.grains.diameter_min = 0.8e-3;
  scene.grains.diameter_max = 1.2e-3;
  scene.grains.gravity = 9.81;
  // A dense gas (pitch ~ 1.05 d) so that collisions are frequent, above a bottom wall.
  Packing p = gas(3, 64, 0.0105, 0.0, 0.0105, 0.5);
  for (int k = 0; k < 11; ++k)
    p.grains.push_back(test::grain((k + 0.5) * 0.0105 / 11, 0.0, 0, 0, 0.5e-3, GrainKind::kBottom));
  World w(scene, p);
  const double e0 = w.totalMechanicalEnergy();
  double worst = 0.0;
  std::uint64_t contacts = 0;
  for (int k = 0; k < 20000; ++k) {
    w.step();
    if (k % 100 == 0) {
      worst = std::max(worst, std::abs(w.totalMechanicalEnergy() - e0));
      contacts += static_cast<std::uint64_t>(w.diagnostics().coordinationNumber * 64);
    }
  }
  EXPECT_GT(contacts, 100u);  // the test must exercise contacts
  EXPECT_LT(worst / e0, kEnergyRel) << worst / e0;
  // With damping, the same gas loses energy (the check above could otherwise be vacuous).
  SceneDef damped = scene;
  damped.contact.restitution = 0.5;
  World wd(damped, p);
  for (int k = 0; k < 20000; ++k) wd.step();
  EXPECT_LT(wd.totalMechanicalEnergy(), 0.99 * e0);
}

TEST(Dynamics, LinearAndAngularMomentumAreConserved) {
  SceneDef scene = test::unitScene(0.5, 0.5, 20.0);  // damping and friction on
  scene.grains.diameter_min = 0.8e-3;
  scene.grains.diameter_max = 1.2e-3;
  // A compact cluster in the middle of a long box: no wrap, so x positions are plain.
  const Packing p = gas(5, 49, 0.2, 0.095, 0.0091, 1.0);
  World w(scene, p);
  auto momenta = [&](double& px, double& pz, double& l, double& scale) {
    const GrainSnapshot s = w.snapshot();
    px = pz = l = scale = 0.0;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double m = scene.grains.density * M_PI * s.radius[k] * s.radius[k];
      px += m * s.vx[k];
      pz += m * s.vz[k];
      l += m * (s.x[k] * s.vz[k] - s.z[k] * s.vx[k]) +
           0.5 * m * s.radius[k] * s.radius[k] * s.spin[k];
      scale += m * std::hypot(s.vx[k], s.vz[k]);
    }
  };
  double px0, pz0, l0, scale0;
  momenta(px0, pz0, l0, scale0);
  for (int k = 0; k < 5000; ++k) w.step();
  double px, pz, l, scale;
  momenta(px, pz, l, scale);
  EXPECT_GT(w.state().profile.neighbourRebuilds, 1u);
  EXPECT_LT(scale, 0.9 * scale0);  // collisions happened and dissipated
  EXPECT_NEAR(px / scale0, px0 / scale0, kMomentumAbs * 100);
  EXPECT_NEAR(pz / scale0, pz0 / scale0, kMomentumAbs * 100);
  EXPECT_NEAR(l / (scale0 * 0.1), l0 / (scale0 * 0.1), kMomentumAbs * 1000);
}

// The same oblique collision in the middle of the box and straddling the periodic boundary.
TEST(Dynamics, CollisionAcrossThePeriodicBoundaryEqualsOneInside) {
  const SceneDef scene = test::unitScene(0.5, 0.5, 20.0);
  auto run = [&](double xc) {
    Packing p;
    p.lx = 0.01;
    p.grains.push_back(test::grain(xc - 0.6e-3, 0.005, 0.7, 0.05, 0.5e-3));
    p.grains.push_back(test::grain(xc + 0.6e-3, 0.0053, -0.3, 0.0, 0.5e-3));
    World w(scene, p);
    for (int k = 0; k < 3000; ++k) w.step();
    return w.snapshot();
  };
  const GrainSnapshot in = run(0.005), across = run(0.0);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(in.vx[k], across.vx[k], 1e-9);
    EXPECT_NEAR(in.vz[k], across.vz[k], 1e-9);
    EXPECT_NEAR(in.spin[k], across.spin[k], 1e-6);
    EXPECT_NEAR(in.z[k], across.z[k], 1e-12);
    const double dx = std::remainder(in.x[k] - across.x[k] - 0.005, 0.01);
    EXPECT_NEAR(dx, 0.0, 1e-12);
  }
  EXPECT_GT(std::abs(in.vz[1]), 0.01);  // the collision did happen (oblique: z velocity)
}

TEST(Neighbours, VerletListEqualsBruteForceOnSeededLayers) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SceneDef scene = test::smallLayerScene();
    scene.seed = seed;
    World w(scene, generateLoosePacking(scene));
    compact(w);
    for (int k = 0; k < 3; ++k) {
      auto& s = w.state();
      rebuildNeighbours(s);
      const auto fast = listedPairs(s), slow = bruteForcePairs(s);
      ASSERT_EQ(fast.size(), slow.size()) << seed;
      for (std::size_t q = 0; q < fast.size(); ++q) {
        EXPECT_EQ(fast[q].a, slow[q].a);
        EXPECT_EQ(fast[q].b, slow[q].b);
        EXPECT_EQ(fast[q].shift, slow[q].shift);
      }
      EXPECT_GT(fast.size(), scene.grains.columns * scene.grains.rows);
      w.setPhase(Phase::kShear);
      for (int m = 0; m < 500; ++m) w.step();
    }
  }
}

TEST(Neighbours, TangentialHistorySurvivesRebuildsAndSorting) {
  SceneDef scene = test::smallLayerScene();
  World w(scene, generateLoosePacking(scene));
  compact(w);
  w.setPhase(Phase::kShear);
  for (int m = 0; m < 200; ++m) w.step();
  auto& s = w.state();
  // Total history by id pair before and after a forced rebuild (which re-sorts the grains).
  auto history = [&]() {
    std::vector<std::pair<std::uint64_t, std::pair<double, double>>> h;
    const auto& state = s.pairs.states<LinearSpringDashpot>();
    for (std::size_t k = 0; k < s.pairs.size(); ++k)
      if (state[k].xi != 0.0) {
        std::uint32_t a = s.g.id[s.pairs.i[k]], b = s.g.id[s.pairs.j[k]];
        if (a > b) std::swap(a, b);
        h.emplace_back((std::uint64_t(a) << 32) | b, std::make_pair(state[k].xi, 0.0));
      }
    std::sort(h.begin(), h.end());
    return h;
  };
  const auto before = history();
  rebuildNeighbours(s);
  const auto after = history();
  ASSERT_GT(before.size(), 10u);
  EXPECT_EQ(before, after);
}

// With rolling resistance the rolling law's state (xi and the rolling couple) is carried too.
TEST(Neighbours, RollingStateSurvivesRebuildsAndSorting) {
  SceneDef scene = test::smallLayerScene();
  scene.contact.rolling_friction = 0.2;
  World w(scene, generateLoosePacking(scene));
  compact(w);
  w.setPhase(Phase::kShear);
  for (int m = 0; m < 200; ++m) w.step();
  auto& s = w.state();
  ASSERT_THROW(s.pairs.states<LinearSpringDashpot>(), std::logic_error);  // the rolling law runs
  auto history = [&]() {
    std::vector<std::pair<std::uint64_t, std::pair<double, double>>> h;
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      const RollingSpringDashpot::PairState& st = s.pairs.states<RollingSpringDashpot>()[k];
      if (st.rollingTorque == 0.0) continue;
      std::uint32_t a = s.g.id[s.pairs.i[k]], b = s.g.id[s.pairs.j[k]];
      if (a > b) std::swap(a, b);
      h.emplace_back((std::uint64_t(a) << 32) | b, std::make_pair(st.base.xi, st.rollingTorque));
    }
    std::sort(h.begin(), h.end());
    return h;
  };
  const auto before = history();
  rebuildNeighbours(s);
  ASSERT_GT(before.size(), 10u);
  EXPECT_EQ(before, history());
}

TEST(Walls, ServoHoldsTheNormalStressOfACompactedLayer) {
  SceneDef scene = test::smallLayerScene();
  World w(scene, generateLoosePacking(scene));
  const CompactionResult c = compact(w);
  EXPECT_TRUE(c.settled);
  w.takeWallForceAverage();
  for (int k = 0; k < 4000; ++k) w.step();
  const WallForceAverage f = w.takeWallForceAverage();
  EXPECT_TRUE(relClose(f.normalForce / w.lx(), scene.shear.normal_stress, 0.02))
      << f.normalForce / w.lx();
  const LayerDiagnostics d = w.diagnostics();
  EXPECT_GT(d.porosity, 0.1);
  EXPECT_LT(d.porosity, 0.3);
  EXPECT_GT(d.coordinationNumber, 2.5);
}

}  // namespace
}  // namespace liqcrit::sim
