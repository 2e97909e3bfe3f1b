// Validation (opt-in, label `validation`, ~2-4 minutes): the paper's dry layer
// (datasets/scenes/dry.ini) in steady quasi-static shear against mu(I) for 2D frictional discs.
// da Cruz et al. 2005 (Phys Rev E 72, 021309) find mu -> mu_min ~ 0.26-0.30 at small inertial
// number I = gamma_dot d sqrt(rho / P) for mu_p = 0.4-0.5 (docs/physics.md section 4.5).
// Prints the figure obtained; docs/simulator.md quotes it.
//   ctest --test-dir build/release -L validation -R DryFriction --output-on-failure -V
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../dem_support.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

// The published band, and how far outside it we still accept: the quoted values are read off
// figures for slightly different systems (polydispersity, walls, kappa = 1e4 vs 100 here).
constexpr double kBandLow = 0.26, kBandHigh = 0.30, kBandSlack = 0.03;

class Averager : public ShearObserver {
 public:
  explicit Averager(double from) : from_(from) {}
  void series(const World&, const SeriesRecord& r) override {
    if (r.time < from_) return;
    mu += r.mu_a;
    height += r.wall_height;
    normal += r.normal_stress;
    porosity += r.porosity;
    ++n;
  }
  double mu = 0, height = 0, normal = 0, porosity = 0;
  int n = 0;

 private:
  double from_;
};

TEST(DryFriction, SteadyQuasiStaticFrictionMatchesMuOfI) {
  const SceneDef scene =
      loadScene(test::readFile(test::sourcePath("datasets/scenes/dry.ini")), {}, "dry.ini");
  World w(scene, generateLoosePacking(scene));
  const CompactionResult c = compact(w);
  ASSERT_TRUE(c.settled);
  Averager avg(0.5 * scene.shear.duration);  // steady state: the second half of the shear
  shear(w, avg);
  ASSERT_GT(avg.n, 100);
  const double mu = avg.mu / avg.n, h = avg.height / avg.n, sn = avg.normal / avg.n;
  const double rate = scene.shear.velocity / h;
  const double inertial = rate * scene.grains.diameter_mean *
                          std::sqrt(scene.grains.density / scene.shear.normal_stress);
  std::printf(
      "dry layer: steady mu_a = %.4f (band %.2f-%.2f), I = %.2e, porosity %.4f, "
      "measured normal stress %.4g Pa, height %.4g m, shear strain %.1f\n",
      mu, kBandLow, kBandHigh, inertial, avg.porosity / avg.n, sn, h,
      scene.shear.velocity * scene.shear.duration / h);
  EXPECT_LT(inertial, 3e-3);  // quasi-static regime
  EXPECT_NEAR(sn, scene.shear.normal_stress, 0.01 * scene.shear.normal_stress);
  EXPECT_GT(mu, kBandLow - kBandSlack);
  EXPECT_LT(mu, kBandHigh + kBandSlack);
}

}  // namespace
}  // namespace liqcrit::sim
