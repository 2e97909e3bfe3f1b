// The pore fluid as the World's fluid stage: its construction (world_stage.hpp). A validated
// scene's fluid options (scene_fluid.hpp) are checked here only for what the description could
// not know: the coupling's stability at the compacted packing's porosity, and the sub-cycling
// against it; then the model is chosen and built, and the stage's view of the grains is set.
// Grains count with the part of their disc inside the layer (discAreaInside, grains_view.hpp),
// so a wall grain centred on its wall line counts half. The stage's other concerns are listed
// in world_fluid_stage.hpp.
#include "liqcrit/sim/fluid/world_stage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/scene_fluid.hpp"
#include "world_fluid_stage.hpp"

namespace liqcrit::sim::fluid {

namespace {

// The radius of the disc with the area of the part of grain (r, z) inside the layer.
inline double insideRadius(double r, double z, const WallsState& walls) {
  const double inside = std::min(z - walls.zBottom, walls.zTop - z);
  return inside >= r ? r : std::sqrt(discAreaInside(r, inside) / std::numbers::pi);
}

// Sub-cycling (fluid.substeps = N > 1): P and the grain forces are held for N steps. A held
// (delayed) restoring force F(t) = -k x(t - tau) ~ -k x + k tau v is anti-damped with growth
// rate omega_f^2 tau / 2, tau ~ N dt / 2: in the paper's drained layer (k = 1e-14 m^2) N = 4
// already blew the layer apart, while N = 1 is stable. So automatic (0) means 1, and N > 1 is
// accepted only when the coupling check passes at 10 N dt (then omega_f N dt <~ 0.1).
int chooseSubsteps(const SceneDef& scene, const FluidOptions& o, const World& world) {
  if (o.substeps <= 1) return 1;
  std::string message;
  if (!couplingStable(scene, o, world.scales(), world.diagnostics().porosity,
                      10.0 * o.substeps * world.timeStep(), &message))
    throw InputError(antiDampedSubsteps(o.substeps, message));
  return o.substeps;
}

}  // namespace

WorldFluidStage::WorldFluidStage(const SceneDef& scene, const FluidOptions& options, World& world)
    : options_(options),
      world_(world),
      criterionInterval_(scene.criterion.interval),
      criterionSlope_(scene.criterion.slope),
      criterionCoarseGrain_(scene.criterion.coarse_grain),
      contactSurface_(scene.criterion.contact_surface),
      contactInterval_(scene.criterion.contact_interval),
      sigmaN_(scene.shear.normal_stress) {
  const FluidStepContext ctx = world.fluidContext();
  const WallsState walls{ctx.bottomZ, ctx.topZ, 0.0, ctx.topVz};
  const GrainView& g = ctx.grains;
  view(g, walls, g.vx, g.vz);
  dt_ = ctx.dt;
  choice_ = chooseModel(options_, view_, walls, ctx.lx, dt_);
  model_ = makePorePressureModel(options_, view_, walls, ctx.lx, dt_);
  substeps_ = chooseSubsteps(scene, options_, world);
  grainForces_ = model_->kind() == FluidModel::kGrid;
  // Positions at the last fluid update, by permanent grain id.
  std::uint32_t maxId = 0;
  for (std::size_t k = 0; k < g.count; ++k) maxId = std::max(maxId, g.id[k]);
  lastX_.assign(maxId + 1, 0.0);
  lastZ_.assign(maxId + 1, 0.0);
  forceX_.assign(maxId + 1, 0.0);
  forceZ_.assign(maxId + 1, 0.0);
  remember(g, walls);
  lx_ = ctx.lx;
}

std::string WorldFluidStage::describe() const {
  const FluidGrid& g = model_->grid();
  std::ostringstream os;
  os << "fluid: " << toString(model_->kind()) << " model on " << g.nz << " x " << g.nx
     << " cells, updated every " << substeps_ << " step(s) (" << choice_.reason << ")";
  if (options_.cavitation)
    os << "; cavitation floor P >= " << options_.cavitationFloor() << " Pa (ambient "
       << options_.ambientPressure << " Pa)";
  return os.str();
}

void WorldFluidStage::remember(const GrainView& g, const WallsState& walls) {
  for (std::size_t k = 0; k < g.count; ++k) {
    lastX_[g.id[k]] = g.x[k];
    lastZ_[g.id[k]] = g.z[k];
  }
  lastBottomZ_ = walls.zBottom;
  lastTopZ_ = walls.zTop;
}

void WorldFluidStage::view(const GrainView& g, const WallsState& walls, const double* vx,
                           const double* vz) {
  radius_.resize(g.count);
  for (std::size_t k = 0; k < g.count; ++k) radius_[k] = insideRadius(g.radius[k], g.z[k], walls);
  view_ = GrainsView{g.count, g.x, g.z, radius_.data(), vx, vz};
}

std::unique_ptr<FluidCoupling> makeWorldFluidStage(const SceneDef& scene, World& world) {
  const FluidOptions o = fluidOptionsFromScene(scene);
  if (o.model == FluidModel::kNone) return nullptr;
  std::string message;
  if (!couplingStable(scene, o, world.scales(), world.diagnostics().porosity, world.timeStep(),
                      &message))
    throw InputError(message);
  return std::make_unique<WorldFluidStage>(scene, o, world);
}

}  // namespace liqcrit::sim::fluid
