// libFuzzer target over checkpoint loading, as `simulate --resume` reads a checkpoint: the
// blocks before the World (scene, run_id, records_in, counters, cursor, has_fluid), the World's
// state, the fluid stage's, then a few steps and a snapshot over what was loaded (an index that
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
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

namespace {
liqcrit::fuzz::Tally gTally;

// simulate.cpp's RunCounters, as the checkpoint holds them.
struct RunCounters {
  std::uint64_t series = 0, frames = 0, startSteps = 0, muCount = 0;
  double muSum = 0.0, lastTime = 0.0;
};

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
  const std::string sceneText = in.getText("scene");
  in.getText("run_id");
  in.getText("records_in");
  RunCounters counters;
  sim::ShearCursor cursor;
  bool hasFluid = false;
  in.get("counters", counters);
  in.get("cursor", cursor);
  in.get("has_fluid", hasFluid);
  const sim::SceneDef scene = sim::loadScene(sceneText, {}, "fuzz.checkpoint");
  const sim::SceneCost cost = sim::estimateCost(scene);
  if (cost.grains > 400 || cost.memoryBytes > 64e6) throw InputError("too large to fuzz");
  sim::World world(scene, sim::generateLoosePacking(scene), {});
  world.loadState(in);
  if (hasFluid != (scene.fluid.model != sim::FluidModel::kNone)) throw InputError("fluid");
  std::unique_ptr<sim::FluidCoupling> fluid = sim::makeFluidStage(scene, world);
  if (fluid) fluid->load(in);
  world.setFluidCoupling(std::move(fluid));
  for (int k = 0; k < 3; ++k) world.step();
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
