// Carman-Kozeny permeability on the 3D-equivalent porosity:
//   rho_3D = 0.8574 rho_2D^(3/2),  k = d^2 Phi_3D^3 / (180 (1 - Phi_3D)^2)   [m^2]
// Reference: Carman (1937); 2D -> 3D mapping of McNamara et al. (2000) / Vinningland et al.
// (2007); see permeability.hpp for the derivation of the prefactor and the clamps.
#include "liqcrit/sim/fluid/permeability.hpp"

#include <algorithm>
#include <cmath>

namespace liqcrit::sim::fluid {

double porosity3DFromSolid2D(double solid2D) {
  const double rho = std::clamp(solid2D, 0.0, 1.0);
  return 1.0 - kSolid2DTo3DPrefactor * rho * std::sqrt(rho);
}

double cellPermeability(const FluidOptions& options, double porosity2D) {
  const PermeabilityOptions& o = options.permeability;
  if (o.model == PermeabilityModel::kImposed) return o.imposed;
  const double phi2 = std::clamp(porosity2D, options.porosityMin, options.porosityMax);
  const double phi3 = porosity3DFromSolid2D(1.0 - phi2);
  const double k = o.grainDiameter * o.grainDiameter * phi3 * phi3 * phi3 /
                   (o.kozenyConstant * (1.0 - phi3) * (1.0 - phi3));
  return std::clamp(k, o.minimum, o.maximum);
}

void computePermeability(const FluidOptions& options, const std::vector<double>& solidFraction,
                         std::vector<double>& k) {
  k.resize(solidFraction.size());
  for (std::size_t c = 0; c < k.size(); ++c)
    k[c] = cellPermeability(options, 1.0 - solidFraction[c]);
}

}  // namespace liqcrit::sim::fluid
