// Stability range of the coupled step (stability.hpp). The fluid-added stiffness of a grain in
// a sealed cell: moving a grain of area V by dz changes the cell's pore area by about V dz / dz_c
// and its pressure by that over beta Phi A; the force change on the grain is that pressure
// difference times V / ((1 - Phi) dz_c), so k_f ~ V^2 / (beta Phi (1 - Phi) A dz_c^2), N/m per
// metre. Reference: docs/physics.md section 5.1.
#include "liqcrit/sim/fluid/stability.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"

namespace liqcrit::sim::fluid {

double fluidGrainStiffness(const FluidOptions& options, double grainRadius, double cellSize,
                           double porosity) {
  const double v = std::numbers::pi * grainRadius * grainRadius;
  const double a = cellSize * cellSize;
  return v * v / (options.compressibility * porosity * (1.0 - porosity) * a * cellSize * cellSize);
}

double effectiveFluidGrainStiffness(const FluidOptions& options, double grainRadius,
                                    double cellSize, double porosity, double dt) {
  const double k = cellPermeability(options, porosity);
  const double tauCell =
      options.compressibility * porosity * options.viscosity * cellSize * cellSize / k;
  return fluidGrainStiffness(options, grainRadius, cellSize, porosity) / (1.0 + 4.0 * dt / tauCell);
}

std::string checkStability(const FluidOptions& options, const CouplingCheck& check) {
  std::ostringstream s;
  if (!(check.dt > 0.0 && std::isfinite(check.dt))) {
    s << "time step = " << check.dt << " s: must be positive";
    throw InputError(s.str());
  }
  if (check.minGrainMass > 0.0 && check.minGrainRadius > 0.0 && check.cellSize > 0.0) {
    const double kf = effectiveFluidGrainStiffness(options, check.minGrainRadius, check.cellSize,
                                                   check.porosity, check.dt);
    const double dtMax = 0.5 * 2.0 * std::sqrt(check.minGrainMass / kf);
    if (check.dt > dtMax) {
      s << "time step = " << check.dt << " s is above the fluid-coupling limit " << dtMax
        << " s (fluid.compressibility = " << options.compressibility << " 1/Pa stiffens a grain by "
        << kf << " N/m; raise the compressibility or lower the time step)";
      throw InputError(s.str());
    }
    s << "fluid coupling: dt = " << check.dt << " s <= limit " << dtMax << " s";
  } else {
    s << "fluid coupling: not checked (no grain mass given)";
  }
  return s.str();
}

}  // namespace liqcrit::sim::fluid
