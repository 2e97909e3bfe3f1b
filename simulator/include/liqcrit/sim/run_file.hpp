// RunFile: writes a shear run to a CF netCDF-4 file through io::RunWriter, one record at a
// time with a sync after each, so an interrupted run leaves a valid file.
//
// Layout (docs/simulator.md "Run file"): dimension `time` (records) with the series variables
// time, mu_a, shear_stress, normal_stress, wall_height, porosity, volumetric_strain,
// kinetic_energy, coordination_number, upper_momentum_x; dimension `frame` (records) with coordinate frame_time and
// grain snapshots grain_x, grain_z, grain_vx, grain_vz, grain_spin, grain_angle,
// grain_contact_force over (frame, grain); grain_radius and grain_kind over (grain). Global
// attributes: time_step, grain_count, seed, sigma_n, lx, scene (the resolved scene text), run_id
// (the run's identity, which its checkpoints carry: a resumed run keeps it).
// Other stages add their own outputs through writer() and the onSeries / onFrame hooks
// (e.g. the fluid's p_mean, p_max and pore_pressure(frame, z, x)).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/sim/protocol.hpp"

namespace liqcrit::sim {

class RunFile : public ShearObserver {
 public:
  // `runId` empty: a new run, whose id is made here (runId()); a resumed run passes its own.
  RunFile(const std::string& path, const World& world, const std::string& sceneText,
          const std::string& runId = "");
  const std::string& runId() const { return runId_; }

  void series(const World& world, const SeriesRecord& record) override;
  void frame(World& world, double time) override;

  io::RunWriter& writer() { return *writer_; }
  using Hook = std::function<void(io::RunWriter&, std::size_t record, const World&)>;
  void onSeries(Hook hook) { seriesHooks_.push_back(std::move(hook)); }
  void onFrame(Hook hook) { frameHooks_.push_back(std::move(hook)); }
  std::size_t seriesCount() const { return seriesCount_; }
  std::size_t frameCount() const { return frameCount_; }
  // Continues after records copied from an earlier file (a resumed run).
  void setCounts(std::size_t series, std::size_t frames) {
    seriesCount_ = series;
    frameCount_ = frames;
  }
  void close() { writer_->close(); }

 private:
  std::unique_ptr<io::RunWriter> writer_;
  std::vector<Hook> seriesHooks_, frameHooks_;
  std::size_t seriesCount_ = 0, frameCount_ = 0;
  bool grainSnapshots_ = true;  // output.grain_snapshots
  std::string runId_;
};

// A new run's identity: a hash of the scene text, the file's absolute path and the moment of
// creation (no random generator: the run's results never depend on it).
std::string makeRunId(const std::string& path, const std::string& sceneText);

}  // namespace liqcrit::sim
