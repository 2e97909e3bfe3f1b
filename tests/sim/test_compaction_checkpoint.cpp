// Checkpoints of the compaction (run_checkpoint.hpp, protocol.hpp): a compaction stopped by its
// observer, saved, loaded into a fresh World and continued from its cursor ends bit for bit as
// the uninterrupted one, whether it stopped inside a window or at a window's end (before the
// window was judged); and a checkpoint of the earlier format (version 2, shear only) still loads.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "dem_support.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/run_checkpoint.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"
#include "scratch_dir.hpp"

namespace liqcrit::sim {
namespace {

// Stops the compaction at its progress call after `at` steps, keeping the cursor there.
class StopAt : public CompactionObserver {
 public:
  explicit StopAt(std::uint64_t at) : at_(at) {}
  bool progress(const World&, const CompactionCursor& c) override {
    cursor = c;
    return c.steps < at_;
  }
  CompactionCursor cursor;

 private:
  std::uint64_t at_;
};

// The small layer with windows of exactly 512 steps, so that a stop every 256 steps falls
// alternately inside a window and at its end.
SceneDef scene512() {
  SceneDef s = test::smallLayerScene();
  const double dt = World(s, generateLoosePacking(s)).timeStep();
  s.shear.compaction_window = 512 * dt;
  return s;
}

TEST(CompactionCheckpoint, StoppedSavedAndResumedEqualsTheUninterruptedCompaction) {
  const SceneDef scene = scene512();
  World whole(scene, generateLoosePacking(scene));
  const CompactionResult full = compact(whole);
  ASSERT_TRUE(full.settled);
  ASSERT_GT(full.steps, 2048u);
  const auto dir = liqcrit::test::scratchDir("compaction-checkpoint");
  // 768: half way through window 2; 1024: at the end of window 2, not yet judged.
  for (const std::uint64_t at : {std::uint64_t{768}, std::uint64_t{1024}}) {
    World first(scene, generateLoosePacking(scene));
    StopAt stop(at);
    const CompactionResult part = compact(first, stop);
    ASSERT_TRUE(part.stopped);
    EXPECT_FALSE(part.settled);
    EXPECT_EQ(stop.cursor.steps, at);
    EXPECT_EQ(stop.cursor.window, 2u);
    EXPECT_EQ(stop.cursor.inWindow, at - 512);
    EXPECT_EQ(part.cursor.steps, at);  // the result carries the cursor where it stopped
    RunCheckpoint ck;
    ck.scene = formatScene(scene);
    ck.runId = "0123456789abcdef";
    ck.phase = RunPhase::kCompaction;
    ck.compaction = stop.cursor;
    const std::string path = (dir / "run.nc.checkpoint").string();
    saveRunCheckpoint(path, ck, first, nullptr);

    CheckpointReader in(path);
    EXPECT_EQ(in.version(), 3);
    const RunCheckpoint back = readRunCheckpoint(in);
    EXPECT_EQ(back.phase, RunPhase::kCompaction);
    EXPECT_EQ(back.runId, ck.runId);
    EXPECT_EQ(back.recordsIn, "");
    EXPECT_FALSE(back.hasFluid);
    EXPECT_EQ(back.compaction.steps, at);
    const SceneDef loaded = loadScene(back.scene, {}, path);
    World resumed(loaded, generateLoosePacking(loaded));
    resumed.loadState(in);
    CompactionObserver none;
    const CompactionResult rest = compact(resumed, none, &back.compaction);
    EXPECT_TRUE(rest.settled) << at;
    EXPECT_EQ(rest.steps, full.steps) << at;
    EXPECT_EQ(rest.time, full.time) << at;
    EXPECT_EQ(rest.porosity, full.porosity) << at;
    EXPECT_EQ(resumed.stateHash(), whole.stateHash()) << at;
    EXPECT_EQ(resumed.stepCount(), whole.stepCount()) << at;
    EXPECT_EQ(rest.cursor.window, full.cursor.window) << at;
  }
  // Not vacuous: the stopped World, had it not been continued, differs.
  World early(scene, generateLoosePacking(scene));
  StopAt stop(768);
  compact(early, stop);
  EXPECT_NE(early.stateHash(), whole.stateHash());
}

// A checkpoint written before the compaction had checkpoints (format version 2: no run_phase
// or compaction blocks) is read as a shear checkpoint and its World loads.
TEST(CompactionCheckpoint, AVersion2ShearCheckpointStillLoads) {
  const std::string path = test::sourcePath("tests/fuzz/corpus/checkpoint/v2_dry.checkpoint");
  CheckpointReader in(path);
  EXPECT_EQ(in.version(), 2);
  const RunCheckpoint ck = readRunCheckpoint(in);
  EXPECT_EQ(ck.phase, RunPhase::kShear);
  EXPECT_FALSE(ck.hasFluid);
  EXPECT_FALSE(ck.recordsIn.empty());
  EXPECT_GT(ck.cursor.step, 0u);
  const SceneDef scene = loadScene(ck.scene, {}, path);
  World world(scene, generateLoosePacking(scene));
  world.loadState(in);
  EXPECT_EQ(world.phase(), Phase::kShear);
  for (int k = 0; k < 10; ++k) world.step();
  EXPECT_TRUE(std::isfinite(world.diagnostics().porosity));
}

// A compaction checkpoint claiming records or a fluid, or an unknown phase, is refused in one
// line naming the block.
TEST(CompactionCheckpoint, AnInconsistentPhaseIsRefused) {
  const SceneDef scene = test::smallLayerScene();
  World world(scene, generateLoosePacking(scene));
  const auto dir = liqcrit::test::scratchDir("compaction-checkpoint-bad");
  const std::string path = (dir / "run.nc.checkpoint").string();
  RunCheckpoint ck;
  ck.scene = formatScene(scene);
  ck.phase = RunPhase::kCompaction;
  ck.recordsIn = "run.nc";
  saveRunCheckpoint(path, ck, world, nullptr);
  CheckpointReader in(path);
  try {
    readRunCheckpoint(in);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("block run_phase: a compaction checkpoint with records"),
              std::string::npos)
        << e.what();
  }
  ck.phase = static_cast<RunPhase>(7);
  saveRunCheckpoint(path, ck, world, nullptr);
  CheckpointReader in7(path);
  try {
    readRunCheckpoint(in7);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("block run_phase: unknown phase 7"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace liqcrit::sim
