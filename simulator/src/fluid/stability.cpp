// Stability range of the coupled step (stability.hpp). The fluid-added stiffness of a grain in
// a sealed cell: moving a grain of area V by dz changes the cell's pore area by about V dz / dz_c
// and its pressure by that over beta Phi A; the force change on the grain is that pressure
// difference times V / ((1 - Phi) dz_c), so k_f ~ V^2 / (beta Phi (1 - Phi) A dz_c^2), N/m per
// metre. Reference: docs/physics.md section 5.1.
//
// The top wall on the top row of cells (the mode that grows first in the sheared drained layer,
// docs/work-precision.md "Stability edge"): a wall displacement delta changes the top row's
// pore area by lx delta, hence its pressure by dP = -delta / (beta Phi_s dz), and the fluid
// force on the wall, lx P, by -lx delta / (beta Phi_s dz). So the wall is a mass M (per metre
// of wall, kg/m^2) on a spring
//   k_w = 1 / (beta Phi_s dz)                                      (Pa/m)
// with Phi_s the storage porosity. The backward-Euler row relaxes by the factor g = 1 / (1 + r),
// r = dt / tau_top, tau_top = beta Phi_s eta dz^2 / k, between updates (flux through the face
// below only; a drained wall relieves more, so this is the conservative r). Velocity Verlet with
// the pressure of each step's positions gives the cubic
//   (z^2 - 2 z + 1)(z - g) + a g (z^2 - z) = 0,   a = dt^2 k_w / M,
// whose roots leave the unit circle first at z = -1, where a = 2 (1 + g) / g = 4 + 2 r. So
//   dt^2 k_w / M <= 4 + 2 dt / tau_top      <=>      dt <= (1/tau + sqrt(1/tau^2 + 4 w^2)) / w^2,
// w^2 = k_w / M (the undamped limit dt w <= 2). The wall is a row of touching discs
// (packing.cpp addWall), radius >= r_w, so M >= top_mass_scale rho_s pi r_w / 2.
#include "liqcrit/sim/fluid/stability.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"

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

double topWallMassBound(double density, double rWall, double massScale) {
  return massScale * density * std::numbers::pi * rWall / 2.0;
}

double wallFluidStiffness(const FluidOptions& options, double cellSize, double porosity) {
  return 1.0 / (options.compressibility * storagePorosity(options, 1.0 - porosity) * cellSize);
}

double wallCouplingLimit(const FluidOptions& options, double cellSize, double porosity,
                         double wallMass) {
  const double phiS = storagePorosity(options, 1.0 - porosity);
  const double k = cellPermeability(options, porosity);
  const double invTau =
      k / (options.compressibility * phiS * options.viscosity * cellSize * cellSize);
  const double w2 = wallFluidStiffness(options, cellSize, porosity) / wallMass;
  return (invTau + std::sqrt(invTau * invTau + 4.0 * w2)) / w2;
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
    if (check.wallMass > 0.0) {
      const double dtWall =
          wallCouplingLimit(options, check.cellSize, check.porosity, check.wallMass);
      if (check.dt > dtWall) {
        std::ostringstream w;
        w << "time step = " << check.dt << " s is above the top wall's fluid-coupling limit "
          << dtWall << " s (a wall of >= " << check.wallMass << " kg/m^2 on cells of "
          << check.cellSize << " m with fluid.compressibility = " << options.compressibility
          << " 1/Pa; raise the compressibility, fluid.grid_spacing or walls.top_mass_scale, or "
             "lower the time step)";
        throw InputError(w.str());
      }
      s << ", top wall limit " << dtWall << " s";
    }
  } else {
    s << "fluid coupling: not checked (no grain mass given)";
  }
  return s.str();
}

}  // namespace liqcrit::sim::fluid
