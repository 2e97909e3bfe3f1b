// A run's checkpoint (what `simulate --out` writes and `--resume` reads; checkpoint.hpp is the
// file format): the run's blocks, then the World's state, then the fluid stage's when the run
// had one attached. The run's blocks say which phase the run was in and where its loop stood:
//
//   scene        the resolved scene text (the resumed run's scene)
//   run_id       the run file's run_id: a checkpoint resumes only its own run
//   records_in   the file name of the records so far (RUN.nc or RUN.nc.resume, beside the
//                checkpoint); "" during the compaction, before the run file exists
//   run_phase    0 compaction, 1 shear                                       (version 3 on)
//   compaction   the compaction loop's cursor (at a shear checkpoint: where it ended) (3 on)
//   counters     the run file's record counts and the app's running sums
//   cursor       the shear loop's cursor (zero during the compaction)
//   has_fluid    whether a fluid stage's blocks follow the World's
//   profile_*    at the end, after the fluid's blocks, at a shear checkpoint: the velocity
//                profile's sums (interval and run; velocity_profile.hpp), so that a resumed run
//                writes the same profile; absent in older files (the sums then restart at 0)
//
// Version 2 files (before the compaction had checkpoints) have no run_phase or compaction
// blocks; they are read as shear checkpoints.
#pragma once

#include <cstdint>
#include <string>

#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/protocol.hpp"

namespace liqcrit::sim {

class World;
class FluidCoupling;
class VelocityProfile;

enum class RunPhase : std::uint32_t { kCompaction = 0, kShear = 1 };

// The run file's record counts and the running sums `simulate` prints at the end.
struct RunCounters {
  std::uint64_t series = 0, frames = 0, startSteps = 0, muCount = 0;
  double muSum = 0.0, lastTime = 0.0;
};

struct RunCheckpoint {
  std::string scene, runId, recordsIn;
  RunPhase phase = RunPhase::kShear;
  CompactionCursor compaction;
  RunCounters counters;
  ShearCursor cursor;
  bool hasFluid = false;
};

// Writes the run's blocks, the World's state and (when `fluid` is given) the fluid stage's to
// `path` (through path.partial; throws InputError naming the path).
// With `profile`, its sums follow at the end.
void saveRunCheckpoint(const std::string& path, const RunCheckpoint& run, const World& world,
                       const FluidCoupling* fluid, const VelocityProfile* profile = nullptr);

// Reads the run's blocks (version 2 or 3); the World's and the fluid's blocks follow in `in`.
// Throws InputError naming the file and block.
RunCheckpoint readRunCheckpoint(CheckpointReader& in);

// The records file a checkpoint names, beside the checkpoint ("" when it names none).
std::string checkpointRecordsPath(const std::string& checkpointPath, const RunCheckpoint& run);

// A checkpoint continues only the run that wrote it (a checkpoint copied beside another run
// would otherwise continue that run's records under the wrong label, or replace them). At a
// shear checkpoint its records must be RUN (or RUN.resume), present, and that file's run_id and
// scene the checkpoint's. At a compaction checkpoint there are no records yet; a file RUN that
// exists (a run that reached its shear and was killed before its next checkpoint) must carry
// the checkpoint's run_id and scene. Throws InputError "checkpoint C belongs to another run: ...".
void checkCheckpointBelongs(const std::string& run, const std::string& checkpointPath,
                            const RunCheckpoint& checkpoint);

}  // namespace liqcrit::sim
