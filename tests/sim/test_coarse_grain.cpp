// The scene key criterion.coarse_grain (accepted values, a bad one refused in one line naming
// the key, the scene text round trip), and coarse-graining `model` (liqcrit/coarse_grain.hpp)
// against the traction balance: in a settled
// layer under a fixed pressure map, applied through the simulator's own fluid force (tent
// deposit, central gradient with boundary-cell ghosts, the top wall's share; fluid_force.hpp),
// the upper block's vertical balance across the plane through every pressure row j,
//   t_n(j) + <S P>_j = sigma_n,
// closes with S = model and not with S = none. The map has a zig-zag from row to row, the mode
// central differences do not see, over a smooth rise (docs/physics.md section 3.7).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "../../simulator/src/output/surface_traction.hpp"
#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/sim/fluid/fluid_force.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

// Relative to sigma_n, over the interior rows: the balance with S = model must hold within the
// settled-layer tolerance of test_surface_traction (the upper block's remaining acceleration,
// and the tent deposit's share of the plane's own row, 1/2 only on average). Measured: 0.005.
constexpr double kSettledBalance = 0.02;
// On the two wall rows the derivation's share 1/2 of the boundary row's deposit from above its
// centre is not the packing's: the folded half cell next to the wall holds the wall grains'
// clipped discs, so less of the row's solid lies above its centre (about 0.39 here) and the
// balance closes to about 0.023 (docs/physics.md section 3.7; issue 21 item 4).
constexpr double kWallRowBalance = 0.04;
// And S = none must miss it by far more: the zig-zag amplitude is 0.2 sigma_n.
constexpr double kNoneMissesBy = 0.1;

constexpr double kCellSize = 0.002;  // m, the simulator's default fluid.grid_spacing

// P_k on the current grid (index space: the grid stretches with the top wall), Pa.
double frozenPressure(int k, int nz, double sigmaN) {
  return sigmaN * (0.3 + 0.2 * (k % 2 ? 1.0 : -1.0) + 0.15 * (k + 0.5) / nz);
}

// The simulator's fluid force (stage_update.cpp) from a fixed pressure map.
class FrozenPressure : public FluidCoupling {
 public:
  FrozenPressure(int nx, int nz, double sigmaN) : nx_(nx), nz_(nz), sigmaN_(sigmaN) {}
  void addForces(FluidStepContext& c) override {
    grid_ = fluid::FluidGrid{nx_, nz_, c.lx, c.bottomZ, c.topZ};
    p_.resize(grid_.cells());
    for (int k = 0; k < nz_; ++k)
      for (int i = 0; i < nx_; ++i) p_[grid_.index(k, i)] = frozenPressure(k, nz_, sigmaN_);
    const GrainView& g = c.grains;
    const fluid::GrainsView view{g.count, g.x, g.z, g.radius, g.vx, g.vz, true};
    fluid::depositSolid(grid_, view, fields_, &stencils_);
    fluid::computePressureGradient(grid_, p_, gx_, gz_);
    fx_.assign(g.count, 0.0);
    fz_.assign(g.count, 0.0);
    fluid::addFluidForces(grid_, gx_, gz_, fields_.solidFraction, view,
                          fluid::GrainForcesOut{fx_.data(), fz_.data()}, &stencils_);
    for (std::size_t k = 0; k < g.freeCount; ++k) {
      g.fx[k] += fx_[k];
      g.fz[k] += fz_[k];
    }
    // Wall grains are not integrated: the top wall's grains pass theirs to the wall.
    const double middle = 0.5 * (c.bottomZ + c.topZ);
    double onTop = 0.0;
    for (std::size_t k = g.freeCount; k < g.count; ++k)
      if (g.z[k] > middle) onTop += fz_[k];
    c.topWallForceZ += fluid::topWallFluidForce(grid_, p_) + onTop;
  }
  std::string describe() const override { return "frozen pressure map"; }
  void save(CheckpointWriter&) const override {}
  void load(CheckpointReader&) override {}
  const fluid::FluidGrid& grid() const { return grid_; }

 private:
  int nx_, nz_;
  double sigmaN_;
  fluid::FluidGrid grid_;
  std::vector<double> p_, gx_, gz_, fx_, fz_;
  fluid::SolidFields fields_;
  fluid::StencilArrays stencils_;
};

TEST(CoarseGrainScene, KeyTakesNoneModelOrALengthAndRefusesAnythingElse) {
  EXPECT_TRUE(loadScene("", {}, "t.ini").criterion.coarse_grain.isNone());  // default: none
  EXPECT_EQ(loadScene("", {"criterion.coarse_grain=model"}, "t.ini").criterion.coarse_grain.kind,
            CoarseGrain::Kind::kModel);
  const SceneDef s = loadScene("[criterion]\ncoarse_grain = 4 mm\n", {}, "t.ini");
  EXPECT_EQ(s.criterion.coarse_grain.kind, CoarseGrain::Kind::kLength);
  EXPECT_DOUBLE_EQ(s.criterion.coarse_grain.length, 0.004);
  EXPECT_EQ(loadScene(formatScene(s), {}, "t.ini").criterion.coarse_grain.length, 0.004);
  for (const char* bad : {"criterion.coarse_grain=smooth", "criterion.coarse_grain=-2 mm",
                          "criterion.coarse_grain=0", "criterion.coarse_grain=4 kg"}) {
    const std::string m = test::refusal(bad);
    EXPECT_NE(m.find("criterion.coarse_grain"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("none, model or a positive length"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(CoarseGrainTraction, ModelClosesTheBalanceAcrossEveryRowAndNoneDoesNot) {
  SceneDef scene = test::smallLayerScene();
  scene.grains.columns = 20;
  scene.grains.rows = 16;
  scene.shear.compaction_max_time = 0.05;
  World w(scene, generateLoosePacking(scene));
  const double sigmaN = scene.shear.normal_stress;
  // The grid of the packing as compacted (about 2 mm cells); the pressure acts from the start.
  compact(w);
  const auto& s0 = w.state();
  const int nx = std::max(1, static_cast<int>(std::lround(s0.lx / kCellSize)));
  const int nz = std::max(3, static_cast<int>(std::lround((s0.top.z - s0.bottomZ) / kCellSize)));
  auto owned = std::make_unique<FrozenPressure>(nx, nz, sigmaN);
  FrozenPressure* fluid = owned.get();
  w.setFluidCoupling(std::move(owned));
  for (int k = 0; k < 6000; ++k) w.step();  // settle under the fluid forces

  std::vector<double> tn(static_cast<std::size_t>(nz), 0.0);
  const int steps = 3000;
  for (int k = 0; k < steps; ++k) {
    w.step();
    const fluid::FluidGrid& g = fluid->grid();
    for (int j = 0; j < nz; ++j) {
      const SurfaceLine plane{
          g.dx(), std::vector<double>(static_cast<std::size_t>(nx), g.zCentre(j)), true};
      tn[static_cast<std::size_t>(j)] += contactTraction(plane, w.contactForces()).normal;
    }
  }
  // The map as a frame (any uniform grid of nz rows: model works in index space).
  const Grid grid = Grid::uniform2D(static_cast<std::size_t>(nz), static_cast<std::size_t>(nx),
                                    fluid->grid().dz(), fluid->grid().dx());
  std::vector<double> map(grid.cells());
  for (std::size_t k = 0; k < grid.nz(); ++k)
    for (std::size_t i = 0; i < grid.nx(); ++i)
      map[k * grid.nx() + i] = frozenPressure(static_cast<int>(k), nz, sigmaN);
  std::vector<double> model, tent;
  coarseGrain(CoarseGrain::model(), FieldView{&grid, map.data()}, model);
  // For the record: the tent of FWHM 2 dz (1-2-1 inside, truncated 2-1 on the wall rows).
  coarseGrain(CoarseGrain::tent(2.0 * grid.z.spacing()), FieldView{&grid, map.data()}, tent);
  double worstModel = 0.0, worstNone = 0.0, worstWall = 0.0;
  for (std::size_t j = 0; j < grid.nz(); ++j) {
    const double t = tn[j] / steps;
    const double withModel = (t + model[j * grid.nx()]) / sigmaN;
    const double withNone = (t + map[j * grid.nx()]) / sigmaN;
    std::printf("row %2zu: (t_n + <S P>) / sigma_n  model %.4f  tent 2 dz %.4f  none %.4f\n", j,
                withModel, (t + tent[j * grid.nx()]) / sigmaN, withNone);
    if (j == 0 || j + 1 == grid.nz()) {
      worstWall = std::max(worstWall, std::abs(withModel - 1.0));
      EXPECT_LT(std::abs(withModel - 1.0), std::abs(withNone - 1.0)) << "wall row " << j;
      continue;
    }
    worstModel = std::max(worstModel, std::abs(withModel - 1.0));
    worstNone = std::max(worstNone, std::abs(withNone - 1.0));
  }
  std::printf("largest |balance - 1|: interior rows model %.4f, none %.4f; wall rows model %.4f\n",
              worstModel, worstNone, worstWall);
  EXPECT_LT(worstModel, kSettledBalance);
  EXPECT_LT(worstWall, kWallRowBalance);
  EXPECT_GT(worstNone, kNoneMissesBy);
}

}  // namespace
}  // namespace liqcrit::sim
