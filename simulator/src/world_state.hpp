// Internal state of a World and the stage functions that World::step calls in order.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "contact/pair_law_data.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {

// Hot grain state: read and written by every stage every step. Free grains first, then the
// bottom wall's grains, then the top wall's.
struct GrainArrays {
  std::vector<double> x, z, vx, vz, spin, fx, fz, torque;
  std::vector<double> angle;  // integrated rotation, read only for snapshots
  // Properties: read every step, written only when grains are reordered.
  std::vector<double> radius, mass, invMass, invInertia;
  // Bookkeeping: permanent id; reference positions at the last neighbour rebuild.
  std::vector<std::uint32_t> id;
  std::vector<double> x0, z0;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Reorders the first `count` grains: new grain k is old grain order[k]. x0, z0 are not
  // reordered: the neighbour rebuild that reorders sets them afterwards.
  void permuteFront(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                    std::vector<std::uint32_t>& scratchId);

 private:
  // The per-grain state and properties that move with a grain (everything but id, x0, z0).
  std::array<std::vector<double>*, 13> movingFields() {
    return {&x,      &z,     &vx,     &vz,   &spin,    &fx,        &fz,
            &torque, &angle, &radius, &mass, &invMass, &invInertia};
  }
};

// Verlet pair list (i < j; i is always a free grain) and the per-pair contact state.
struct PairList {
  std::vector<std::uint32_t> i, j;
  std::vector<double> shiftX;  // periodic image of j relative to i (0 or +-lx)
  // The running law's per-pair constants and state (the contact history), opaque to the list
  // (pair_law_data.hpp). Only the current list has one.
  std::unique_ptr<PairLawData> law;
  // The states as the law `Law` keeps them (tests; throws std::logic_error for another law).
  template <class Law>
  std::vector<typename Law::PairState>& states() {
    auto* data = dynamic_cast<PairLawDataFor<Law>*>(law.get());
    if (!data) throw std::logic_error("the pair list holds another contact law's state");
    return data->state;
  }
  std::vector<double> fx, fz, ti, tj;  // this step's force on i and torques on i, j
  // Gather index: pairs with first grain g are firstBegin[g] .. firstBegin[g+1]; pairs whose
  // second grain is g are secondPair[secondBegin[g] .. secondBegin[g+1]].
  std::vector<std::uint32_t> firstBegin, secondBegin, secondPair;
  std::size_t size() const { return i.size(); }
};

// A thread's part of a neighbour rebuild's pair list (rebuildNeighbours).
struct PairChunk {
  std::vector<std::uint32_t> i, j;
  std::vector<double> shiftX;
};

struct TopWall {
  double z = 0.0, vz = 0.0;                 // centre line and vertical velocity
  double vx = 0.0;                          // imposed horizontal velocity
  double mass = 0.0;                        // kg/m (0: no top wall)
  double contactFx = 0.0, contactFz = 0.0;  // this step's resultant from the grains (N/m)
  double fluidFz = 0.0;                     // this step's fluid force (N/m)
  double sumShear = 0.0, sumNormal = 0.0;   // for WallForceAverage
  std::uint64_t sumSteps = 0;
};

struct World::State {
  SceneDef scene;
  ContactScales scales;
  WorldOptions options;
  Phase phase = Phase::kCompaction;
  double lx = 0.0, bottomZ = 0.0;
  double time = 0.0;
  std::uint64_t steps = 0;
  std::size_t nFree = 0, nBottom = 0, nTop = 0;
  GrainArrays g;
  PairList pairs;
  TopWall top;
  double skin = 0.0;                  // m
  double maxRadius = 0.0;             // m
  double freeMaxDisplacement2 = 0.0;  // max over free grains of |x - x0|^2, from the drift
  std::vector<double> blockMax;       // per-thread part of it
  // Thread t's block of free grains is [freeBlocks[t], freeBlocks[t + 1]), balanced by work at
  // each neighbour rebuild (balanceBlocks); empty or for another thread count: even blocks.
  std::vector<std::size_t> freeBlocks;
  std::unique_ptr<FluidCoupling> fluid;
  StepProfile profile;
  // The pair loop through the law's per-pair evaluate() even where a batched kernel exists (the
  // reference the tests compare the kernels with; compute_contacts.cpp).
  bool referencePairLoop = false;
  // On several threads, where nothing but the contacts forces the free grains (no fluid, no
  // gravity), each thread gives its own grains their second half kick right after summing their
  // forces, in the contact loop's parallel region: one parallel region less per step
  // (World::step sets kickInContacts; the contact loop sets freeKicked when it did the kick, and
  // integrateVelocities then kicks only the top wall).
  bool kickInContacts = false;
  bool freeKicked = false;
  // Scratch reused across rebuilds (no allocation per step).
  std::vector<std::uint32_t> cellStart, cellGrains, cellOf, order, scratchId;
  std::vector<double> scratch;
  std::vector<std::uint32_t> cursor;
  std::vector<std::uint32_t> carriedFrom;  // per new pair, its index in the previous list
  std::vector<double> pairReducedMass;     // per new pair, m* (kg/m)
  PairList oldPairs;  // the previous list during a rebuild, to carry the contact history
  std::vector<PairChunk> pairChunks;  // per thread, during a rebuild
};

// x wrapped into [0, lx) (floor rounding can leave x == lx).
inline double wrapX(double x, double lx) {
  x -= lx * std::floor(x / lx);
  return x >= lx ? x - lx : x;
}

// Threads for a loop over `items` (1 below WorldOptions::parallelMinItems).
inline int threadsFor(const World::State& s, std::size_t items) {
  return items >= s.options.parallelMinItems ? s.options.threads : 1;
}
// Threads of a step: decided by the pair count, the same for every stage of the step so that
// each thread keeps working on its own block of grains.
inline int stepThreads(const World::State& s) {
  return threadsFor(s, s.pairs.size());
}
// Start of thread t's block when n items are split into nt contiguous blocks.
inline std::size_t blockBegin(std::size_t n, int nt, int t) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
}

// Start of thread t's block of free grains when the step runs on nt threads: the balanced
// blocks of the last rebuild, or even ones. Results do not depend on the blocks (each pair and
// each grain is computed alike wherever it runs; each grain sums its pairs in list order).
inline std::size_t freeBlockBegin(const World::State& s, int nt, int t) {
  if (s.freeBlocks.size() == static_cast<std::size_t>(nt) + 1)
    return s.freeBlocks[static_cast<std::size_t>(t)];
  return blockBegin(s.nFree, nt, t);
}
// Splits the free grains into stepThreads(s) contiguous blocks of about equal work (pairs as
// first grain, pairs as second grain and the grain's own integration; neighbour rebuild).
void balanceBlocks(World::State& s);

// Stages (one file each under src/stages/ or src/contact/).
void integratePositions(World::State& s);  // first half kick + drift; returns nothing
bool needsNeighbourRebuild(const World::State& s);
void rebuildNeighbours(World::State& s);  // wrap, sort, bin, build pairs, carry history
void computeContacts(World::State& s);
void gatherForces(World::State& s);
void applyGravity(World::State& s);
void integrateVelocities(World::State& s);  // second half kick + servo
// The second half kick of free grains [k0, k1) (integrateVelocities' per-grain update).
void kickFreeGrains(World::State& s, std::size_t k0, std::size_t k1);

// The slow obvious reference for the pair list: all pairs by brute force with the minimum
// image in x, the same inclusion rule as rebuildNeighbours. Returns (id_i, id_j, shift) as
// sorted keys for comparison in tests.
struct PairKey {
  std::uint32_t a, b;  // ids, a < b
  double shift;        // image shift of b relative to a
  bool operator<(const PairKey& o) const { return a != o.a ? a < o.a : b < o.b; }
};
std::vector<PairKey> bruteForcePairs(const World::State& s);
std::vector<PairKey> listedPairs(const World::State& s);

}  // namespace liqcrit::sim
