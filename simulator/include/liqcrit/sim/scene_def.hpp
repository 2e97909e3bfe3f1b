// SceneDef: the plain description of a simulator run (docs/simulator.md "Scenes"), with documented
// defaults. A SceneDef is filled from an INI scene (parseScene), checked once by validate(), and
// only then turned into a World. Every field maps to one INI key `section.key` (the key is given
// in the comment); `seed` has no section.
//
// Units: SI. The model is two-dimensional: grains are discs of unit depth, so masses are per
// metre of depth (kg/m), forces per metre (N/m), stiffnesses per metre (N/m^2). See
// docs/simulator.md "Grains, units and masses" for why (the 2D pore-fluid coupling needs 2D
// volumes).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/coarse_grain.hpp"

namespace liqcrit::sim {

// How values of the Gaussian that fall outside [diameter_min, diameter_max] are treated.
enum class SizeClip {
  kRedraw,  // `redraw`: draw again (a truncated Gaussian; the default)
  kClamp,   // `clamp`: set to the nearest bound (with sd = mean this piles 84% onto the bounds)
};

struct GrainsDef {
  /// grains.columns: Lx = columns * diameter_mean (m); the paper's layer is 70 grains long.
  int columns = 70;
  /// grains.rows: free grains = columns * rows; the paper's layer is 24 grains thick.
  int rows = 24;
  /// grains.diameter_mean, grains.diameter_sd (m): the Gaussian the diameters are drawn from.
  /// The paper gives these as diameters (mean 1 mm, sd 1 mm); read as radii, they would not fit
  /// the paper's 24 x 70 grains into its ~24 mm x 70 mm layer.
  double diameter_mean = 1e-3;
  double diameter_sd = 1e-3;
  /// grains.diameter_min, grains.diameter_max (m): clip bounds.
  double diameter_min = 0.8e-3;
  double diameter_max = 1.2e-3;
  /// grains.size_clip: redraw | clamp.
  SizeClip size_clip = SizeClip::kRedraw;
  /// grains.density (kg/m^3): quartz.
  double density = 2650.0;
  /// grains.gravity (m/s^2, acting towards -z); 0 in the paper's runs.
  double gravity = 0.0;
  /// grains.initial_spacing: loose packing lattice pitch in units of diameter_max.
  double initial_spacing = 1.1;
  /// grains.initial_speed (m/s): scale of random initial velocities (breaks lattice order).
  double initial_speed = 0.1;
  /// grains.packing: start from this prepared packing file instead of generating and
  /// compacting one (empty: generate). Read by the app, not by the engine.
  std::string packing;
};

struct ContactDef {
  /// contact.law: the pair law, one of the registered laws (contact_laws.hpp): linear (spring-
  /// dashpot, contact/linear_spring_dashpot.hpp; with rolling_friction > 0 the rolling law) |
  /// hertz (Hertz-Tsuji, contact/hertz_tsuji.hpp).
  std::string law = "linear";
  /// contact.stiffness_number: kappa = k_n / (sigma_n d), d = diameter_mean, k_n the stiffness of
  /// a slice of depth d (N/m). Per unit depth: k_n' = kappa * sigma_n (N/m^2). Typical overlap
  /// is about d / kappa.
  double stiffness_number = 100.0;
  /// contact.stiffness_ratio: k_t / k_n.
  double stiffness_ratio = 2.0 / 7.0;
  /// contact.friction: Coulomb coefficient mu_p.
  double friction = 0.5;
  /// contact.rolling_friction: rolling-resistance coefficient mu_r (0: none), the usual stand-in
  /// for grain angularity in 2D; range [0, 0.4]. See contact/rolling_resistance.hpp.
  double rolling_friction = 0.0;
  /// contact.restitution: normal restitution coefficient e of a binary collision with the force
  /// law as implemented (clamped at zero); sets the damping ratio. Range [0.21, 1].
  double restitution = 0.5;
  /// contact.tangential_damping_ratio: gamma_t / gamma_n.
  double tangential_damping_ratio = 0.5;
  /// contact.steps_per_contact: time step = t_c / steps_per_contact, with t_c the duration of a
  /// collision of two of the lightest grains.
  double steps_per_contact = 20.0;
  /// contact.time_step (s): explicit time step; 0 means automatic (from steps_per_contact).
  double time_step = 0.0;
  /// contact.skin: Verlet skin in units of diameter_mean.
  double skin = 0.1;
};

// The walls are one row of glued grains each, centres on the wall's centre line, side by side
// around the period with a small overlap (so no free grain slips between them). Their roughness
// is the size of the glued grains: drawn like the free grains (the default, bumps about as high
// as the spread of the free sizes), or all of one diameter, which gives bumps and valleys of that
// size and ties the free grains next to the wall to it (docs/simulator.md "Walls").
struct WallsDef {
  /// walls.top_mass_scale: top wall mass = scale * total mass of its glued grains.
  double top_mass_scale = 1.0;
  /// walls.grain_diameter (m): diameter of every glued grain; 0 draws them from the free grains'
  /// distribution. Range: 0, or [grains.diameter_min, 10 grains.diameter_max] and at most a
  /// third of the period.
  double grain_diameter = 0.0;
  /// walls.friction: Coulomb friction coefficient of the contacts between a free grain and a
  /// glued one (the contact law's per-pair mu); unset (the default, or the value `contact`)
  /// takes contact.friction. Range [0, 10].
  std::optional<double> friction;
};

struct ShearDef {
  /// shear.normal_stress (Pa): sigma_n applied on the top wall.
  double normal_stress = 2.4e6;
  /// shear.velocity (m/s): imposed horizontal velocity of the top wall.
  double velocity = 0.76;
  /// shear.duration (s): shear time after preparation.
  double duration = 0.5;
  /// shear.compaction_window (s), shear.compaction_tolerance: compaction ends when the porosity
  /// changed by less than the tolerance over the last window (and at least two windows ran).
  double compaction_window = 1e-3;
  double compaction_tolerance = 1e-4;
  /// shear.compaction_max_time (s): give up settling after this long (the run goes on, warned).
  double compaction_max_time = 0.2;
  /// shear.compaction_speed (m/s): cap on the top wall's speed while compacting.
  double compaction_speed = 1.0;
};

enum class FluidModel { kNone, kLumped, kGrid, kAuto };
enum class FluidBoundary { kDrained, kUndrained };
enum class FluidStorage { k2D, k3D };
enum class FluidSolver { kAuto, kDirect, kDirectReuse, kCg, kFftPcg };

// Pore-fluid keys. Parsed and stored here; used by the fluid stage (simulator/src/fluid/).
struct FluidDef {
  /// fluid.model: none | lumped | grid | auto.
  FluidModel model = FluidModel::kNone;
  /// fluid.boundary: drained | undrained.
  FluidBoundary boundary = FluidBoundary::kUndrained;
  /// fluid.permeability: m^2, or `carman-kozeny` (then permeability_carman_kozeny is true).
  bool permeability_carman_kozeny = true;
  double permeability = 0.0;
  /// fluid.viscosity (Pa s), fluid.compressibility (1/Pa): water.
  double viscosity = 1e-3;
  double compressibility = 4.5e-10;
  /// fluid.grid_spacing (m): pressure grid cell, about two grain diameters.
  double grid_spacing = 2e-3;
  /// fluid.storage_porosity: 2d | 3d, the porosity in beta*Phi (docs/fluid.md; 3d: the
  /// 3D-equivalent porosity of the Carman-Kozeny mapping).
  FluidStorage storage_porosity = FluidStorage::k3D;
  /// fluid.kozeny_constant: C in k = d^2 Phi^3 / (C (1 - Phi)^2), d = grains.diameter_mean.
  double kozeny_constant = 180.0;
  /// fluid.lumped_ratio_max: fluid.model = auto runs the lumped model for a sealed layer when
  /// tau_1 / dt is at most this (tau_1 the decay time of the slowest pressure mode).
  double lumped_ratio_max = 1.0;
  /// fluid.solver: auto | direct | direct-reuse | cg | fft-pcg (pressure linear solver).
  FluidSolver solver = FluidSolver::kAuto;
  /// fluid.substeps: advance the fluid every this many DEM steps (0: automatic).
  int substeps = 0;
  /// fluid.coefficient_tolerance: relative change of k, beta Phi, dz or dt before the pressure
  /// matrix is refreshed and refactorised (0: every fluid step).
  double coefficient_tolerance = 1e-3;
  /// fluid.ambient_pressure (Pa, absolute): the pressure at which the scene's P = 0, i.e. the
  /// drained walls' reservoir and the saturation pressure (P is a gauge pressure about it).
  /// Default one standard atmosphere (docs/fluid.md "Suction and cavitation").
  double ambient_pressure = 101325.0;
  /// fluid.cavitation: off | on. On: P >= fluid.cavitation_pressure - fluid.ambient_pressure in
  /// every cell (simulator/src/fluid/cavitation.cpp); off: no floor (the run file still reports
  /// the share of cells below it).
  bool cavitation = false;
  /// fluid.cavitation_pressure (Pa, absolute): the floor; default the vapour pressure of water
  /// at 20 C.
  double cavitation_pressure = 2339.0;
};

// The liquefaction criteria evaluated inside the run, on the fluid's pressure map (only with a
// fluid): the layer mean, the maximum, the best plane and the best surface of slope K, written
// to the time series at every record and as their maximum over the evaluations since the last
// record, so that no episode between records is lost (docs/simulator.md "Run file").
struct CriterionDef {
  /// criterion.interval: evaluate every this many fluid steps (0: only at the records).
  int interval = 10;
  /// criterion.slope: K of the best surface (rows per column), as `analyze --slope`.
  int slope = 1;
  /// criterion.coarse_grain: none | model | LENGTH (m, or "4 mm"): the map is coarse-grained in
  /// z before the criteria read it, as `analyze --coarse-grain` (liqcrit/coarse_grain.hpp).
  CoarseGrain coarse_grain;
  /// criterion.contact_surface: write the contact network's weakest surface at every record
  /// (contact_weakest_normal, its rows and its low; simulator/src/output/contact_surface.hpp).
  bool contact_surface = true;
  /// criterion.contact_interval: also search it every this many fluid steps between the
  /// records, for contact_weakest_normal_low (0: only at the records; about 0.1 ms a search on
  /// the drained scene's grid, against about 20 ms of steps between two records).
  int contact_interval = 0;
};

struct OutputDef {
  /// output.series_interval (s): time between time-series records.
  double series_interval = 1e-4;
  /// output.frame_interval (s): time between frames: grain snapshots and, with a fluid, the
  /// pressure and porosity maps (0: none).
  double frame_interval = 5e-3;
  /// output.grain_snapshots: write the grains at every frame (false: frames hold only the fluid
  /// maps, about 1 KB a frame instead of about 60 KB, for runs with frames every 1e-4 s).
  bool grain_snapshots = true;
  /// output.packing: save the prepared (compacted) packing to this file (empty: do not).
  std::string packing;
};

struct LimitsDef {
  /// limits.max_steps: refuse scenes whose compaction plus shear would take more time steps
  /// (estimated before anything is allocated). Raise it for long runs on purpose.
  double max_steps = 1e9;
  /// limits.max_memory (bytes): refuse scenes whose grains, neighbour cells and fluid grid are
  /// estimated to need more (0: half of this machine's physical memory).
  double max_memory = 0.0;
};

struct SceneDef {
  /// seed: the run's random seed (liqcrit::Rng streams: radii, positions, velocities, walls).
  std::uint64_t seed = 1;
  GrainsDef grains;
  ContactDef contact;
  WallsDef walls;
  ShearDef shear;
  FluidDef fluid;
  CriterionDef criterion;
  OutputDef output;
  LimitsDef limits;
};

// What a scene will cost, estimated before anything is allocated (validate() refuses a scene
// above its limits).
struct SceneCost {
  double steps = 0.0;        // compaction_max_time + duration, over the time step
  double memoryBytes = 0.0;  // grains, neighbour cell list, fluid grid
  double grains = 0.0;       // free + wall grains
  double timeStep = 0.0;     // s
};
// Requires the scene's individual values to be valid (validate() calls it only then).
SceneCost estimateCost(const SceneDef& scene);
// This machine's physical memory (bytes).
double physicalMemory();

// Every problem with the scene, as one message each naming the key and value. Empty: valid.
std::vector<std::string> validate(const SceneDef& scene);

// Throws liqcrit::InputError listing every problem (prefixed with `source`) unless valid.
void requireValid(const SceneDef& scene, const std::string& source);

// Parses an INI scene (Boost.Program_options config syntax) and applies `overrides`, each
// "section.key=value" as given to `--set`. Unknown keys, bad values and duplicate keys are
// appended to `problems` (keys with bad values keep their defaults). Does not validate.
SceneDef parseScene(const std::string& text, const std::vector<std::string>& overrides,
                    std::vector<std::string>& problems);

// parseScene + validate: throws one liqcrit::InputError naming `source` with every problem.
SceneDef loadScene(const std::string& text, const std::vector<std::string>& overrides,
                   const std::string& source);

// The resolved scene as INI text (every key, in sections); parseScene(formatScene(s)) == s.
std::string formatScene(const SceneDef& scene);

// All keys, in the order formatScene writes them (for --help and tests).
std::vector<std::string> sceneKeys();

// The problem for an INI file's line that is neither "key = value" nor "[section]" (what
// Boost.Program_options' invalid_config_file_syntax carries in tokens()): "syntax: line N is not
// 'key = value' or '[section]'", N the first line of `text` equal to it, trimmed ("?" if none).
// By its line number, never its text: the file may not be an INI file at all, and its content is
// not to be echoed. Scene and study files use it alike.
std::string iniSyntaxProblem(const std::string& text, const std::string& invalidLine);

// The problem for any other Boost.Program_options error while reading an INI file. Never the
// error's what(): Boost 1.74 substitutes the file's own text into that message, and a line that
// holds one of its placeholders (such as "%invalid_line%") makes the substitution loop forever.
std::string iniFormatProblem();

}  // namespace liqcrit::sim
