// Permeability of a cell: Carman-Kozeny on the 3D-equivalent porosity, or imposed.
//
//   rho_3D = (2 / sqrt(pi sqrt 3)) rho_2D^(3/2) ~= 0.8574 rho_2D^(3/2)      (2D -> 3D mapping)
//   Phi_3D = 1 - rho_3D
//   k      = d^2 Phi_3D^3 / (C (1 - Phi_3D)^2)                             m^2, C = 180
//
// The mapping prefactor sends 2D hexagonal packing (pi / (2 sqrt 3) = 0.9069) exactly onto 3D
// FCC (pi / (3 sqrt 2) = 0.7405) and 2D random close packing (0.82-0.84) onto 3D random close
// packing (0.64-0.66); the exponent 3/2 follows from rho ~ (r/a)^dim. Sources: McNamara,
// Flekkoy & Maloy (2000); Vinningland et al. (2007); Goren et al. (2011, eq. 24);
// docs/physics.md section 1.3. The 2D porosity is clamped to [porosityMin, porosityMax] first,
// then k to [minimum, maximum] (fluid_options.hpp).
#pragma once

#include <vector>

#include "liqcrit/sim/fluid/fluid_options.hpp"

namespace liqcrit::sim::fluid {

inline constexpr double kSolid2DTo3DPrefactor = 0.8573827581049918;  // 2 / sqrt(pi sqrt(3))

// Phi_3D from the 2D solid fraction rho_2D in [0, 1].
double porosity3DFromSolid2D(double solid2D);

// k of one cell from its 2D porosity, with the clamps of `options` applied.
double cellPermeability(const FluidOptions& options, double porosity2D);

// k for every cell from the raw 2D solid fractions.
void computePermeability(const FluidOptions& options, const std::vector<double>& solidFraction,
                         std::vector<double>& k);

}  // namespace liqcrit::sim::fluid
