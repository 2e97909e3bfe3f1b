// The fluid stage's per-step work (world_fluid_stage.hpp): addForces, called by World::step
// after the contact forces are gathered (positions at t + dt, half-step velocities), advances
// the fluid every fluid.substeps DEM steps (deposit, pressure step, forces on the grains and the
// top wall) and holds the forces in between; every criterion.interval fluid steps it evaluates
// the in-run criteria on the pressure map and keeps their peaks for the next record.
#include <algorithm>
#include <cmath>

#include "world_fluid_stage.hpp"

namespace liqcrit::sim::fluid {

void WorldFluidStage::addForces(FluidStepContext& ctx) {
  const GrainView& g = ctx.grains;
  if (++sinceUpdate_ == substeps_) update(ctx);
  ctx.topWallForceZ += topForce_;
  // Lumped: grad P = 0, only the wall feels the fluid. Every step (substeps = 1): update()
  // added the forces to the free grains already.
  if (!grainForces_ || substeps_ == 1) return;
  for (std::size_t k = 0; k < g.freeCount; ++k) {
    g.fx[k] += forceX_[g.id[k]];
    g.fz[k] += forceZ_[g.id[k]];
  }
}

// One fluid step over the last `substeps_` DEM steps, with the grains' mean velocity over
// that interval (displacement / interval: exact pore-area bookkeeping, smooth in time; equal
// to the half-step velocity when substeps = 1).
void WorldFluidStage::update(FluidStepContext& ctx) {
  const GrainView& g = ctx.grains;
  const double interval = substeps_ * ctx.dt;
  if (!grainForces_) {  // lumped: only the solid area and the walls matter
    const WallsState walls{ctx.bottomZ, ctx.topZ, (ctx.bottomZ - lastBottomZ_) / interval,
                           (ctx.topZ - lastTopZ_) / interval};
    view(g, walls, g.vx, g.vz);
    model_->advance(view_, walls, interval);
    topForce_ = model_->topWallForce();
    lastBottomZ_ = walls.zBottom;
    lastTopZ_ = walls.zTop;
    sinceUpdate_ = 0;
    noteCriteria();
    return;
  }
  const WallsState walls{ctx.bottomZ, ctx.topZ, (ctx.bottomZ - lastBottomZ_) / interval,
                         (ctx.topZ - lastTopZ_) / interval};
  const double* vx = g.vx;
  const double* vz = g.vz;
  if (substeps_ > 1) {
    // One pass over the grains: mean velocity over the interval and the positions remembered
    // for the next update. (Every step, the displacement over the step is dt times the
    // half-step velocity the grains have now, wall grains carrying their wall's velocity.)
    velX_.resize(g.count);
    velZ_.resize(g.count);
    const double perInterval = 1.0 / interval, halfLx = 0.5 * lx_;
    for (std::size_t k = 0; k < g.count; ++k) {
      const std::uint32_t id = g.id[k];
      const double x = g.x[k], z = g.z[k];
      double dx = x - lastX_[id];
      // x is re-wrapped at neighbour rebuilds: a jump of about lx is a wrap, not a motion.
      if (dx > halfLx || dx < -halfLx) dx -= lx_ * std::round(dx / lx_);
      velX_[k] = dx * perInterval;
      velZ_[k] = (z - lastZ_[id]) * perInterval;
      lastX_[id] = x;
      lastZ_[id] = z;
    }
    vx = velX_.data();
    vz = velZ_.data();
  }
  // The deposit clips the discs to the layer itself (no pass over the grains here).
  view_ = GrainsView{g.count, g.x, g.z, g.radius, vx, vz, true};
  model_->advance(view_, walls, interval);
  // Grid model (lumped returned above): the stencils of this deposit are reused. Every step,
  // the free grains' forces go straight to the grains. Wall grains are not integrated: the
  // top wall's share goes to the wall's resultant.
  const PorePressureModel& grid = *model_;
  const std::size_t nWall = g.count - g.freeCount;
  wallFx_.assign(nWall, 0.0);
  wallFz_.assign(nWall, 0.0);
  grid.addGrainForcesAtDeposit(view_, g.freeCount, g.count,
                               GrainForcesOut{wallFx_.data(), wallFz_.data()});
  const double middle = 0.5 * (ctx.bottomZ + ctx.topZ);
  double onTopGrains = 0.0;
  for (std::size_t k = g.freeCount; k < g.count; ++k)
    if (g.z[k] > middle) onTopGrains += wallFz_[k - g.freeCount];
  if (substeps_ == 1) {
    grid.addGrainForcesAtDeposit(view_, 0, g.freeCount, GrainForcesOut{g.fx, g.fz});
  } else {  // held for the next steps, across reorderings of the grains
    fx_.assign(g.freeCount, 0.0);
    fz_.assign(g.freeCount, 0.0);
    grid.addGrainForcesAtDeposit(view_, 0, g.freeCount, GrainForcesOut{fx_.data(), fz_.data()});
    for (std::size_t k = 0; k < g.freeCount; ++k) {
      forceX_[g.id[k]] = fx_[k];
      forceZ_[g.id[k]] = fz_[k];
    }
  }
  topForce_ = model_->topWallForce() + onTopGrains;
  lastBottomZ_ = walls.zBottom;
  lastTopZ_ = walls.zTop;
  sinceUpdate_ = 0;
  noteCriteria();
  noteContactSurface();
}

void WorldFluidStage::noteCriteria() {
  if (!criteria_ || criterionInterval_ == 0 || ++sinceCriterion_ < criterionInterval_) return;
  sinceCriterion_ = 0;
  model_->pressureMap(criterionMap_);
  const auto best = criteria_->evaluate(criterionMap_, sigmaN_);
  for (std::size_t k = 0; k < best.size(); ++k) peak_[k] = std::max(peak_[k], best[k]);
}

}  // namespace liqcrit::sim::fluid
