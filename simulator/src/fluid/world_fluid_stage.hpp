// WorldFluidStage, the FluidCoupling that runs a PorePressureModel inside the World (the public
// entry point is makeWorldFluidStage, world_stage.hpp). Its members are defined by concern:
//   world_stage.cpp      construction: the model choice, the sub-cycling, the grains' view
//   stage_update.cpp     the per-step work: addForces, the fluid update, the in-run criteria
//   stage_outputs.cpp    the run-file variables and their writers at records and frames
//   stage_tractions.cpp  per frame, the tractions across the best plane and surface
//   stage_cavitation.cpp per record, the lowest pressure and the share of cells at the floor
//   stage_checkpoint.cpp its state for checkpoints
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../output/contact_surface.hpp"
#include "../output/in_run_criteria.hpp"
#include "liqcrit/sim/fluid/fluid_options.hpp"
#include "liqcrit/sim/fluid/pore_pressure_model.hpp"
#include "liqcrit/sim/run_file.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim::fluid {

class WorldFluidStage final : public FluidCoupling {
 public:
  // `options` are the scene's, already valid (scene_fluid.hpp).
  WorldFluidStage(const SceneDef& scene, const FluidOptions& options, World& world);

  std::string describe() const override;
  int nonConvergedSolves() const override { return model_->nonConvergedSolves(); }
  void save(CheckpointWriter& out) const override;
  void load(CheckpointReader& in) override;
  void addOutputs(RunFile& file, const World& world) override;
  void addForces(FluidStepContext& ctx) override;

  const PorePressureModel& model() const { return *model_; }
  const ModelChoice& choice() const { return choice_; }
  int substeps() const { return substeps_; }
  // Grains at the last fluid update (for the porosity map).
  const GrainsView& grains() const { return view_; }

 private:
  // The stage's own state, one list for saving and loading (Self: const or not).
  template <class Archive, class Self>
  static void archiveCounters(Archive& a, Self& s);

  // One fluid step over the last `substeps_` DEM steps (stage_update.cpp).
  void update(FluidStepContext& ctx);
  // The frame's best plane and surface on `map`, and what crosses them (stage_tractions.cpp).
  void writeTractions(io::RunWriter& wr, std::size_t k, const World& world,
                      const std::vector<double>& map);
  // The in-run criteria every criterion.interval fluid steps: their peaks since the last record.
  void noteCriteria();
  // The weakest contact surface of the world now, over the criterion's family on the current
  // pressure grid (stage_contact_surface.cpp); its low since the last record.
  WeakestContactSurface weakestContact(const World& world) const;
  void noteContactSurface();
  void addContactOutputs(RunFile& file);
  // p_min, cavitation_fraction and vapour_fraction at the records (stage_cavitation.cpp).
  void addCavitationOutputs(RunFile& file);
  void remember(const GrainView& g, const WallsState& walls);
  // The fluid's view of the grains: radii reduced to the area inside [zBottom, zTop].
  void view(const GrainView& g, const WallsState& walls, const double* vx, const double* vz);

  FluidOptions options_;
  World& world_;
  // In-run criteria (created with the run file's outputs).
  std::unique_ptr<InRunCriteria> criteria_;
  int criterionInterval_ = 0, criterionSlope_ = 1, sinceCriterion_ = 0;
  CoarseGrain criterionCoarseGrain_;
  // The contact network's weakest surface (stage_contact_surface.cpp): at every record, and
  // every contactInterval_ fluid steps for its low since the last record.
  bool contactSurface_ = true;
  int contactInterval_ = 0, sinceContact_ = 0;
  double contactLow_ = std::numeric_limits<double>::infinity();  // Pa
  double sigmaN_ = 0.0;
  std::array<double, InRunCriteria::kCount> peak_ = lowestPeaks();
  std::vector<double> criterionMap_;
  static std::array<double, InRunCriteria::kCount> lowestPeaks() {
    std::array<double, InRunCriteria::kCount> a;
    a.fill(-std::numeric_limits<double>::infinity());
    return a;
  }
  double dt_ = 0.0, lx_ = 0.0;
  ModelChoice choice_;
  std::unique_ptr<PorePressureModel> model_;
  int substeps_ = 1, sinceUpdate_ = 0;
  bool grainForces_ = true;
  std::vector<double> radius_, fx_, fz_, velX_, velZ_, wallFx_, wallFz_;
  std::vector<double> lastX_, lastZ_, forceX_, forceZ_;  // by grain id
  double lastBottomZ_ = 0.0, lastTopZ_ = 0.0, topForce_ = 0.0;
  GrainsView view_;
};

}  // namespace liqcrit::sim::fluid
