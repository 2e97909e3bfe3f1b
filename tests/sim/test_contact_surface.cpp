// The weakest surface of the contact network (simulator/src/output/contact_surface.hpp): the
// exact search on the grains' edge costs and the pair-window programme against the enumeration of
// every surface (each through contactTraction) on random small layers, with pairs spanning one and
// two column spacings and slopes K = 0, 1, 2, and on degenerate layers (grains on the levels and
// the column centres, tied forces, one to three columns); the fast search against the pair
// windows on random layers of the drained scene's size (12 columns, 34 levels, 1500 grains); a
// hand case; and on a settled dry layer, the weakest surface carries about the wall load (no
// pressure), is no stronger than any plane, and equals the pair windows' on its contact network.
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
        const WeakestContactSurface pairs = weakestContactSurfaceByPairWindows(f, c.view());
        const WeakestContactSurface slow = weakestContactSurfaceByEnumeration(f, c.view());
        const double tol = kSumOrder * forceScale(c, static_cast<double>(columns));
        ASSERT_EQ(fast.rows.size(), columns);
        EXPECT_NEAR(fast.normal, slow.normal, tol) << "K " << k << " reach " << reach;
        EXPECT_NEAR(pairs.normal, slow.normal, tol) << "K " << k << " reach " << reach;
        EXPECT_EQ(fast.window, 2);
        EXPECT_GE(pairs.window, reach > 1.0 ? 3 : 2);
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

// The fast search's reported rows: admissible (steps <= K, across x = 0 too), and the reported
// value is the traction across them.
void expectAdmissible(const WeakestContactSurface& w, const ContactSurfaceFamily& f,
                      const Contacts& c) {
  ASSERT_EQ(w.rows.size(), f.columns);
  SurfaceLine line{f.dx, std::vector<double>(f.columns), true};
  for (std::size_t col = 0; col < f.columns; ++col) {
    ASSERT_GE(w.rows[col], 0);
    ASSERT_LT(w.rows[col], static_cast<int>(f.levels.size()));
    line.h[col] = f.levels[static_cast<std::size_t>(w.rows[col])];
    EXPECT_LE(std::abs(w.rows[col] - w.rows[(col + 1) % f.columns]), f.slope);
  }
  EXPECT_DOUBLE_EQ(contactTraction(line, c.view()).normal, w.normal);
}

TEST(ContactSurface, FastSearchEqualsPairWindowsOnSceneSizedLayers) {
  // The drained scene's grid (12 columns of 2 mm, 34 rows) in units of the column spacing, about
  // its 1500 grains, pairs spanning one and two column spacings, K = 1 and 2.
  Rng rng(20261222);
  int cases = 0;
  for (int k = 1; k <= 2; ++k) {
    for (double reach : {0.9, 1.9}) {
      for (int trial = 0; trial < 2; ++trial) {
        ContactSurfaceFamily f;
        f.dx = 1.0;
        f.columns = 12;
        f.slope = k;
        for (int r = 0; r < 34; ++r) f.levels.push_back(0.5 + r);
        const Contacts c = randomLayer(rng, f.columns, 1.0, 34.0, reach, 1500);
        const WeakestContactSurface fast = weakestContactSurface(f, c.view());
        const WeakestContactSurface ref = weakestContactSurfaceByPairWindows(f, c.view());
        const double tol = kSumOrder * forceScale(c, 12.0);
        EXPECT_NEAR(fast.normal, ref.normal, tol) << "K " << k << " reach " << reach;
        expectAdmissible(fast, f, c);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 8);
}

TEST(ContactSurface, FastSearchEqualsEnumerationOnDegenerateLayers) {
  // Grains exactly on the levels and on the column centres or halfway between them (where the
  // side test z > h is decided by equality), forces of a few integer values (many surfaces tie),
  // and the smallest cycles: one, two and three columns.
  Rng rng(7);
  int cases = 0;
  for (std::size_t columns = 1; columns <= 3; ++columns) {
    for (int k = 0; k <= 2; ++k) {
      Contacts c;
      const double lx = static_cast<double>(columns);
      for (int g = 0; g < 40; ++g) {
        c.x.push_back(0.5 * static_cast<double>(rng.below(2 * columns)));
        c.z.push_back(0.25 * static_cast<double>(rng.below(17)));
      }
      for (std::uint32_t a = 0; a + 1 < 40; ++a) {
        c.i.push_back(a);
        c.j.push_back(a + 1 + static_cast<std::uint32_t>(rng.below(39 - a)));
        c.shift.push_back(0.0);
        c.fx.push_back(0.0);
        c.fz.push_back(static_cast<double>(rng.below(4)) - 1.0);
      }
      ContactSurfaceFamily f;
      f.dx = 1.0;
      f.columns = columns;
      f.slope = k;
      for (int r = 0; r < 8; ++r) f.levels.push_back(0.5 * r);
      const WeakestContactSurface fast = weakestContactSurface(f, c.view());
      const WeakestContactSurface slow = weakestContactSurfaceByEnumeration(f, c.view());
      EXPECT_NEAR(fast.normal, slow.normal, kSumOrder * forceScale(c, lx))
          << columns << " columns, K " << k;
      expectAdmissible(fast, f, c);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 9);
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
  EXPECT_THROW(weakestContactSurface({1.0, 4, {0.5, 0.5}, 1}, c.view()), std::invalid_argument);
  EXPECT_THROW(weakestContactSurface({1.0, 4, {1.5, 0.5}, 1}, c.view()), std::invalid_argument);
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
    if (k % 40 == 0) {  // a real contact network, wall grains included: against the pair windows
      double scale = 0.0;
      for (std::size_t p = 0; p < c.pairs; ++p) scale += std::abs(c.fz[p]);
      EXPECT_NEAR(ws.normal, weakestContactSurfaceByPairWindows(f, c).normal,
                  kSumOrder * scale / s.lx)
          << "step " << k;
    }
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
