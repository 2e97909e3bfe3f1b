// The storage coefficient beta*Phi of the pressure equation
//
//   beta Phi dP/dt = div((k/eta) grad P) - div(u_s)                   (beta in 1/Pa)
//
// Which porosity is Phi? The grains are discs, so the model's own pore fraction is the 2D one
// (about 0.16-0.20 in a dense packing), but the disc packing stands for a 3D granular layer whose
// pore fraction is the 3D-equivalent Phi_3D (about 0.34-0.36, the same mapping that feeds
// Carman-Kozeny). The undrained stiffness 1/(beta Phi) differs by about 2x between the two.
// liqcrit's default is Phi_3D (fluid_options.hpp, FluidStorage::k3D): the compressed
// fluid volume is the pore volume of the 3D material the run represents, and one porosity then
// describes both storage and permeability. Porosity2D is kept for comparison and for the exact
// undrained formula P - P0 = -(1/beta) ln[Phi (1-Phi0) / (Phi0 (1-Phi))] with Phi = Phi_2D.
// Reference: docs/physics.md sections 1.3 (storage porosity) and 4.3.
#pragma once

#include "liqcrit/sim/fluid/fluid_options.hpp"

namespace liqcrit::sim::fluid {

// Phi entering beta*Phi, from the raw 2D solid fraction (clamped as in permeability.hpp).
double storagePorosity(const FluidOptions& options, double solid2D);

}  // namespace liqcrit::sim::fluid
