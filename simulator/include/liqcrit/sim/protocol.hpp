// The run protocol (docs/simulator.md "Protocol"): compact a loose packing under sigma_n until
// the porosity settles, then shear at constant velocity, recording a time series and snapshots.
#pragma once

#include <cstdint>

#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {

// Where the compaction loop stands: with the World's state, enough to continue it from a
// checkpoint bit for bit. `window` is the window being run (1-based) and `inWindow` the steps
// of it done; `previous` is the porosity at the end of the window before (or at the start).
struct CompactionCursor {
  std::uint64_t window = 1, inWindow = 0;
  std::uint64_t steps = 0;  // compaction steps done
  double previous = 0.0;
  double startTime = 0.0;  // the World's time at the start of compaction (s)
};

struct CompactionResult {
  bool settled = false;
  bool stopped = false;   // the observer asked to stop (the cursor continues it)
  double time = 0.0;      // simulated compaction time (s)
  double porosity = 0.0;  // at the end
  double wallHeight = 0.0;
  std::uint64_t steps = 0;
  CompactionCursor cursor;  // the loop's state where it ended (or stopped)
};

class CompactionObserver {
 public:
  virtual ~CompactionObserver() = default;
  // Called every 256 compaction steps, for progress displays and checkpoints. Return false to
  // stop; `cursor` is the loop's state after the current step.
  virtual bool progress(const World& /*world*/, const CompactionCursor& /*cursor*/) { return true; }
};

// Compaction criterion: every shear.compaction_window of simulated time the porosity is
// compared with its value one window earlier; the packing has settled when the change is below
// shear.compaction_tolerance (after at least two windows). Stops unsettled after
// shear.compaction_max_time. The top wall does not move in x; its vertical speed is capped.
CompactionResult compact(World& world);
// With `resume` (a cursor saved with the World's state), continues that loop instead.
CompactionResult compact(World& world, CompactionObserver& observer,
                         const CompactionCursor* resume = nullptr);

// One time-series record (the names of docs/simulator.md "Run file").
struct SeriesRecord {
  double time = 0.0;           // s since shear start
  double mu_a = 0.0;           // shear_stress / sigma_n (applied)
  double shear_stress = 0.0;   // Pa: shear force on the top wall / lx, averaged over the interval
  double normal_stress = 0.0;  // Pa: measured normal force on the top wall / lx, averaged
  double wall_height = 0.0;    // m
  double porosity = 0.0;       // 1 - 2D solid area fraction
  double volumetric_strain =
      0.0;                      // (H - H0) / H0, H0 the wall height at shear start (> 0 dilation)
  double kinetic_energy = 0.0;  // J/m
  double coordination_number = 0.0;
  double upper_momentum_x = 0.0;  // kg/s (per m of depth): free grains above mid-height, along x
};

// Where the shear loop stands: enough to continue it from a checkpoint.
struct ShearCursor {
  std::uint64_t step = 0;  // shear steps done
  std::uint64_t nextSeries = 1, nextFrame = 1;
  double h0 = 0.0;  // wall height at the shear start (m)
};

class ShearObserver {
 public:
  virtual ~ShearObserver() = default;
  virtual void series(const World&, const SeriesRecord&) {}
  // A snapshot is due at shear time `time` (s); frame 0 is the prepared packing.
  virtual void frame(World&, double /*time*/) {}
  // Called every few hundred steps, for progress displays. Return false to stop early.
  // `cursor` is the loop's state after the current step (for checkpoints).
  virtual bool progress(const World&, double /*shearTime*/, const ShearCursor& /*cursor*/) {
    return true;
  }
};

// Shears for shear.duration, with series records every output.series_interval and frames
// every output.frame_interval (none when 0). Returns the number of steps taken.
// With `resume` (a cursor saved with the World's state), continues that loop instead: no new
// start, no frame 0.
std::uint64_t shear(World& world, ShearObserver& observer, const ShearCursor* resume = nullptr);

}  // namespace liqcrit::sim
