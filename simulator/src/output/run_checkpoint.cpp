// A run's checkpoint blocks (run_checkpoint.hpp), and the check that a checkpoint belongs to the
// run beside it.
#include "liqcrit/sim/run_checkpoint.hpp"

#include <filesystem>
#include <optional>

#include "liqcrit/error.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "liqcrit/sim/velocity_profile.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {

void saveRunCheckpoint(const std::string& path, const RunCheckpoint& run, const World& world,
                       const FluidCoupling* fluid, const VelocityProfile* profile) {
  CheckpointWriter w;
  w.putText("scene", run.scene);
  w.putText("run_id", run.runId);
  // The records' file name only: it sits beside the checkpoint (RUN.nc or RUN.nc.resume), so
  // that a run folder can be moved, or resumed from another working directory.
  w.putText("records_in", std::filesystem::path(run.recordsIn).filename().string());
  w.put("run_phase", static_cast<std::uint32_t>(run.phase));
  w.put("compaction", run.compaction);
  w.put("counters", run.counters);
  w.put("cursor", run.cursor);
  w.put("has_fluid", static_cast<std::uint8_t>(fluid != nullptr));
  world.saveState(w);
  if (fluid) fluid->save(w);
  if (profile) profile->save(w);
  w.save(path);
}

RunCheckpoint readRunCheckpoint(CheckpointReader& in) {
  RunCheckpoint run;
  run.scene = in.getText("scene");
  run.runId = in.getText("run_id");
  run.recordsIn = in.getText("records_in");
  if (in.version() >= 3) {
    std::uint32_t phase = 0;
    in.get("run_phase", phase);
    if (phase != static_cast<std::uint32_t>(RunPhase::kCompaction) &&
        phase != static_cast<std::uint32_t>(RunPhase::kShear))
      throw InputError("checkpoint " + in.path() + ": block run_phase: unknown phase " +
                       std::to_string(phase));
    run.phase = static_cast<RunPhase>(phase);
    in.get("compaction", run.compaction);
  }  // version 2: a shear checkpoint, without the compaction's cursor
  in.get("counters", run.counters);
  in.get("cursor", run.cursor);
  // A byte, not a bool: any other value than 0 or 1 in an untrusted file is no bool at all.
  std::uint8_t hasFluid = 0;
  in.get("has_fluid", hasFluid);
  if (hasFluid > 1)
    throw InputError("checkpoint " + in.path() + ": block has_fluid: " + std::to_string(hasFluid) +
                     " is not 0 or 1");
  run.hasFluid = hasFluid == 1;
  if (run.phase == RunPhase::kCompaction && (run.hasFluid || !run.recordsIn.empty()))
    throw InputError("checkpoint " + in.path() +
                     ": block run_phase: a compaction checkpoint with records or a fluid");
  if (run.phase == RunPhase::kShear && run.recordsIn.empty())
    throw InputError("checkpoint " + in.path() + ": block records_in: empty at a shear checkpoint");
  return run;
}

std::string checkpointRecordsPath(const std::string& checkpointPath, const RunCheckpoint& run) {
  if (run.recordsIn.empty()) return "";
  return (std::filesystem::path(checkpointPath).parent_path() /
          std::filesystem::path(run.recordsIn).filename())
      .string();
}

void checkCheckpointBelongs(const std::string& run, const std::string& checkpointPath,
                            const RunCheckpoint& checkpoint) {
  const std::string refused = "checkpoint " + checkpointPath + " belongs to another run: ";
  const std::string name = std::filesystem::path(run).filename().string();
  std::string recordsIn = checkpointRecordsPath(checkpointPath, checkpoint);
  if (checkpoint.phase == RunPhase::kCompaction) {
    // No records yet; a run file under the run's name must be this run's own.
    recordsIn = run;
    if (!std::filesystem::exists(recordsIn)) return;
  } else {
    const std::string records = std::filesystem::path(recordsIn).filename().string();
    if (records != name && records != name + ".resume")
      throw InputError(refused + "its records are in " + shortened(records) + ", not " + name);
    if (!std::filesystem::exists(recordsIn))
      throw InputError("--resume " + run + ": the checkpoint's records are in " + recordsIn +
                       ", which is missing");
  }
  const io::RunReader reader(recordsIn);
  const std::optional<std::string> id = reader.textAttribute("run_id");
  if (!id || *id != checkpoint.runId)
    throw InputError(refused + "its run_id " + shortened(checkpoint.runId) + " is not " +
                     recordsIn + "'s " + (id ? shortened(*id) : std::string("(none)")));
  const std::optional<std::string> scene = reader.textAttribute("scene");
  if (!scene || *scene != checkpoint.scene)
    throw InputError(refused + "its scene is not the one in " + recordsIn);
}

}  // namespace liqcrit::sim
