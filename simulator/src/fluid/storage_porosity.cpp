// Storage porosity Phi in beta*Phi (storage_porosity.hpp): Phi_2D = 1 - rho_2D, or the
// 3D-equivalent Phi_3D = 1 - 0.8574 rho_2D^(3/2), after clamping Phi_2D to
// [porosityMin, porosityMax]. Dimensionless. Reference: docs/physics.md section 1.3.
#include "liqcrit/sim/fluid/storage_porosity.hpp"

#include <algorithm>

#include "liqcrit/sim/fluid/permeability.hpp"

namespace liqcrit::sim::fluid {

double storagePorosity(const FluidOptions& options, double solid2D) {
  const double phi2 = std::clamp(1.0 - solid2D, options.porosityMin, options.porosityMax);
  if (options.storage == FluidStorage::k2D) return phi2;
  return porosity3DFromSolid2D(1.0 - phi2);
}

}  // namespace liqcrit::sim::fluid
