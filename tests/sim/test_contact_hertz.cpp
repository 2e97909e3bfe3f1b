// The Hertz-Tsuji law (contact/hertz_tsuji.hpp): its scaled collision against the analytic
// undamped duration, the damping's inversion, the sign and symmetry of one evaluation, an
// undamped head-on collision that conserves energy, the restitution and duration of damped
// collisions against the scaled collision, and a layer that settles and holds sigma_n.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/contact/hertz_tsuji.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim {
namespace {

using liqcrit::test::relClose;

SceneDef hertzScene(double restitution, double stepsPerContact) {
  SceneDef s = test::unitScene(restitution, 0.5, stepsPerContact);
  s.contact.law = "hertz";
  return s;
}

TEST(HertzScaledCollision, UndampedDurationIsTheAnalyticOne) {
  // X_max from 1/2 = (2/5) X_max^(5/2); int_0^1 (1 - u^(5/2))^(-1/2) du = (2/5) B(2/5, 1/2).
  const double xMax = std::pow(1.25, 0.4);
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const ScaledCollision c = tsujiCollision(0.0);
  EXPECT_NEAR(c.restitution, 1.0, 1e-9);
  EXPECT_NEAR(c.duration, 2.0 * xMax * integral, 1e-8);
}

TEST(HertzScaledCollision, DampingInvertsRestitutionAndDecreasesIt) {
  double previous = 1.0;
  for (double alpha : {0.05, 0.3, 1.0, 2.0, 2.5}) {
    const double e = tsujiCollision(alpha).restitution;
    EXPECT_LT(e, previous) << alpha;
    previous = e;
    EXPECT_NEAR(tsujiDampingForRestitution(e), alpha, 1e-7) << alpha;
  }
  EXPECT_GT(tsujiCollision(tsujiDampingForRestitution(kHertzRestitutionMin)).restitution, 0.099);
  EXPECT_EQ(tsujiDampingForRestitution(1.0), 0.0);
}

// One evaluation, and the same pair seen from j: the force on j is minus the force on i, the
// torques swap, the normal force pushes the discs apart and the tangential force opposes the
// sliding of the contact points; apart, the force is zero and the state is cleared.
TEST(HertzEvaluation, SignsAndSymmetry) {
  const HertzTsuji law = std::get<HertzTsuji>(deriveScales(hertzScene(0.5, 20.0)).law);
  const HertzTsuji::PairConstants pc = law.pairConstants(1e-3);
  const double ri = 0.5e-3, rj = 0.4e-3, dist = ri + rj - 2e-6, angle = 0.7;
  const double dx = dist * std::cos(angle), dz = dist * std::sin(angle);
  const double dvx = 0.3, dvz = -0.1, wi = 40.0, wj = -15.0, dt = 1e-8;
  HertzTsuji::PairState si, sj;
  const ContactForce fi =
      law.evaluate(ContactPair<HertzTsuji>{{dx, dz, ri, rj, dvx, dvz, wi, wj, dt}, pc, si});
  const ContactForce fj =
      law.evaluate(ContactPair<HertzTsuji>{{-dx, -dz, rj, ri, -dvx, -dvz, wj, wi, dt}, pc, sj});
  ASSERT_TRUE(fi.touching);
  const double scale = std::hypot(fi.fx, fi.fz);
  EXPECT_NEAR(fj.fx, -fi.fx, 1e-12 * scale);
  EXPECT_NEAR(fj.fz, -fi.fz, 1e-12 * scale);
  EXPECT_NEAR(fj.ti, fi.tj, 1e-12 * std::abs(fi.tj));
  EXPECT_NEAR(fj.tj, fi.ti, 1e-12 * std::abs(fi.ti));
  const double nx = std::cos(angle), nz = std::sin(angle), tx = -nz, tz = nx;
  EXPECT_LT(fi.fx * nx + fi.fz * nz, 0.0);  // i is pushed away from j
  const double li = ri - 0.5 * (ri + rj - dist), lj = rj - 0.5 * (ri + rj - dist);
  const double vt = dvx * tx + dvz * tz + wi * li + wj * lj;
  EXPECT_LT((fi.fx * tx + fi.fz * tz) * vt, 0.0);  // friction opposes the slip
  EXPECT_NE(si.xi, 0.0);
  const ContactForce apart = law.evaluate(
      ContactPair<HertzTsuji>{{2.0 * dx, 2.0 * dz, ri, rj, dvx, dvz, wi, wj, dt}, pc, si});
  EXPECT_FALSE(apart.touching);
  EXPECT_EQ(apart.fx, 0.0);
  EXPECT_EQ(si.xi, 0.0);
}

struct Collision {
  double restitution, duration, maxEnergyError;
};

// Head-on collision of two free discs of radii r1, r2 approaching at 1 m/s.
Collision collide(const SceneDef& scene, double r1, double r2) {
  Packing p;
  p.lx = 0.1;
  const double gap = 1e-6;
  p.grains.push_back(test::grain(0.05 - r1 - 0.5 * gap, 0.01, 0.5, 0.0, r1));
  p.grains.push_back(test::grain(0.05 + r2 + 0.5 * gap, 0.01, -0.5, 0.0, r2));
  World w(scene, p);
  auto& s = w.state();
  const double e0 = w.totalMechanicalEnergy();
  double maxError = 0.0;
  std::uint64_t touching = 0;
  bool started = false;
  for (int k = 0; k < 400000; ++k) {
    w.step();
    maxError = std::max(maxError, std::abs(w.totalMechanicalEnergy() - e0) / e0);
    const bool force = s.pairs.size() > 0 && (s.pairs.fx[0] != 0.0 || s.pairs.fz[0] != 0.0);
    if (force) {
      started = true;
      ++touching;
    } else if (started) {
      break;
    }
  }
  const GrainSnapshot snap = w.snapshot();
  return {snap.vx[1] - snap.vx[0], static_cast<double>(touching) * w.timeStep(), maxError};
}

TEST(HertzCollision, UndampedHeadOnCollisionConservesEnergy) {
  const Collision c = collide(hertzScene(1.0, 2000.0), 0.5e-3, 0.5e-3);
  EXPECT_TRUE(relClose(c.restitution, 1.0, 1e-6)) << c.restitution;
  EXPECT_LT(c.maxEnergyError, 1e-5);
}

TEST(HertzCollision, RestitutionAndDurationMatchTheScaledCollision) {
  for (double e : {0.9, 0.5, 0.3}) {
    for (double r2 : {0.5e-3, 0.4e-3}) {
      const SceneDef scene = hertzScene(e, 2000.0);
      const ContactScales sc = deriveScales(scene);
      const HertzTsuji& law = std::get<HertzTsuji>(sc.law);
      const double r1 = 0.5e-3;
      const double m1 = scene.grains.density * std::numbers::pi * r1 * r1;
      const double m2 = scene.grains.density * std::numbers::pi * r2 * r2;
      const double reduced = m1 * m2 / (m1 + m2);
      // T = (m* / k_h)^(2/5) v0^(-1/5) at v0 = 1 m/s.
      const double tc = tsujiCollision(law.alpha).duration * std::pow(reduced / law.kh, 0.4);
      const Collision c = collide(scene, r1, r2);
      EXPECT_TRUE(relClose(c.restitution, e, 2e-3)) << e << " " << r2 << " " << c.restitution;
      EXPECT_NEAR(c.duration, tc, 1e-3 * tc + sc.timeStep) << e << " " << r2;
    }
  }
}

TEST(HertzLayer, SettlesHoldsTheNormalStressAndCarriesItsState) {
  SceneDef scene = test::smallLayerScene();
  scene.contact.law = "hertz";
  ASSERT_TRUE(validate(scene).empty());
  World w(scene, generateLoosePacking(scene));
  const CompactionResult c = compact(w);
  EXPECT_TRUE(c.settled);
  ASSERT_NO_THROW(w.state().pairs.states<HertzTsuji>());
  w.takeWallForceAverage();
  for (int k = 0; k < 4000; ++k) w.step();
  const WallForceAverage f = w.takeWallForceAverage();
  EXPECT_TRUE(relClose(f.normalForce / w.lx(), scene.shear.normal_stress, 0.02))
      << f.normalForce / w.lx();
  const LayerDiagnostics d = w.diagnostics();
  EXPECT_GT(d.porosity, 0.1);
  EXPECT_LT(d.porosity, 0.3);
  EXPECT_GT(d.coordinationNumber, 2.5);
  EXPECT_TRUE(std::isfinite(w.totalMechanicalEnergy()));
}

TEST(HertzScene, KeyAndParametersAreValidated) {
  EXPECT_EQ(test::refusal("contact.law=hertz"), "");
  EXPECT_NE(test::refusal("contact.law=magic").find("contact.law = 'magic': expected linear|hertz"),
            std::string::npos)
      << test::refusal("contact.law=magic");
  SceneDef s;
  s.contact.law = "hertz";
  s.contact.restitution = 0.05;
  s.contact.rolling_friction = 0.1;
  const std::vector<std::string> bad = validate(s);
  ASSERT_EQ(bad.size(), 2u) << ::testing::PrintToString(bad);
  EXPECT_NE(bad[0].find("contact.restitution = 0.05: must lie in [0.1, 1]"), std::string::npos)
      << bad[0];
  EXPECT_NE(bad[1].find("contact.rolling_friction = 0.1: must be 0"), std::string::npos) << bad[1];
  s.contact.law = "none";
  EXPECT_NE(validate(s)[0].find("contact.law = none: expected linear|hertz"), std::string::npos);
}

}  // namespace
}  // namespace liqcrit::sim
