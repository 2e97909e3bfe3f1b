// The range of parameters the coupled pore-fluid step is known to run stably, checked before a
// run starts (a refusal is an InputError naming the value and the limit).
//
// The implicit pressure step itself is unconditionally stable (pressure_step.hpp). What can fail:
//  - conditioning: the SPD matrix D + L has eigenvalues between min(beta Phi A / dt) and about
//    8 max(T); with ratio above 1e14 the direct solve loses all digits of the mean pressure;
//  - the explicit coupling to the grains: an undrained cell acts on a grain as a spring of
//    stiffness k_f ~ V^2 / (beta Phi (1 - Phi) A dz^2) (N/m per metre; docs/physics.md 5.1),
//    relieved within the step by diffusion out of the cell: backward Euler responds to a
//    displacement with the factor 1 / (1 + 4 dt / tau_cell), tau_cell = beta Phi eta dz^2 / k,
//    so k_eff = k_f / (1 + 4 dt / tau_cell). Explicit DEM integration needs
//    dt < 2 sqrt(m / (k_contact + k_eff)); refused when dt > sqrt(m_min / k_eff) (safety factor
//    0.5 on 2 sqrt(m / k)). The stability stress test (docs/fluid.md) checks this boundary.
//  - the top wall on the top row of cells, the mode that fails first in the sheared layer
//    (docs/work-precision.md "Stability edge"): the wall of mass M per metre of wall, moved by
//    delta, changes the top row's pressure by -delta / (beta Phi_s dz) and its fluid force by
//    lx times that, so k_w = 1 / (beta Phi_s dz) per metre of wall. With the row's implicit
//    relief r = dt / tau_top (flux through the face below; tau_top = beta Phi_s eta dz^2 / k),
//    velocity Verlet with this held-pressure coupling is stable while
//    dt^2 k_w / M <= 4 + 2 r (the period-2 root of the step's cubic). M is bounded below by the
//    scene: a wall of touching discs of radius >= r_w has M >= top_mass_scale rho_s pi r_w / 2.
#pragma once

#include <string>

#include "liqcrit/sim/fluid/fluid_options.hpp"

namespace liqcrit::sim::fluid {

struct CouplingCheck {
  double dt = 0.0;              // DEM time step, s
  double minGrainMass = 0.0;    // kg per metre (0: not checked)
  double minGrainRadius = 0.0;  // m
  double cellSize = 0.0;        // m
  double porosity = 0.2;        // 2D porosity at which to evaluate
  double wallMass = 0.0;        // lower bound of the top wall's mass, kg per metre of wall
                                // length per metre of depth (0: the wall mode not checked)
};

// Lower bound of the top wall's mass per metre of wall length (kg/m^2), M >= s rho_s pi r_w / 2,
// for a wall of touching discs of radius >= rWall, density rho_s and mass scale s.
double topWallMassBound(double density, double rWall, double massScale);

// Fluid stiffness of the top wall on the top row of sealed cells, k_w = 1 / (beta Phi_s dz)
// (Pa per metre of wall displacement; N/m per metre of wall length per metre of depth).
double wallFluidStiffness(const FluidOptions& options, double cellSize, double porosity);

// The largest step dt with dt^2 k_w / M <= 4 + 2 dt / tau_top (see above), s.
double wallCouplingLimit(const FluidOptions& options, double cellSize, double porosity,
                         double wallMass);

// Fluid-added stiffness of the grain-in-a-sealed-cell mode, N/m per metre.
double fluidGrainStiffness(const FluidOptions& options, double grainRadius, double cellSize,
                           double porosity);

// k_f reduced by the diffusion relief within one step dt (see above).
double effectiveFluidGrainStiffness(const FluidOptions& options, double grainRadius,
                                    double cellSize, double porosity, double dt);

// Throws InputError if the coupling is outside the stable range; returns a one-line summary.
// `options` must be valid (FluidOptions::problems() empty): a scene's are checked once, by its
// validation (scene_fluid.hpp), and not again here.
std::string checkStability(const FluidOptions& options, const CouplingCheck& check);

}  // namespace liqcrit::sim::fluid
