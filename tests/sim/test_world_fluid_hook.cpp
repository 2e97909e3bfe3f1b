// The World's fluid stage hook: forces a FluidCoupling adds reach the grains, and the top-wall
// servo feels its vertical force on the wall (so the grains carry sigma_n lx minus it).
#include <gtest/gtest.h>

#include "dem_support.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

class PushUp : public FluidCoupling {
 public:
  PushUp(double wallForce, int* calls) : wallForce_(wallForce), calls_(calls) {}
  void addForces(FluidStepContext& c) override {
    ++*calls_;
    EXPECT_GT(c.topZ, c.bottomZ);
    EXPECT_GT(c.grains.freeCount, 0u);
    c.topWallForceZ = wallForce_;
  }
  std::string describe() const override { return "push up"; }
  void save(CheckpointWriter&) const override {}  // stateless
  void load(CheckpointReader&) override {}

 private:
  double wallForce_;
  int* calls_;
};

TEST(FluidHook, TopWallServoFeelsTheFluidForce) {
  const SceneDef scene = test::smallLayerScene();
  World w(scene, generateLoosePacking(scene));
  compact(w);
  const double load = scene.shear.normal_stress * w.lx();
  int calls = 0;
  w.setFluidCoupling(std::make_unique<PushUp>(0.3 * load, &calls));
  for (int k = 0; k < 3000; ++k) w.step();  // settle to the new balance
  w.takeWallForceAverage();
  for (int k = 0; k < 3000; ++k) w.step();
  const WallForceAverage f = w.takeWallForceAverage();
  EXPECT_EQ(calls, 6000);
  EXPECT_NEAR(f.normalForce, 0.7 * load, 0.03 * load);
}

class Drag : public FluidCoupling {
 public:
  void addForces(FluidStepContext& c) override {
    for (std::size_t k = 0; k < c.grains.freeCount; ++k) c.grains.fx[k] += 1e-3;
  }
  std::string describe() const override { return "drag"; }
  void save(CheckpointWriter&) const override {}  // stateless
  void load(CheckpointReader&) override {}
};

TEST(FluidHook, GrainForcesAreIntegrated) {
  const SceneDef scene = test::unitScene();
  Packing p;
  p.lx = 0.01;
  p.grains.push_back(test::grain(0.005, 0.005, 0.0, 0.0, 0.5e-3));
  World w(scene, p);
  w.setFluidCoupling(std::make_unique<Drag>());
  for (int k = 0; k < 100; ++k) w.step();
  const double m = scene.grains.density * M_PI * 0.25e-6;
  // Attached after construction, the force misses the first half kick: v = F/m (t - dt/2).
  EXPECT_NEAR(w.snapshot().vx[0], 1e-3 / m * (w.time() - 0.5 * w.timeStep()), 1e-12);
}

}  // namespace
}  // namespace liqcrit::sim
