// The pair loop: a template over the pair law (contact_law.hpp describes the shape a law has;
// the scene's law is the first of ContactLaws, contact_laws.hpp, that accepts it), instantiated
// here for every registered law through PairLawDataFor (pair_law_data.hpp); for every pair of
// the Verlet list, the law's evaluate(), then the per-grain gather. Each
// pair writes only its own slots and each grain sums its pairs in list order, so the result is
// bit-identical for any number of threads. (A branch-free variant of the law measured slower: a
// pair's touch and slide outcomes change slowly, so the branches predict well.)
#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>
#include <variant>

#include <omp.h>

#include "../world_state.hpp"
#include "linear_batch.hpp"
#include "pair_law_data.hpp"

namespace liqcrit::sim {

namespace {

// The force and torque on grain g from its pairs, in list order: first the pairs where g is the
// second grain (reaction), then, for a free grain, those where it is the first. This fixed order
// is what makes every thread count (and the single-thread scatter) give identical bits.
struct GrainForceSum {
  double fx = 0.0, fz = 0.0, torque = 0.0;
};

inline GrainForceSum sumPairForces(const PairList& p, std::size_t g, std::size_t nFree) {
  GrainForceSum f;
  for (std::uint32_t q = p.secondBegin[g]; q < p.secondBegin[g + 1]; ++q) {
    const std::uint32_t k = p.secondPair[q];
    f.fx -= p.fx[k];
    f.fz -= p.fz[k];
    f.torque += p.tj[k];
  }
  if (g < nFree) {
    for (std::uint32_t k = p.firstBegin[g]; k < p.firstBegin[g + 1]; ++k) {
      f.fx += p.fx[k];
      f.fz += p.fz[k];
      f.torque += p.ti[k];
    }
  }
  return f;
}

// Pairs per batch of the one-thread loop: the batch's forces are still in L1 when they are
// scattered onto the grains.
constexpr std::size_t kBatch = 128;

}  // namespace

template <class Law>
void computeContactsWith(World::State& s, const Law lawValue, const typename Law::PairConstants* pc,
                         typename Law::PairState* st) {
  // A local copy: the compiler can keep its parameters in registers across the stores below
  // (through a reference it would reload them after every store through a double*).
  const Law law = lawValue;
  PairList& p = s.pairs;
  const long np = static_cast<long>(p.size());
  if (np == 0) {  // no pair: no contact force on any grain
    std::fill(s.g.fx.begin(), s.g.fx.end(), 0.0);
    std::fill(s.g.fz.begin(), s.g.fz.end(), 0.0);
    std::fill(s.g.torque.begin(), s.g.torque.end(), 0.0);
    return;
  }
  const double dt = s.scales.timeStep;
  const std::uint32_t* pi = p.i.data();
  const std::uint32_t* pj = p.j.data();
  const double* sx = p.shiftX.data();
  double* fx = p.fx.data();
  double* fz = p.fz.data();
  double* ti = p.ti.data();
  double* tj = p.tj.data();
  const double* x = s.g.x.data();
  const double* z = s.g.z.data();
  const double* vx = s.g.vx.data();
  const double* vz = s.g.vz.data();
  const double* w = s.g.spin.data();
  const double* r = s.g.radius.data();
  // Pair k: the contact law, its force and torques kept in the pair's slots (and returned).
  auto evaluatePair = [&](std::size_t k) {
    const std::uint32_t a = pi[k], b = pj[k];
    const PairGeometry geometry{x[b] + sx[k] - x[a], z[b] - z[a], r[a], r[b], vx[a] - vx[b],
                                vz[a] - vz[b],       w[a],        w[b], dt};
    const ContactForce f = law.evaluate(ContactPair<Law>{geometry, pc[k], st[k]});
    fx[k] = f.fx;
    fz[k] = f.fz;
    ti[k] = f.ti;
    tj[k] = f.tj;
    return f;
  };
  // Pairs [k0, k1): their forces and torques into the pair slots. The linear law has a batched
  // kernel, the same bits as evaluate() (State::referencePairLoop: evaluate(), for the tests).
  auto evaluateRange = [&](std::size_t k0, std::size_t k1) {
    if constexpr (std::is_same_v<Law, LinearSpringDashpot>) {
      if (!s.referencePairLoop) {
        const LinearPairArrays arrays{pi, pj, sx, x, z, vx, vz, w, r, pc, st, fx, fz, ti, tj};
        evaluateLinearPairs(law, dt, arrays, k0, k1);
        return;
      }
    }
    for (std::size_t k = k0; k < k1; ++k) evaluatePair(k);
  };
  const int nt = threadsFor(s, p.size());
  if (nt == 1) {
    // One thread: scatter each pair force straight onto its two grains. For every grain this
    // adds the same terms in the same order as gatherForces (pairs where the grain is second
    // all precede those where it is first), so the result is bit-identical to the threaded path.
    double* gfx = s.g.fx.data();
    double* gfz = s.g.fz.data();
    double* gtq = s.g.torque.data();
    std::fill(s.g.fx.begin(), s.g.fx.end(), 0.0);
    std::fill(s.g.fz.begin(), s.g.fz.end(), 0.0);
    std::fill(s.g.torque.begin(), s.g.torque.end(), 0.0);
    for (std::size_t b0 = 0; b0 < static_cast<std::size_t>(np); b0 += kBatch) {
      const std::size_t b1 = std::min(b0 + kBatch, static_cast<std::size_t>(np));
      evaluateRange(b0, b1);
      // In runs of one first grain a (the list is built grain by grain), a's sums stay in
      // registers: the same additions in the same order, without a store and reload per pair.
      for (std::size_t k = b0; k < b1;) {
        const std::uint32_t a = pi[k];
        double ax = gfx[a], az = gfz[a], at = gtq[a];
        for (; k < b1 && pi[k] == a; ++k) {
          const std::uint32_t b = pj[k];
          ax += fx[k];
          az += fz[k];
          at += ti[k];
          gfx[b] -= fx[k];
          gfz[b] -= fz[k];
          gtq[b] += tj[k];
        }
        gfx[a] = ax;
        gfz[a] = az;
        gtq[a] = at;
      }
    }
    return;
  }
  // Threads: thread t owns the block of free grains [freeBlockBegin(t), freeBlockBegin(t + 1))
  // (balanced by work at the rebuild; the same block it integrates, so a grain's data stays in one
  // core's cache), computes the pairs whose first grain is in it, then sums the forces of its
  // grains (and a share of the wall grains) in list order.
  const std::uint32_t* fb = p.firstBegin.data();
  double* gfx = s.g.fx.data();
  double* gfz = s.g.fz.data();
  double* gtq = s.g.torque.data();
  const std::size_t nFree = s.nFree, nAll = s.g.size();
  const bool kickHere = s.kickInContacts;
  s.freeKicked = kickHere;
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t g0 = freeBlockBegin(s, nt, t), g1 = freeBlockBegin(s, nt, t + 1);
    evaluateRange(fb[g0], fb[g1]);
#pragma omp barrier
    auto gather = [&](std::size_t g) {
      const GrainForceSum f = sumPairForces(p, g, nFree);
      gfx[g] = f.fx;
      gfz[g] = f.fz;
      gtq[g] = f.torque;
    };
    for (std::size_t g = g0; g < g1; ++g) gather(g);
    // This thread's grains have their forces: their second half kick (a vectorised pass over
    // the block measured faster than the kick inside the gather loop).
    if (kickHere) kickFreeGrains(s, g0, g1);
    const std::size_t nWall = nAll - nFree;
    for (std::size_t g = nFree + blockBegin(nWall, nt, t); g < nFree + blockBegin(nWall, nt, t + 1);
         ++g)
      gather(g);
  }
}

template <class Law>
void PairLawDataFor<Law>::computeContacts(World::State& s) {
  computeContactsWith(s, law_, constants.data(), state.data());
}

// One PairLawDataFor per registered law: this instantiates the pair loop for each.
std::unique_ptr<PairLawData> makePairLawData(const AnyContactLaw& law) {
  return std::visit(
      [](const auto& l) -> std::unique_ptr<PairLawData> {
        return std::make_unique<PairLawDataFor<std::decay_t<decltype(l)>>>(l);
      },
      law);
}

void computeContacts(World::State& s) {
  s.pairs.law->computeContacts(s);
}

// The per-grain sums were made by computeContacts (scattered on one thread, gathered in list
// order on several); what is left is the top wall's resultant.
void gatherForces(World::State& s) {
  const double* fx = s.g.fx.data();
  const double* fz = s.g.fz.data();
  // Top wall resultant, in grain order (fixed).
  double wx = 0.0, wz = 0.0;
  for (std::size_t k = s.nFree + s.nBottom; k < s.g.size(); ++k) {
    wx += fx[k];
    wz += fz[k];
  }
  s.top.contactFx = wx;
  s.top.contactFz = wz;
  s.top.fluidFz = 0.0;
}

}  // namespace liqcrit::sim
