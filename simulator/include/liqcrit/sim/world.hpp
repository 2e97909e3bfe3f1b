// World: the running 2D discrete-element layer built from a validated SceneDef and a Packing.
//
// One call to step() advances one time step dt by velocity Verlet (kick-drift-kick) and reads
// as its list of stages (each timed in StepProfile when profiling is on):
//
//   integratePositions   half kick + drift of free grains, rigid motion of the top wall
//   updateNeighbours     Verlet list rebuild (cell list, spatial sort) when the skin is used up
//   computeContacts      one pass over the pair list: contact law per pair (contact_law.hpp),
//                        and the per-grain sums of pair forces in a fixed order
//   gatherForces         the top wall's resultant
//   fluidForces          <- THE FLUID STAGE GOES HERE: FluidCoupling::addForces (see below)
//   bodyForces           gravity (only when the scene has it)
//   integrateVelocities  second half kick of free grains; top-wall servo holding sigma_n
//
// Fluid hook: a pore-fluid model implements FluidCoupling and is attached with
// setFluidCoupling(). It is called once per step after the contact forces are summed and
// before the velocities are integrated, with the grain state (positions at t + dt, half-step
// velocities) and writable force accumulators; it adds fluid forces to grains and may add a
// vertical force on the top wall (FluidStepContext::topWallForceZ), which the servo then feels.
//
// Results do not depend on the number of threads: every pair force is computed independently
// and each grain sums its pair forces in an order fixed by the pair list (tested).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "liqcrit/sim/contact_law.hpp"
#include "liqcrit/sim/contact_scales.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim {

// ContactScales and deriveScales: contact_scales.hpp (the description layer reads them too).

enum class Stage : int {
  kIntegratePositions,
  kUpdateNeighbours,
  kComputeContacts,
  kGatherForces,
  kFluidForces,
  kBodyForces,
  kIntegrateVelocities,
  kCount
};
const char* stageName(Stage stage);

struct StepProfile {
  std::array<double, static_cast<int>(Stage::kCount)> seconds{};  // wall time per stage
  std::uint64_t steps = 0;
  std::uint64_t neighbourRebuilds = 0;
};

// A non-owning view of the grain state for the fluid stage. Indices [0, freeCount) are free
// grains, then the bottom wall's grains, then the top wall's. Order changes when the neighbour
// list is rebuilt (grains are spatially sorted); `id` gives each grain's permanent number.
struct GrainView {
  std::size_t count = 0, freeCount = 0;
  const double* x = nullptr;  // m (x is not wrapped into [0, lx) between rebuilds)
  const double* z = nullptr;
  const double* vx = nullptr;  // m/s, half-step velocities during the fluid stage
  const double* vz = nullptr;
  const double* spin = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;  // kg/m (free grains; 0 for wall grains)
  const std::uint32_t* id = nullptr;
  double* fx = nullptr;  // N/m force accumulators; add to them
  double* fz = nullptr;
};

struct FluidStepContext {
  double time = 0.0, dt = 0.0;  // time at the end of this step, step length (s)
  double lx = 0.0;              // periodic length (m)
  double bottomZ = 0.0;         // bottom wall centre line (m)
  double topZ = 0.0;            // top wall centre line (m), at t + dt
  double topVz = 0.0;           // top wall vertical velocity (m/s), half step
  GrainView grains;
  double topWallForceZ = 0.0;  // out: vertical fluid force on the top wall (N/m), +z up
};

// The contact forces of the last step: pair k pushes grain i[k] with (fx[k], fz[k]) (N/m) and
// grain j[k] with the opposite; grain j sits at x[j] + shiftX[k] in grain i's periodic image.
// Grains in their current order, as in GrainView (x not wrapped). Pairs of the neighbour list
// that do not touch carry zero force.
struct ContactForcesView {
  std::size_t pairs = 0, grains = 0;
  const std::uint32_t* i = nullptr;
  const std::uint32_t* j = nullptr;
  const double* shiftX = nullptr;
  const double* fx = nullptr;
  const double* fz = nullptr;
  const double* x = nullptr;  // m
  const double* z = nullptr;
};

class RunFile;
class World;
class CheckpointWriter;
class CheckpointReader;

// The fluid stage's interface: the World calls addForces once per step; the app asks it what it
// is (describe), how its solves went (nonConvergedSolves) and to declare its run-file outputs
// (addOutputs). It sees the World only through FluidStepContext and the public accessors.
class FluidCoupling {
 public:
  virtual ~FluidCoupling() = default;
  virtual void addForces(FluidStepContext& context) = 0;
  // One line: what runs and why (for the run's summary).
  virtual std::string describe() const = 0;
  // Pressure solves that stopped short of their tolerance so far (none without a solver).
  virtual int nonConvergedSolves() const { return 0; }
  // Declares its variables in `file` and registers their writers at each series record and
  // frame (nothing by default).
  virtual void addOutputs(RunFile& /*file*/, const World& /*world*/) {}
  // Its whole state, for checkpoints (checkpoint.hpp): load() after construction for the same
  // scene and world restores it so that the run continues bit for bit.
  virtual void save(CheckpointWriter& out) const = 0;
  virtual void load(CheckpointReader& in) = 0;
};

enum class Phase {
  kCompaction,  // top wall held at x, vertical speed capped by shear.compaction_speed
  kShear,       // top wall moves at shear.velocity
};

struct WorldOptions {
  int threads = 1;       // OpenMP threads for the pair loop, gather and integration
  bool profile = false;  // time every stage
  // Loops with fewer items than this run on one thread (a parallel region costs about a
  // microsecond, and far more when the cores are shared with other work).
  std::size_t parallelMinItems = 1024;
};

// Instantaneous state of the layer (computed on request, not every step).
struct LayerDiagnostics {
  double wallHeight = 0.0;          // top minus bottom wall centre line (m)
  double porosity = 0.0;            // 1 - solid area fraction between the centre lines
  double kineticEnergy = 0.0;       // free grains, translation + rotation (J/m)
  double coordinationNumber = 0.0;  // contacts per free grain (wall contacts count)
  // Sum of m v_x over the free grains whose centre lies above the walls' mid-height (kg/s per
  // m of depth, as the masses are): the upper block's momentum. Its rate is the force that the
  // quasi-static balance of that block drops (docs/validation.md "Inertia").
  double upperMomentumX = 0.0;
};

// Forces on the top wall from the grains, averaged over the steps since the last take.
struct WallForceAverage {
  double shearForce = 0.0;   // -sum F_x on the top wall's grains (N/m): resists the shear
  double normalForce = 0.0;  // sum F_z on the top wall's grains (N/m): pushes it up
  std::uint64_t steps = 0;
};

// Per-grain state in id order, for snapshots.
struct GrainSnapshot {
  std::vector<double> x, z, vx, vz, spin, angle, radius, contactForce;  // x wrapped to [0, lx)
  std::vector<std::uint8_t> kind;                                       // GrainKind
};

class World {
 public:
  // `scene` must be valid (requireValid); `packing` gives grains and walls.
  World(const SceneDef& scene, const Packing& packing, WorldOptions options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void step();
  void setPhase(Phase phase);
  Phase phase() const;
  void setFluidCoupling(std::unique_ptr<FluidCoupling> fluid);

  double time() const;
  std::uint64_t stepCount() const;
  double timeStep() const;
  const ContactScales& scales() const;
  const SceneDef& scene() const;
  double lx() const;
  std::size_t grainCount() const;
  std::size_t freeGrainCount() const;

  LayerDiagnostics diagnostics() const;
  WallForceAverage takeWallForceAverage();
  GrainSnapshot snapshot() const;
  Packing packing() const;
  GrainView grains();
  ContactForcesView contactForces() const;
  // The fluid stage's view of the current state (what step() passes to addForces).
  FluidStepContext fluidContext();
  const StepProfile& profile() const;
  // Total energy terms for verification: kinetic (free grains) + the contact law's elastic
  // energy summed over touching pairs (energy(), contact_law.hpp) + gravitational potential +
  // the top wall's kinetic energy and the work of sigma_n on it (J/m).
  double totalMechanicalEnergy() const;
  // The whole engine state (grains in their current order, pair list with contact history,
  // walls, time, phase) for checkpoints; loadState() after constructing a World for the same
  // scene continues the run bit for bit (the fluid stage is saved separately).
  void saveState(CheckpointWriter& out) const;
  void loadState(CheckpointReader& in);
  // FNV-1a hash of positions, velocities and spins in id order (bit-exact determinism).
  std::uint64_t stateHash() const;

  struct State;                   // internal (src/world_state.hpp)
  State& state() { return *s_; }  // for the stage functions and white-box tests
  const State& state() const { return *s_; }

 private:
  std::unique_ptr<State> s_;
};

}  // namespace liqcrit::sim
