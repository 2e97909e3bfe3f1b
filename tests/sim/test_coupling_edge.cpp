// The stability edge of the fluid coupling (docs/work-precision.md "Stability edge"): on the
// shipped drained layer at fluid.permeability = 1e-15 m^2 (one prepared packing, 10 steps per
// contact), the top wall oscillated with period 2 dt against the top row of cells and grew by a
// factor ~4 a step at fluid.compressibility = 2e-11 1/Pa (the run stopped at step 45); 2.5e-11
// stopped at step 38; 3e-11 ran but wrongly (kinetic energy 86.7 J/m at the first record against
// 0.23 with water). 1e-10 and water ran; so did 2.5e-11 on 4 mm cells, 3e-11 with a wall twice as
// heavy, the 1 mm grid with water and 3.4 steps per contact. The scene check must refuse the
// first group in one line and accept the second. The closed-form limit (stability.cpp) is
// compared with the slow reference: the wall and the top row stepped as the World steps them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/fluid_options.hpp"
#include "liqcrit/sim/fluid/stability.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim {
namespace {

// The drained scene with `sets`, at the 10 steps per contact of the coupling-edge study
// (docs/work-precision.md "Stability edge"; drained.ini's default is now 7: the pin goes first, so
// a step in `sets` overrides it), or with `shipped` at the scene's own step.
std::string refusalOfDrained(std::vector<std::string> sets, bool shipped = false) {
  const std::string text = test::readFile(test::sourcePath("datasets/scenes/drained.ini"));
  EXPECT_FALSE(text.empty());
  if (!shipped) sets.insert(sets.begin(), "contact.steps_per_contact=10");
  try {
    loadScene(text, sets, "drained.ini");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CouplingEdge, TheCompressibilitiesThatFailedAreRefusedInOneLine) {
  for (const char* beta : {"3e-11", "2.5e-11", "2e-11", "1.4e-11"}) {
    SCOPED_TRACE(beta);
    const std::string msg = refusalOfDrained(
        {"fluid.permeability=1e-15", std::string("fluid.compressibility=") + beta});
    EXPECT_NE(msg.find("top wall's fluid-coupling limit"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::string("fluid.compressibility = ") + beta), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(CouplingEdge, TheSettingsThatRanAreAccepted) {
  const std::vector<std::vector<std::string>> ran = {
      {"fluid.permeability=1e-15", "fluid.compressibility=4.5e-10"},
      {"fluid.permeability=1e-15", "fluid.compressibility=1e-10"},
      {"fluid.permeability=1e-15", "fluid.compressibility=2.5e-11", "fluid.grid_spacing=0.004"},
      {"fluid.permeability=1e-15", "fluid.compressibility=3e-11", "walls.top_mass_scale=2"},
      {"fluid.grid_spacing=0.001"},
      {"contact.steps_per_contact=3.4"},
      {},
  };
  for (const auto& sets : ran) {
    SCOPED_TRACE(sets.empty() ? std::string("at 10 steps per contact") : sets.back());
    EXPECT_EQ(refusalOfDrained(sets), "");
  }
  EXPECT_EQ(refusalOfDrained({}, true), "");  // the shipped scene, at its own step
}

// Slow reference: velocity Verlet of a wall of mass m (per metre of wall) whose force is the top
// row's pressure, updated by backward Euler from the wall's displacement each step, started
// with a velocity. Whether the wall's speed grows 1000-fold within `steps` steps.
bool wallGrows(const fluid::FluidOptions& o, double dz, double porosity, double m, double dt,
               int steps) {
  const double phiS = fluid::storagePorosity(o, 1.0 - porosity);
  const double k = o.permeability.imposed;
  const double relief = 1.0 + dt * k / (o.compressibility * phiS * o.viscosity * dz * dz);
  const double v0 = 1e-6;
  double v = v0, p = 0.0;
  for (int n = 0; n < steps; ++n) {
    v += 0.5 * dt * p / m;
    const double dx = v * dt;
    p = (p - dx / (o.compressibility * phiS * dz)) / relief;
    v += 0.5 * dt * p / m;
    if (!(std::abs(v) < 1e3 * v0)) return true;
  }
  return false;
}

// The reference's edge found by bisection in dt, against the closed form.
TEST(CouplingEdge, TheWallLimitIsTheEdgeOfTheSteppedWall) {
  // Bisection to 1e-7 of dt; the 1000-fold growth needs 2 sqrt(eps) steps > 7, eps ~ 1e-7 at
  // 20000 steps: the two agree to a few 1e-4.
  constexpr double kBisectionRel = 1e-3;
  struct Case {
    double beta, k, dz, m;
  };
  for (const Case c : {Case{3e-11, 1e-15, 0.002, 2.09}, Case{4.5e-10, 1e-14, 0.001, 1.67},
                       Case{1e-11, 1e-12, 0.002, 0.5}, Case{1e-12, 1e-10, 0.004, 10.0}}) {
    SCOPED_TRACE(c.beta);
    fluid::FluidOptions o;
    o.compressibility = c.beta;
    o.permeability.model = fluid::PermeabilityModel::kImposed;
    o.permeability.imposed = c.k;
    const double porosity = 0.18;
    const double closed = fluid::wallCouplingLimit(o, c.dz, porosity, c.m);
    double lo = 0.5 * closed, hi = 2.0 * closed;
    ASSERT_FALSE(wallGrows(o, c.dz, porosity, c.m, lo, 20000));
    ASSERT_TRUE(wallGrows(o, c.dz, porosity, c.m, hi, 20000));
    while (hi - lo > 1e-7 * closed) {
      const double mid = 0.5 * (lo + hi);
      (wallGrows(o, c.dz, porosity, c.m, mid, 20000) ? hi : lo) = mid;
    }
    EXPECT_TRUE(liqcrit::test::relClose(lo, closed, kBisectionRel)) << lo << " against " << closed;
  }
}

// The check applies the limit: just below it passes, just above it names the wall.
TEST(CouplingEdge, CheckStabilityRefusesAboveTheWallLimit) {
  fluid::FluidOptions o;
  o.compressibility = 3e-11;
  o.permeability.model = fluid::PermeabilityModel::kImposed;
  o.permeability.imposed = 1e-15;
  fluid::CouplingCheck c;
  c.minGrainMass = 1.33e-3;
  c.minGrainRadius = 4e-4;
  c.cellSize = 0.002;
  c.porosity = 0.18;
  c.wallMass = fluid::topWallMassBound(2650.0, 4e-4, 1.0);
  const double limit = fluid::wallCouplingLimit(o, c.cellSize, c.porosity, c.wallMass);
  c.dt = 0.99 * limit;
  EXPECT_NO_THROW(fluid::checkStability(o, c));
  c.dt = 1.01 * limit;
  EXPECT_THROW(fluid::checkStability(o, c), InputError);
  c.wallMass = 0.0;  // not checked: the grain-scale limit alone (above this dt here)
  EXPECT_NO_THROW(fluid::checkStability(o, c));
}

}  // namespace
}  // namespace liqcrit::sim
