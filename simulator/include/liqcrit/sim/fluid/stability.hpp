// The range of parameters the coupled pore-fluid step is known to run stably, checked before a
// run starts (a refusal is an InputError naming the value and the limit).
//
// The implicit pressure step itself is unconditionally stable (pressure_step.hpp). What can fail:
//  - conditioning: the SPD matrix D + L has eigenvalues between min(beta Phi A / dt) and about
//    8 max(T); with ratio above 1e14 the direct solve loses all digits of the mean pressure;
//  - the explicit coupling to the grains: an undrained cell acts on a grain as a spring of
//    stiffness k_f ~ V^2 / (beta Phi (1 - Phi) A dz^2) (N/m per metre; notes/physics.md 5.1),
//    and explicit DEM integration needs dt < 2 sqrt(m / (k_contact + k_f)); refused when the
//    given DEM step is above 0.5 * 2 sqrt(m_min / k_f) (safety factor 0.5).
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

// Throws InputError if the coupling is outside the stable range; returns a one-line summary.
std::string checkStability(const FluidOptions& options, const CouplingCheck& check);

}  // namespace liqcrit::sim::fluid
