// Compaction and shear protocol; triggers for series and frame output.
#include "liqcrit/sim/protocol.hpp"

#include <algorithm>
#include <cmath>

namespace liqcrit::sim {

CompactionResult compact(World& world) {
  CompactionObserver none;
  return compact(world, none);
}

CompactionResult compact(World& world, CompactionObserver& observer,
                         const CompactionCursor* resume) {
  const ShearDef& sh = world.scene().shear;
  world.setPhase(Phase::kCompaction);
  const double dt = world.timeStep();
  const std::uint64_t perWindow = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(sh.compaction_window / dt)));
  const std::uint64_t maxWindows =
      static_cast<std::uint64_t>(std::ceil(sh.compaction_max_time / sh.compaction_window));
  CompactionCursor c;
  if (resume) {
    c = *resume;
  } else {
    c.startTime = world.time();
    c.previous = world.diagnostics().porosity;
  }
  CompactionResult r;
  // A stop is checked after a step and before the window's end is judged, so that a cursor
  // with inWindow == perWindow resumes with that judgement.
  for (; c.window <= maxWindows; ++c.window, c.inWindow = 0) {
    while (c.inWindow < perWindow) {
      world.step();
      ++c.inWindow;
      ++c.steps;
      if (c.steps % 256 == 0 && !observer.progress(world, c)) {
        r.stopped = true;
        break;
      }
    }
    if (r.stopped) break;
    const double now = world.diagnostics().porosity;
    if (c.window >= 2 && std::abs(now - c.previous) < sh.compaction_tolerance) {
      r.settled = true;
      break;
    }
    c.previous = now;
  }
  const LayerDiagnostics d = world.diagnostics();
  r.steps = c.steps;
  r.cursor = c;
  r.time = world.time() - c.startTime;
  r.porosity = d.porosity;
  r.wallHeight = d.wallHeight;
  return r;
}

std::uint64_t shear(World& world, ShearObserver& observer, const ShearCursor* resume) {
  const SceneDef& scene = world.scene();
  world.setPhase(Phase::kShear);
  const double dt = world.timeStep();
  const std::uint64_t total = static_cast<std::uint64_t>(std::llround(scene.shear.duration / dt));
  // Triggers by step number: record when the step count reaches the next multiple.
  const double seriesEvery = scene.output.series_interval / dt;
  const double frameEvery = scene.output.frame_interval / dt;
  ShearCursor c;
  if (resume) {
    c = *resume;
  } else {
    c.h0 = world.diagnostics().wallHeight;
    world.takeWallForceAverage();  // start averaging at the shear start
    if (frameEvery > 0.0) observer.frame(world, 0.0);
  }
  const double h0 = c.h0;
  std::uint64_t& nextSeries = c.nextSeries;
  std::uint64_t& nextFrame = c.nextFrame;
  const double sigmaN = scene.shear.normal_stress;
  for (std::uint64_t k = c.step + 1; k <= total; ++k) {
    world.step();
    const double t = static_cast<double>(k) * dt;
    if (static_cast<double>(k) + 0.5 >= static_cast<double>(nextSeries) * seriesEvery) {
      ++nextSeries;
      const WallForceAverage f = world.takeWallForceAverage();
      const LayerDiagnostics d = world.diagnostics();
      SeriesRecord r;
      r.time = t;
      r.shear_stress = f.shearForce / world.lx();
      r.normal_stress = f.normalForce / world.lx();
      r.mu_a = r.shear_stress / sigmaN;
      r.wall_height = d.wallHeight;
      r.porosity = d.porosity;
      r.volumetric_strain = (d.wallHeight - h0) / h0;
      r.kinetic_energy = d.kineticEnergy;
      r.coordination_number = d.coordinationNumber;
      r.upper_momentum_x = d.upperMomentumX;
      observer.series(world, r);
    }
    if (frameEvery > 0.0 &&
        static_cast<double>(k) + 0.5 >= static_cast<double>(nextFrame) * frameEvery) {
      ++nextFrame;
      observer.frame(world, t);
    }
    c.step = k;
    if (k % 256 == 0 && !observer.progress(world, t, c)) return k;
  }
  return total;
}

}  // namespace liqcrit::sim
