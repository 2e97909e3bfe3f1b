// The fluid stage's state in a checkpoint (world_fluid_stage.hpp, checkpoint.hpp): the model
// choice, the stage's counters and held forces (one member list for both directions), then the
// model's own state. Loading rebuilds the run's model when the automatic choice at the restored
// state would differ, so the resumed run continues bit for bit.
#include "world_fluid_stage.hpp"

#include <string>
#include <utility>

#include "liqcrit/error.hpp"

namespace liqcrit::sim::fluid {

template <class Archive, class Self>
void WorldFluidStage::archiveCounters(Archive& a, Self& s) {
  a.io("fluid_substeps", s.substeps_);
  a.io("fluid_since_update", s.sinceUpdate_);
  a.io("fluid_dt", s.dt_);
  a.io("fluid_lx", s.lx_);
  a.io("fluid_last_x", s.lastX_);
  a.io("fluid_last_z", s.lastZ_);
  a.io("fluid_force_x", s.forceX_);
  a.io("fluid_force_z", s.forceZ_);
  a.io("fluid_last_bottom_z", s.lastBottomZ_);
  a.io("fluid_last_top_z", s.lastTopZ_);
  a.io("fluid_top_force", s.topForce_);
  a.io("criterion_since", s.sinceCriterion_);
  a.io("criterion_peaks", s.peak_);
  // Only in runs that search between records (the scene, which the checkpoint is tied to, says).
  if (s.contactSurface_ && s.contactInterval_ > 0) {
    a.io("contact_since", s.sinceContact_);
    a.io("contact_low", s.contactLow_);
  }
}

void WorldFluidStage::save(CheckpointWriter& out) const {
  const int kind = static_cast<int>(model_->kind());
  out.put("fluid_kind", kind);
  out.put("fluid_ratio", choice_.ratio);
  out.putText("fluid_reason", choice_.reason);
  archiveCounters(out, *this);
  model_->save(out);
}

void WorldFluidStage::load(CheckpointReader& in) {
  int kind = 0;
  in.get("fluid_kind", kind);
  if (kind != static_cast<int>(FluidModel::kGrid) && kind != static_cast<int>(FluidModel::kLumped))
    throw InputError("checkpoint " + in.path() + ": fluid_kind: unknown model " +
                     std::to_string(kind));
  in.get("fluid_ratio", choice_.ratio);
  choice_.reason = in.getText("fluid_reason");
  choice_.model = static_cast<FluidModel>(kind);
  if (choice_.model != model_->kind()) {
    // The automatic choice at the restored state differs from the run's: build the run's.
    FluidOptions o = options_;
    o.model = choice_.model;
    const FluidStepContext ctx = world_.fluidContext();
    const WallsState walls{ctx.bottomZ, ctx.topZ, 0.0, ctx.topVz};
    view(ctx.grains, walls, ctx.grains.vx, ctx.grains.vz);
    model_ = makePorePressureModel(o, view_, walls, ctx.lx, ctx.dt);
    grainForces_ = choice_.model == FluidModel::kGrid;
  }
  // Arrays by grain id, as built for this World: the checkpoint's must have the same sizes.
  const std::size_t byId = lastX_.size();
  archiveCounters(in, *this);
  for (const auto& [name, v] :
       {std::pair{"fluid_last_x", &lastX_}, std::pair{"fluid_last_z", &lastZ_},
        std::pair{"fluid_force_x", &forceX_}, std::pair{"fluid_force_z", &forceZ_}})
    if (v->size() != byId)
      throw InputError("checkpoint " + in.path() + ": " + name + ": not one value per grain");
  model_->load(in);
}

}  // namespace liqcrit::sim::fluid
