// The spring-dashpot law as implemented (force clamped at zero): restitution coefficient and
// contact duration of binary collisions against the analytic values (Schwager & Poeschel
// 2007), and Coulomb sliding of a disc against the analytic slide-to-roll transition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/sim/contact/linear_spring_dashpot.hpp"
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
      const LinearSpringDashpot& law = std::get<LinearSpringDashpot>(sc.law);
      const double tc = clampedContactPhase(law.zeta) / std::sqrt(law.kn / reduced);
      const Collision c = collide(scene, r1, r2);
      EXPECT_TRUE(relClose(c.restitution, e, kFineStepRel))
          << e << " " << r2 << " " << c.restitution;
      // Duration counted in whole steps: allow one step besides the discretisation error.
      EXPECT_NEAR(c.duration, tc, kFineStepRel * tc + sc.timeStep) << e << " " << r2;
    }
  }
}

// The time steps of the scenes: at 20 steps per contact (dry.ini, undrained.ini) and 10
// (drained_rough.ini, drained_quasistatic.ini; dt = 4.5e-7 s for the lightest pair, the paper
// layer's 4.7e-7 s) the restitution of a collision of two of the lightest grains stays within
// kSceneStepRel of the analytic value (measured: 0.65% at 20, 2.5% at 10), and at 7 (drained.ini
// since the eight-seed test of docs/work-precision.md; dt = 6.5e-7 s) within kCoarseSceneStepRel
// (measured 4.9%). The error of one collision also depends on where in a step the contact starts
// and ends, so it is not monotone in the step: 8 and 9 steps give 7% and 9%, 10 happens to give
// 2.5%.
constexpr double kSceneStepRel = 0.03;
constexpr double kCoarseSceneStepRel = 0.06;

TEST(ContactLawCollision, SceneTimeStepsKeepRestitution) {
  for (double steps : {7.0, 10.0, 20.0}) {
    SceneDef scene = test::unitScene(0.5, 0.5, steps);
    scene.grains.diameter_min = 0.8e-3;
    const Collision c = collide(scene, 0.4e-3, 0.4e-3);
    const double tolerance = steps < 10.0 ? kCoarseSceneStepRel : kSceneStepRel;
    EXPECT_TRUE(relClose(c.restitution, 0.5, tolerance)) << steps << " " << c.restitution;
  }
}

TEST(ContactLawCollision, ElasticCollisionConservesEnergy) {
  const Collision c = collide(test::unitScene(1.0, 0.5, 2000.0), 0.5e-3, 0.5e-3);
  EXPECT_TRUE(relClose(c.restitution, 1.0, 1e-6));
}

// A disc of radius r on a flat support (a wall grain of radius 10 m), pressed by its weight,
// moving at v0 and spinning at `spin`.
Packing discOnSupport(const SceneDef& scene, double r, double v0, double spin) {
  const double big = 10.0;
  const double m = scene.grains.density * M_PI * r * r;
  const double kn = scene.contact.stiffness_number * scene.shear.normal_stress;  // the law's k_n
  const double overlap = m * scene.grains.gravity / kn;
  Packing p;
  p.lx = 100.0;
  PackedGrain disc = test::grain(50.0, r - overlap, v0, 0.0, r);
  disc.spin = spin;
  p.grains.push_back(disc);
  p.grains.push_back(test::grain(50.0, -big, 0.0, 0.0, big, GrainKind::kBottom));
  return p;
}

// A disc sliding on a flat support under gravity: friction mu g decelerates it and spins it up
// until it rolls. For a disc (I = m r^2 / 2): rolling starts at t* = v0 / (3 mu g) with
// v = 2 v0 / 3, after which it keeps rolling at that speed.
TEST(ContactLawCoulomb, SlidingDiscStartsRollingAtAnalyticTimeAndSpeed) {
  SceneDef scene = test::unitScene(0.5, 0.4, 20.0);
  scene.grains.gravity = 9.81;
  const double r = 0.5e-3, v0 = 0.1;
  World w(scene, discOnSupport(scene, r, v0, 0.0));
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

// Rolling resistance: a disc rolling without slip on a flat support under gravity. The rolling
// torque mu_r R m g (R = r r_s / (r + r_s), r_s the support's radius) decelerates it at
// a = (2/3) mu_r g R / r (I = m r^2 / 2), so it stops at t_s = v0 / a, at distance v0^2 / (2a).
// The spring then holds it: it does not roll back.
constexpr double kRollingRel = 1e-2;  // the tangential and rolling springs' transients

TEST(ContactLawRolling, RollingDiscDeceleratesAsTheAnalyticLawSays) {
  SceneDef scene = test::unitScene(0.5, 0.4, 20.0);
  scene.grains.gravity = 9.81;
  scene.contact.rolling_friction = 0.1;
  const double r = 0.5e-3, big = 10.0, v0 = 0.05;
  World w(scene, discOnSupport(scene, r, v0, -v0 / r));  // rolling towards +x
  const double g = scene.grains.gravity, rr = r * big / (r + big);
  const double a = 2.0 / 3.0 * scene.contact.rolling_friction * g * rr / r;
  const double tStop = v0 / a;
  double tHalf = -1.0, tZero = -1.0;
  double slipWorst = 0.0;
  while (w.time() < 1.5 * tStop) {
    w.step();
    const GrainSnapshot s = w.snapshot();
    if (tHalf < 0.0 && s.vx[0] <= 0.5 * v0) tHalf = w.time();
    if (tZero < 0.0 && s.vx[0] <= 0.0) tZero = w.time();
    if (tZero < 0.0 && w.time() > 0.05 * tStop)
      slipWorst = std::max(slipWorst, std::abs(s.vx[0] + s.spin[0] * r) / v0);
  }
  const GrainSnapshot s = w.snapshot();
  EXPECT_TRUE(relClose(tHalf, 0.5 * tStop, kRollingRel)) << tHalf << " vs " << 0.5 * tStop;
  EXPECT_TRUE(relClose(tZero, tStop, kRollingRel)) << tZero << " vs " << tStop;
  EXPECT_TRUE(relClose(s.x[0] - 50.0, v0 * v0 / (2.0 * a), kRollingRel)) << s.x[0] - 50.0;
  EXPECT_LT(std::abs(s.vx[0]), 1e-2 * v0);  // held, not rolling back
  EXPECT_LT(slipWorst, 1e-3);               // it rolls: the contact point does not slide
}

// Without the term (mu_r = 0) the same disc keeps rolling: the deceleration above is the term's.
TEST(ContactLawRolling, WithoutRollingFrictionTheDiscKeepsRolling) {
  SceneDef scene = test::unitScene(0.5, 0.4, 20.0);
  scene.grains.gravity = 9.81;
  const double r = 0.5e-3, v0 = 0.05;
  World w(scene, discOnSupport(scene, r, v0, -v0 / r));
  for (int k = 0; k < 20000; ++k) w.step();
  EXPECT_TRUE(relClose(w.snapshot().vx[0], v0, 1e-4)) << w.snapshot().vx[0];
}

// The rolling couple conserves angular momentum: two spinning discs pressed together, no
// gravity, keep their total angular momentum about the origin; and the term acts (the relative
// spin differs from the same contact without it).
struct SpinningPair {
  double l0, l, relativeSpin;
};
SpinningPair spinPair(double rollingFriction) {
  SceneDef scene = test::unitScene(0.5, 0.5, 20.0);
  scene.contact.rolling_friction = rollingFriction;
  const double r = 0.5e-3;
  Packing p;
  p.lx = 0.1;
  PackedGrain a = test::grain(0.05 - r + 2e-6, 0.01, 0.02, 0.0, r);
  PackedGrain b = test::grain(0.05 + r - 2e-6, 0.01, -0.02, 0.001, r);
  a.spin = 300.0;
  b.spin = -100.0;
  p.grains = {a, b};
  World w(scene, p);
  auto momentum = [&]() {
    const GrainSnapshot s = w.snapshot();
    const double m = scene.grains.density * M_PI * r * r, inertia = 0.5 * m * r * r;
    double l = 0.0;
    for (int k = 0; k < 2; ++k)
      l += m * (s.x[k] * s.vz[k] - s.z[k] * s.vx[k]) + inertia * s.spin[k];
    return l;
  };
  const double l0 = momentum();
  for (int k = 0; k < 200; ++k) w.step();
  return {l0, momentum(), w.snapshot().spin[0] - w.snapshot().spin[1]};
}

TEST(ContactLawRolling, RollingCoupleConservesAngularMomentum) {
  const SpinningPair with = spinPair(0.3), without = spinPair(0.0);
  EXPECT_NEAR(with.l, with.l0, 1e-9 * std::abs(with.l0));
  EXPECT_GT(std::abs(with.relativeSpin - without.relativeSpin),
            1e-3 * std::abs(without.relativeSpin));
}

}  // namespace
}  // namespace liqcrit::sim
