// The pore-pressure models a scene can run, behind one interface the DEM world calls once per
// step, and the automatic choice between them.
//
// Order of operations in a coupled step (docs/physics.md section 5.3, item 4):
//   1. DEM forces, including the fluid force F_i = -V_i grad P^n / (1 - Phi) (addGrainForces);
//      the top-wall servo adds topWallForce() to the contact force it feels;
//   2. integrate the grains and walls to t^{n+1};
//   3. advance(): deposit Phi^{n+1}, u_s^{n+1}; compute k, beta Phi and div u_s; solve the
//      implicit step for P^{n+1}; compute grad P^{n+1} for the next step's forces.
//
// Choice (FluidModel::kAuto): a sealed layer (both walls undrained) whose slowest pressure mode
// relaxes within a step is run lumped. The ratio is
//   R = tau_1 / dt,  tau_1 = beta Phi eta H^2 / (pi^2 k)     (lowest no-flux mode cos(pi z / H))
// with Phi the mean storage porosity and k the smallest cell permeability (conservative). With
// R <= lumpedRatioMax (default 1), backward Euler damps every non-uniform mode by at least
// 1/(1 + 1/R) >= 2x per step, and pressure differences across the layer are then set by the
// instantaneous source alone (order eta H^2 |div u_s| / k, Pa), which the lumped model drops.
// Otherwise (or with a drained wall) the grid model runs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/fluid/fluid_grid.hpp"
#include "liqcrit/sim/fluid/fluid_options.hpp"
#include "liqcrit/sim/fluid/grains_view.hpp"

namespace liqcrit::sim::fluid {

class PorePressureModel {
 public:
  virtual ~PorePressureModel() = default;
  virtual FluidModel kind() const = 0;

  // Step 3 above: grains and walls are at t^{n+1}; advances P by dt.
  virtual void advance(const GrainsView& grains, const WallsState& walls, double dt) = 0;
  // Step 1 above: adds F_i for every grain (N per metre).
  virtual void addGrainForces(const GrainsView& grains, GrainForcesOut out) const = 0;
  // The same forces for grains [first, last), from the stencils of the last advance() (the
  // grains must not have moved since; the grid model reuses them instead of recomputing).
  virtual void addGrainForcesAtDeposit(const GrainsView& grains, std::size_t first,
                                       std::size_t last, GrainForcesOut out) const = 0;
  // Pressure solves that stopped short of their tolerance (0 for a model without a solver).
  virtual int nonConvergedSolves() const { return 0; }
  // The model's state for checkpoints (checkpoint.hpp); load() restores it into a model built
  // with the same options, so the next advance() gives the same bits as without the stop.
  virtual void save(CheckpointWriter& out) const = 0;
  virtual void load(CheckpointReader& in) = 0;
  // Vertical fluid force on the top wall plate, N per metre, positive upwards (+z).
  virtual double topWallForce() const = 0;

  virtual double meanPressure() const = 0;  // Pa, area-weighted mean over the layer
  virtual double maxPressure() const = 0;   // Pa
  virtual double minPressure() const = 0;   // Pa
  // fluid.cavitation = on: the vapour area the floor has opened, m^2 per metre (cavitation.hpp).
  virtual double vapourArea() const = 0;
  // Output maps on grid() (row-major [z][x]); porosity is the 2D porosity 1 - rho.
  virtual const FluidGrid& grid() const = 0;
  virtual void pressureMap(std::vector<double>& out) const = 0;
  virtual void porosityMap(const GrainsView& grains, std::vector<double>& out) const = 0;
};

struct ModelChoice {
  FluidModel model = FluidModel::kGrid;
  double ratio = 0.0;  // R = tau_1 / dt
  std::string reason;
};

// Resolves FluidModel::kAuto (other values are returned as given, with R for information).
ModelChoice chooseModel(const FluidOptions& options, const GrainsView& grains,
                        const WallsState& walls, double lx, double dt);

// Builds the chosen model with the grains' initial state (P = 0); nullptr for FluidModel::kNone.
// `options` must be valid (FluidOptions::problems() empty; a scene's are checked once by its
// validation); the coupling's stability is the caller's (stability.hpp). Throws InputError for
// a time step <= 0 or a top wall not above the bottom one.
std::unique_ptr<PorePressureModel> makePorePressureModel(const FluidOptions& options,
                                                         const GrainsView& grains,
                                                         const WallsState& walls, double lx,
                                                         double dt);

}  // namespace liqcrit::sim::fluid
