// The spring-dashpot law as implemented (force clamped at zero): restitution coefficient and
// contact duration of binary collisions against the analytic values (Schwager & Poeschel
// 2007), and Coulomb sliding of a disc against the analytic slide-to-roll transition.
#include <gtest/gtest.h>

#include <cmath>

#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/sim/contact_law.hpp"
#include "liqcrit/sim/world.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim {
namespace {

using liqcrit::test::relClose;

// docs/physics.md section 4.2 gives these to 3 significant digits.
constexpr double kTableRounding = 2e-3;
// With 2000 steps per contact the time discretisation error of e and t_c is below 1e-3.
constexpr double kFineStepRel = 1e-3;

TEST(ContactLawAnalytic, MatchesPhysicsNotesTable) {
  EXPECT_TRUE(relClose(clampedContactPhase(0.0335), 3.076, kTableRounding));
  EXPECT_TRUE(relClose(clampedRestitution(0.0335), 0.902, kTableRounding));
  EXPECT_TRUE(relClose(clampedContactPhase(0.2155), 2.772, kTableRounding));
  EXPECT_TRUE(relClose(clampedRestitution(0.2155), 0.550, kTableRounding));
  EXPECT_TRUE(relClose(clampedContactPhase(0.591), 2.327, kTableRounding));
  EXPECT_TRUE(relClose(clampedRestitution(0.591), 0.253, kTableRounding));
  EXPECT_DOUBLE_EQ(clampedContactPhase(0.0), M_PI);
}

TEST(ContactLawAnalytic, DampingInvertsRestitution) {
  for (double z : {0.0, 0.01, 0.2, 0.5, 0.7, 0.8, 0.95}) {
    EXPECT_NEAR(dampingRatioForRestitution(clampedRestitution(z)), z, 1e-12) << z;
  }
}

struct Collision {
  double restitution, duration;
};

// Head-on collision of two free discs (radii r1, r2) approaching at 1 m/s; or of one disc with
// a wall grain (r2 < 0: wall of radius -r2).
Collision collide(const SceneDef& scene, double r1, double r2) {
  Packing p;
  p.lx = 0.1;
  const bool wall = r2 < 0;
  const double rb = std::abs(r2);
  const double gap = 1e-6;
  p.grains.push_back(test::grain(0.05 - r1 - 0.5 * gap, 0.01, wall ? 1.0 : 0.5, 0.0, r1));
  p.grains.push_back(test::grain(0.05 + rb + 0.5 * gap, 0.01, wall ? 0.0 : -0.5, 0.0, rb,
                                 wall ? GrainKind::kBottom : GrainKind::kFree));
  World w(scene, p);
  auto& s = w.state();
  std::uint64_t touching = 0;
  bool started = false;
  for (int k = 0; k < 200000; ++k) {
    w.step();
    const bool force = s.pairs.size() > 0 && (s.pairs.fx[0] != 0.0 || s.pairs.fz[0] != 0.0);
    if (force) {
      started = true;
      ++touching;
    } else if (started) {
      break;
    }
  }
  const GrainSnapshot snap = w.snapshot();
  const double vOut = wall ? -snap.vx[0] : snap.vx[1] - snap.vx[0];
  return {vOut / 1.0, static_cast<double>(touching) * w.timeStep()};
}

TEST(ContactLawCollision, RestitutionAndDurationMatchClampedAnalyticValues) {
  for (double e : {0.9, 0.5, 0.3}) {
    for (double r2 : {0.5e-3, 0.4e-3, -0.6e-3}) {
      SceneDef scene = test::unitScene(e, 0.5, 2000.0);
      scene.grains.diameter_min = 0.8e-3;
      const ContactScales sc = deriveScales(scene);
      const double r1 = 0.5e-3;
      const double m1 = scene.grains.density * M_PI * r1 * r1;
      const double m2 = scene.grains.density * M_PI * r2 * r2;
      const double reduced = r2 < 0 ? m1 : m1 * m2 / (m1 + m2);
      const double tc = clampedContactPhase(sc.law.zeta) / std::sqrt(sc.law.kn / reduced);
      const Collision c = collide(scene, r1, r2);
      EXPECT_TRUE(relClose(c.restitution, e, kFineStepRel))
          << e << " " << r2 << " " << c.restitution;
      // Duration counted in whole steps: allow one step besides the discretisation error.
      EXPECT_NEAR(c.duration, tc, kFineStepRel * tc + sc.timeStep) << e << " " << r2;
    }
  }
}

// The time steps of the scenes: at 20 steps per contact (dry.ini) and 10 (the paper's two
// scenes; dt = 4.5e-7 s for the lightest pair, the paper layer's 4.7e-7 s) the restitution of a
// collision of two of the lightest grains stays within kSceneStepRel of the analytic value
// (measured: 0.65% at 20, 2.5% at 10; the error of one collision also depends on where in a
// step the contact starts and ends, so it is not monotone in the step).
constexpr double kSceneStepRel = 0.03;

TEST(ContactLawCollision, SceneTimeStepsKeepRestitution) {
  for (double steps : {10.0, 20.0}) {
    SceneDef scene = test::unitScene(0.5, 0.5, steps);
    scene.grains.diameter_min = 0.8e-3;
    const Collision c = collide(scene, 0.4e-3, 0.4e-3);
    EXPECT_TRUE(relClose(c.restitution, 0.5, kSceneStepRel)) << steps << " " << c.restitution;
  }
}

TEST(ContactLawCollision, ElasticCollisionConservesEnergy) {
  const Collision c = collide(test::unitScene(1.0, 0.5, 2000.0), 0.5e-3, 0.5e-3);
  EXPECT_TRUE(relClose(c.restitution, 1.0, 1e-6));
}

// A disc sliding on a flat support under gravity: friction mu g decelerates it and spins it up
// until it rolls. For a disc (I = m r^2 / 2): rolling starts at t* = v0 / (3 mu g) with
// v = 2 v0 / 3, after which it keeps rolling at that speed.
TEST(ContactLawCoulomb, SlidingDiscStartsRollingAtAnalyticTimeAndSpeed) {
  SceneDef scene = test::unitScene(0.5, 0.4, 20.0);
  scene.grains.gravity = 9.81;
  const double r = 0.5e-3, big = 10.0, v0 = 0.1;
  const ContactScales sc = deriveScales(scene);
  const double m = scene.grains.density * M_PI * r * r;
  const double overlap = m * scene.grains.gravity / sc.law.kn;
  Packing p;
  p.lx = 100.0;
  p.grains.push_back(test::grain(50.0, r - overlap, v0, 0.0, r));
  p.grains.push_back(test::grain(50.0, -big, 0.0, 0.0, big, GrainKind::kBottom));
  World w(scene, p);
  const double mu = scene.contact.friction, g = scene.grains.gravity;
  const double tStar = v0 / (3.0 * mu * g);
  double tRoll = -1.0;
  while (w.time() < 2.0 * tStar) {
    w.step();
    const GrainSnapshot s = w.snapshot();
    const double slip = s.vx[0] + s.spin[0] * r;  // contact point velocity (spin < 0 rolls +x)
    if (tRoll < 0.0 && std::abs(slip) < 1e-4 * v0) tRoll = w.time();
  }
  const GrainSnapshot s = w.snapshot();
  EXPECT_TRUE(relClose(tRoll, tStar, 1e-2)) << tRoll << " vs " << tStar;
  EXPECT_TRUE(relClose(s.vx[0], 2.0 * v0 / 3.0, 1e-3)) << s.vx[0];
  EXPECT_TRUE(relClose(-s.spin[0] * r, 2.0 * v0 / 3.0, 1e-3));
}

}  // namespace
}  // namespace liqcrit::sim
