// libFuzzer target over checkpoint loading, as `simulate --resume` reads a checkpoint: the
// run's blocks before the World (run_checkpoint.hpp: scene, run_id, records_in, run_phase,
// compaction, counters, cursor, has_fluid), the World's state, the fluid stage's (at a shear
// checkpoint), then a few steps (of the compaction loop at a compaction checkpoint) and a
// snapshot over what was loaded (an index that
// passed the checks must be safe to use). A clean InputError (or the run's own "unstable"
// runtime_error) is the expected outcome for a bad checkpoint.
//
// A mutated file almost never keeps its checksum, so most inputs are sealed here first (the
// last 32 bytes replaced by the checksum of the rest) to reach the blocks behind it; inputs
// whose size is 7 mod 8 are read as they are, which exercises the checksum check itself.
// Scenes too large to build quickly (over 400 grains or 64 MB) are skipped as clean.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "fuzz_tally.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/fluid_stage.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/run_checkpoint.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

namespace {
liqcrit::fuzz::Tally gTally;

std::string sealed(std::string bytes) {
  constexpr std::size_t kTrailer = 32;
  if (bytes.size() % 8 == 7 || bytes.size() < kTrailer) return bytes;
  bytes.resize(bytes.size() - kTrailer);
  const std::uint64_t sum = liqcrit::sim::checkpointChecksum(bytes.data(), bytes.size());
  const std::uint32_t len = 8, elem = 8;
  const std::uint64_t count = 1;
  bytes.append(reinterpret_cast<const char*>(&len), 4);
  bytes += "checksum";
  bytes.append(reinterpret_cast<const char*>(&elem), 4);
  bytes.append(reinterpret_cast<const char*>(&count), 8);
  bytes.append(reinterpret_cast<const char*>(&sum), 8);
  return bytes;
}

void resume(liqcrit::sim::CheckpointReader& in) {
  using namespace liqcrit;
  const sim::RunCheckpoint run = sim::readRunCheckpoint(in);
  const sim::SceneDef scene = sim::loadScene(run.scene, {}, "fuzz.checkpoint");
  const sim::SceneCost cost = sim::estimateCost(scene);
  if (cost.grains > 400 || cost.memoryBytes > 64e6) throw InputError("too large to fuzz");
  sim::World world(scene, sim::generateLoosePacking(scene), {});
  world.loadState(in);
  if (run.phase == sim::RunPhase::kCompaction) {
    // As --resume continues a compaction: a few more of its steps (observer stops at once).
    struct StopAtOnce : sim::CompactionObserver {
      bool progress(const sim::World&, const sim::CompactionCursor&) override { return false; }
    } stop;
    sim::CompactionCursor c = run.compaction;
    c.steps = c.steps / 256 * 256 + 253;  // the observer's next call after 3 steps
    (void)sim::compact(world, stop, &c);
  } else {
    if (run.hasFluid != (scene.fluid.model != sim::FluidModel::kNone)) throw InputError("fluid");
    std::unique_ptr<sim::FluidCoupling> fluid = sim::makeFluidStage(scene, world);
    if (fluid) fluid->load(in);
    world.setFluidCoupling(std::move(fluid));
    for (int k = 0; k < 3; ++k) world.step();
  }
  (void)world.snapshot();
  (void)world.diagnostics();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gTally.started();
  using namespace liqcrit;
  std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    sim::CheckpointReader in = sim::CheckpointReader::fromBytes("fuzz.checkpoint", sealed(bytes));
    resume(in);
  } catch (const InputError&) {
    ++gTally.cleanErrors;
  } catch (const std::runtime_error& e) {
    // The engine's own stop on a state that exploded (a non-finite position, say).
    if (std::strstr(e.what(), "unstable") == nullptr) throw;
    ++gTally.cleanErrors;
  }
  return 0;
}
