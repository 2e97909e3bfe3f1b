// The weakest surface of the contact network (simulator/src/output/contact_surface.hpp): the
// exact dynamic programme against the enumeration of every surface (each through
// contactTraction) on random small layers, with pairs spanning one and two column spacings and
// slopes K = 0, 1, 2; a hand case; and on a settled dry layer, the weakest surface carries about
// the wall load (no pressure) and is no stronger than any plane.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../simulator/src/output/contact_surface.hpp"
#include "../../simulator/src/output/surface_traction.hpp"
#include "../../simulator/src/world_state.hpp"
#include "contacts_support.hpp"
#include "dem_support.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/sim/protocol.hpp"

namespace liqcrit::sim {
namespace {

// Relative to the sum of |F_z| / L: the two paths add the same terms in another order.
constexpr double kSumOrder = 1e-12;
// Relative: in a settled dry layer the contacts carry the wall load across every surface; what
// is left is the upper block's acceleration, averaged over the steps (as test_surface_traction).
constexpr double kSettledBalance = 0.02;

using test::Contacts;

// Grains scattered over [0, L) x [0, H), each touching up to three neighbours closer than
// `reach` (in x, across x = 0 too), with random forces of both signs.
Contacts randomLayer(Rng& rng, std::size_t columns, double dx, double height, double reach,
                     std::size_t grains) {
  Contacts c;
  const double lx = dx * static_cast<double>(columns);
  for (std::size_t g = 0; g < grains; ++g) {
    c.x.push_back(rng.uniform() * lx);
    c.z.push_back(rng.uniform() * height);
  }
  for (std::size_t a = 0; a < grains; ++a) {
    int found = 0;
    for (std::size_t b = a + 1; b < grains && found < 3; ++b) {
      double d = std::abs(c.x[a] - c.x[b]);
      d = std::min(d, lx - d);
      if (d > reach || std::abs(c.z[a] - c.z[b]) > 0.4 * height) continue;
      c.i.push_back(static_cast<std::uint32_t>(a));
      c.j.push_back(static_cast<std::uint32_t>(b));
      c.shift.push_back(0.0);
      c.fx.push_back(rng.uniform() - 0.5);
      c.fz.push_back(rng.uniform() - 0.3);
      ++found;
    }
  }
  return c;
}

double forceScale(const Contacts& c, double lx) {
  double s = 0.0;
  for (double f : c.fz) s += std::abs(f);
  return s / lx;
}

TEST(ContactSurface, ExactSearchEqualsEnumerationOnRandomLayers) {
  Rng rng(20261218);
  int cases = 0;
  for (int k = 0; k <= 2; ++k) {
    for (double reach : {0.9, 1.9}) {  // pairs spanning one, then two column spacings
      for (int trial = 0; trial < 6; ++trial) {
        const std::size_t columns = 6 + static_cast<std::size_t>(trial % 2);
        const std::size_t levels = (k == 2 && reach > 1.0) ? 4 : 5;
        ContactSurfaceFamily f;
        f.dx = 1.0;
        f.columns = columns;
        f.slope = k;
        for (std::size_t r = 0; r < levels; ++r) f.levels.push_back(0.5 + static_cast<double>(r));
        const Contacts c = randomLayer(rng, columns, 1.0, static_cast<double>(levels), reach, 60);
        const WeakestContactSurface fast = weakestContactSurface(f, c.view());
        const WeakestContactSurface slow = weakestContactSurfaceByEnumeration(f, c.view());
        const double tol = kSumOrder * forceScale(c, static_cast<double>(columns));
        ASSERT_EQ(fast.rows.size(), columns);
        EXPECT_NEAR(fast.normal, slow.normal, tol) << "K " << k << " reach " << reach;
        EXPECT_GE(fast.window, reach > 1.0 ? 3 : 2);
        // The reported value is the traction across the reported rows, and they are admissible.
        SurfaceLine line{1.0, std::vector<double>(columns), true};
        for (std::size_t col = 0; col < columns; ++col) {
          line.h[col] = f.levels[fast.rows[col]];
          EXPECT_LE(std::abs(fast.rows[col] - fast.rows[(col + 1) % columns]), k);
        }
        EXPECT_DOUBLE_EQ(contactTraction(line, c.view()).normal, fast.normal);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 36);
}

TEST(ContactSurface, HandCaseFindsTheGapInTheForceChain) {
  // Four columns (L = 4), levels z = 0.5, 1.5, 2.5. Each column holds a chain of three grains
  // at its centre (z = 0.2, 1.2, 2.8): a lower pair across row 0 and an upper pair across rows 1
  // and 2, each carrying 1 N, except column 2, whose lower pair carries nothing. Every column
  // then costs 1 N wherever the surface crosses it, except column 2 at row 0, which costs 0:
  // the weakest surfaces pass row 0 at column 2 and carry 3 N over 4 m.
  Contacts c;
  for (int col = 0; col < 4; ++col) {
    const double x = col + 0.5;
    const auto g = static_cast<std::uint32_t>(c.x.size());
    c.x.insert(c.x.end(), {x, x, x});
    c.z.insert(c.z.end(), {0.2, 1.2, 2.8});
    c.i.insert(c.i.end(), {g + 1, g + 2});
    c.j.insert(c.j.end(), {g, g + 1});
    c.shift.insert(c.shift.end(), {0.0, 0.0});
    c.fx.insert(c.fx.end(), {0.0, 0.0});
    c.fz.insert(c.fz.end(), {col == 2 ? 0.0 : 1.0, 1.0});  // on the upper grain of each pair
  }
  ContactSurfaceFamily f{1.0, 4, {0.5, 1.5, 2.5}, 1};
  const WeakestContactSurface w = weakestContactSurface(f, c.view());
  EXPECT_NEAR(w.normal, 3.0 / 4.0, 1e-15);
  ASSERT_EQ(w.rows.size(), 4u);
  EXPECT_EQ(w.rows[2], 0);
  EXPECT_EQ(w.pairs, 3u);
  // The flat family (K = 0) has its minimum on the plane through row 0.
  f.slope = 0;
  EXPECT_NEAR(weakestContactSurface(f, c.view()).normal, 3.0 / 4.0, 1e-15);
}

TEST(ContactSurface, RefusesAnEmptyFamily) {
  Contacts c;
  EXPECT_THROW(weakestContactSurface({1.0, 0, {0.5}, 1}, c.view()), std::invalid_argument);
  EXPECT_THROW(weakestContactSurface({1.0, 4, {}, 1}, c.view()), std::invalid_argument);
  EXPECT_THROW(weakestContactSurface({0.0, 4, {0.5}, 1}, c.view()), std::invalid_argument);
  EXPECT_THROW(weakestContactSurface({1.0, 4, {0.5}, -1}, c.view()), std::invalid_argument);
}

TEST(ContactSurface, SettledDryLayerCarriesTheWallLoadOnItsWeakestSurface) {
  SceneDef scene = test::smallLayerScene();
  scene.grains.columns = 20;
  scene.grains.rows = 8;
  scene.shear.compaction_max_time = 0.05;
  World w(scene, generateLoosePacking(scene));
  compact(w);
  w.takeWallForceAverage();
  const auto& s = w.state();
  ContactSurfaceFamily f;
  f.columns = 8;
  f.dx = s.lx / static_cast<double>(f.columns);
  f.slope = 1;
  const double h = s.top.z - s.bottomZ;
  for (int r = 0; r < 6; ++r) f.levels.push_back(s.bottomZ + (0.2 + 0.12 * r) * h);
  double weakest = 0.0, bestPlane = 0.0;
  const int steps = 400;
  for (int k = 0; k < steps; ++k) {
    w.step();
    const ContactForcesView c = w.contactForces();
    const WeakestContactSurface ws = weakestContactSurface(f, c);
    weakest += ws.normal;
    double plane = INFINITY;
    for (double z : f.levels) {
      plane = std::min(plane,
                       contactTraction({f.dx, std::vector<double>(f.columns, z), true}, c).normal);
    }
    EXPECT_LE(ws.normal, plane * (1.0 + kSumOrder));
    bestPlane += plane;
  }
  const double wall = w.takeWallForceAverage().normalForce / w.lx();
  ASSERT_GT(wall, 0.5 * scene.shear.normal_stress);
  EXPECT_NEAR(weakest / steps / wall, 1.0, kSettledBalance);
  EXPECT_LE(weakest, bestPlane);
}

}  // namespace
}  // namespace liqcrit::sim
