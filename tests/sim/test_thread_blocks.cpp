// The threads' blocks of free grains (world_state.hpp, freeBlockBegin and balanceBlocks): the
// balanced blocks tile the free grains and split the work evenly, and the state after a run does
// not depend on the blocks, however uneven; and the pair list listed on threads
// (verlet_list.cpp) is the one-thread list.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "../../simulator/src/world_state.hpp"
#include "dem_support.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

WorldOptions threaded(int threads) {
  WorldOptions o;
  o.threads = threads;
  o.parallelMinItems = 0;  // the threaded loops even on this small layer
  return o;
}

TEST(ThreadBlocks, BalancedBlocksTileTheFreeGrainsAndSplitTheWork) {
  World w(test::smallLayerScene(), test::compactedSmallLayer(), threaded(3));
  const World::State& s = w.state();
  ASSERT_EQ(s.freeBlocks.size(), 4u);
  EXPECT_EQ(s.freeBlocks.front(), 0u);
  EXPECT_EQ(s.freeBlocks.back(), s.nFree);
  std::vector<std::uint64_t> pairs;
  for (int t = 0; t < 3; ++t) {
    EXPECT_LE(s.freeBlocks[t], s.freeBlocks[t + 1]);
    pairs.push_back(s.pairs.firstBegin[s.freeBlocks[t + 1]] - s.pairs.firstBegin[s.freeBlocks[t]]);
  }
  // Each block holds about a third of the pairs: within what one grain's pairs (at most 8 on
  // this layer, first and second) and its weight can move a boundary.
  for (std::uint64_t n : pairs)
    EXPECT_NEAR(static_cast<double>(n), static_cast<double>(s.pairs.size()) / 3.0, 12.0);
}

TEST(ThreadBlocks, TheStateDoesNotDependOnTheBlocks) {
  SceneDef scene = test::smallLayerScene();
  World one(scene, test::compactedSmallLayer());
  World lopsided(scene, test::compactedSmallLayer(), threaded(2));
  one.setPhase(Phase::kShear);
  lopsided.setPhase(Phase::kShear);
  World::State& s = lopsided.state();
  for (int k = 0; k < 2000; ++k) {
    // A fifth of the free grains for thread 0, the rest for thread 1 (even or balanced
    // blocks would be near half and half).
    s.freeBlocks = {0, s.nFree / 5, s.nFree};
    one.step();
    lopsided.step();
  }
  EXPECT_GT(one.state().profile.neighbourRebuilds, 1u);  // the blocks survived rebuilds
  EXPECT_EQ(lopsided.stateHash(), one.stateHash());
}

// The pair list built on three threads (each listing a block of first grains) is the one-thread
// list, pair for pair, after the rebuilds of 500 steps of shear.
TEST(ThreadBlocks, APairListBuiltOnThreadsIsTheOneThreadList) {
  SceneDef scene = test::smallLayerScene();
  World one(scene, test::compactedSmallLayer());
  World three(scene, test::compactedSmallLayer(), threaded(3));
  one.setPhase(Phase::kShear);
  three.setPhase(Phase::kShear);
  for (int k = 0; k < 500; ++k) {
    one.step();
    three.step();
  }
  const PairList& a = one.state().pairs;
  const PairList& b = three.state().pairs;
  EXPECT_GT(one.state().profile.neighbourRebuilds, 1u);
  ASSERT_GT(a.size(), 0u);
  EXPECT_EQ(a.i, b.i);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.shiftX, b.shiftX);
  EXPECT_EQ(a.firstBegin, b.firstBegin);
  EXPECT_EQ(a.secondPair, b.secondPair);
}

}  // namespace
}  // namespace liqcrit::sim
