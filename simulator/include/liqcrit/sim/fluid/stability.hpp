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
};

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
