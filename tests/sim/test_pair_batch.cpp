// The batched linear pair kernel (simulator/src/contact/linear_batch.hpp) against the law's own
// evaluate(), its reference: bit for bit on random pairs (apart, sticking and sliding), and
// over whole runs of the small layer (compaction and shear, one and two threads), where the
// pair loop runs the kernel or, with State::referencePairLoop, evaluate() pair by pair.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "../../simulator/src/contact/linear_batch.hpp"
#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/sim/contact/linear_spring_dashpot.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Every build of the kernel this CPU can run: the best, the baseline, AVX2, AVX-512.
class PairBatchKernel : public testing::TestWithParam<LinearKernel> {};

TEST_P(PairBatchKernel, LinearKernelGivesTheBitsOfEvaluate) {
  if (!linearKernelAvailable(GetParam())) GTEST_SKIP() << "this CPU lacks that build's ISA";
  SceneDef scene = test::smallLayerScene();
  const LinearSpringDashpot law = LinearSpringDashpot::fromScene(scene);
  const double dt = 1e-7;
  const std::size_t n = 1000;  // not a multiple of any vector width
  Rng rng(20261222, 1);
  std::vector<double> dx(n), dz(n), ri(n), rj(n), dvx(n), dvz(n), wi(n), wj(n), gn(n), mu(n), xi(n);
  for (std::size_t k = 0; k < n; ++k) {
    ri[k] = 4e-4 + 2e-4 * rng.uniform();
    rj[k] = 4e-4 + 2e-4 * rng.uniform();
    // Centres 0.95 to 1.05 of the radii's sum apart: about half the pairs touch.
    const double d = (ri[k] + rj[k]) * (0.95 + 0.1 * rng.uniform());
    const double angle = 2.0 * M_PI * rng.uniform();
    dx[k] = d * std::cos(angle);
    dz[k] = d * std::sin(angle);
    dvx[k] = rng.normal();
    dvz[k] = rng.normal();
    wi[k] = 1e3 * rng.normal();
    wj[k] = 1e3 * rng.normal();
    gn[k] = law.gammaN(1e-3 * (0.5 + rng.uniform()));
    // The pair's own Coulomb coefficient (walls.friction sets it on wall pairs): 0.5 to 1.5 of
    // the law's, so that a kernel reading the law's value instead fails.
    mu[k] = law.friction * (0.5 + rng.uniform());
    // Springs from none to beyond the Coulomb limit: both sticking and sliding pairs.
    xi[k] = k % 7 == 0 ? 0.0 : 1e-4 * rng.normal();
  }
  // Pair k joins grain 2k (at the origin, at rest) and grain 2k + 1, in pair-list form.
  std::vector<std::uint32_t> pi(n), pj(n);
  std::vector<double> shift(n, 0.0), x(2 * n, 0.0), z(2 * n, 0.0), vx(2 * n, 0.0), vz(2 * n, 0.0),
      spin(2 * n), radius(2 * n);
  std::vector<LinearSpringDashpot::PairConstants> pc(n);
  std::vector<LinearSpringDashpot::PairState> state(n);
  for (std::size_t k = 0; k < n; ++k) {
    pi[k] = static_cast<std::uint32_t>(2 * k);
    pj[k] = static_cast<std::uint32_t>(2 * k + 1);
    x[2 * k + 1] = dx[k];
    z[2 * k + 1] = dz[k];
    vx[2 * k] = dvx[k];
    vz[2 * k] = dvz[k];
    spin[2 * k] = wi[k];
    spin[2 * k + 1] = wj[k];
    radius[2 * k] = ri[k];
    radius[2 * k + 1] = rj[k];
    pc[k].gammaN = gn[k];
    pc[k].friction = mu[k];
    state[k].xi = xi[k];
  }
  std::vector<double> fx(n), fz(n), ti(n), tj(n);
  evaluateLinearPairs(law, dt,
                      LinearPairArrays{pi.data(), pj.data(), shift.data(), x.data(), z.data(),
                                       vx.data(), vz.data(), spin.data(), radius.data(), pc.data(),
                                       state.data(), fx.data(), fz.data(), ti.data(), tj.data()},
                      0, n, GetParam());
  std::size_t apart = 0, sliding = 0, sticking = 0;
  for (std::size_t k = 0; k < n; ++k) {
    LinearSpringDashpot::PairState st{xi[k]};
    const LinearSpringDashpot::PairConstants constants{gn[k], mu[k]};
    const PairGeometry g{dx[k], dz[k], ri[k], rj[k], dvx[k], dvz[k], wi[k], wj[k], dt};
    const ContactForce f = law.evaluate(ContactPair<LinearSpringDashpot>{g, constants, st});
    ContactFrame frame;
    if (!contactFrame(g, frame)) {
      ++apart;
    } else {  // the spring's trial force against the Coulomb limit
      const double vt = frame.vt,
                   trial = -law.kt * (xi[k] + vt * dt) - law.gammaTRatio * gn[k] * vt;
      ++(std::abs(trial) > mu[k] * f.fn ? sliding : sticking);
    }
    EXPECT_TRUE(sameBits(f.fx, fx[k])) << k << ": " << f.fx << " " << fx[k];
    EXPECT_TRUE(sameBits(f.fz, fz[k])) << k;
    EXPECT_TRUE(sameBits(f.ti, ti[k])) << k;
    EXPECT_TRUE(sameBits(f.tj, tj[k])) << k;
    EXPECT_TRUE(sameBits(st.xi, state[k].xi)) << k;
  }
  // The sample reaches every branch of evaluate().
  EXPECT_GT(apart, n / 10);
  EXPECT_GT(sliding, n / 10);
  EXPECT_GT(sticking, n / 10);
}

INSTANTIATE_TEST_SUITE_P(Builds, PairBatchKernel,
                         testing::Values(LinearKernel::kBest, LinearKernel::kBaseline,
                                         LinearKernel::kAvx2, LinearKernel::kAvx512));

struct RunResult {
  std::uint64_t hash = 0;
  std::vector<double> fx, fz;
};

// The small layer compacted for at most 2 ms, then sheared 0.5 ms; the pair loop batched or the
// reference.
RunResult runLayer(bool reference, int threads) {
  SceneDef scene = test::smallLayerScene();
  scene.shear.compaction_max_time = 2e-3;
  scene.shear.duration = 5e-4;
  WorldOptions o;
  o.threads = threads;
  o.parallelMinItems = 0;  // the threaded loops even on this small layer
  World w(scene, generateLoosePacking(scene), o);
  w.state().referencePairLoop = reference;
  compact(w);
  ShearObserver none;
  shear(w, none);
  return {w.stateHash(), w.state().pairs.fx, w.state().pairs.fz};
}

TEST(PairBatch, WholeRunsMatchTheReferenceLoopBitForBit) {
  const RunResult ref = runLayer(true, 1);
  for (int threads : {1, 2}) {
    const RunResult batched = runLayer(false, threads);
    EXPECT_EQ(batched.hash, ref.hash) << threads << " thread(s)";
    ASSERT_EQ(batched.fx.size(), ref.fx.size());
    for (std::size_t k = 0; k < ref.fx.size(); ++k) {
      EXPECT_TRUE(sameBits(batched.fx[k], ref.fx[k])) << k;
      EXPECT_TRUE(sameBits(batched.fz[k], ref.fz[k])) << k;
    }
  }
}

}  // namespace
}  // namespace liqcrit::sim
