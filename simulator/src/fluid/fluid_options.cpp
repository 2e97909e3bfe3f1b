// FluidOptions::validate(): every problem in one InputError, each naming its scene key.
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/fluid_options.hpp"

namespace liqcrit::sim::fluid {

std::string toString(FluidModel m) {
  switch (m) {
    case FluidModel::kNone:
      return "none";
    case FluidModel::kLumped:
      return "lumped";
    case FluidModel::kGrid:
      return "grid";
    case FluidModel::kAuto:
      return "auto";
  }
  return "?";
}

std::string toString(FluidBoundary b) {
  return b == FluidBoundary::kDrained ? "drained" : "undrained";
}

namespace {

// The range the stability stress test covers (docs/fluid.md); outside it a run is refused.
constexpr double kPermeabilityLow = 1e-20, kPermeabilityHigh = 1e-5;
constexpr double kCompressibilityLow = 1e-13, kCompressibilityHigh = 1e-6;

// `key` is the full name: a scene key ("fluid.grid_spacing", "grains.diameter_mean") or, for
// options a scene cannot set, "fluid option <name>".
void requireRange(std::vector<std::string>& problems, const char* key, double v, double lo,
                  double hi, const char* why) {
  if (!(std::isfinite(v) && v >= lo && v <= hi)) {
    std::ostringstream s;
    s << std::setprecision(6) << key << " = " << v << ": must be in [" << lo << ", " << hi << "] ("
      << why << ")";
    problems.push_back(s.str());
  }
}

}  // namespace

std::vector<std::string> FluidOptions::problems() const {
  std::vector<std::string> problems;
  if (model == FluidModel::kNone) return problems;
  requireRange(problems, "fluid.compressibility", compressibility, kCompressibilityLow,
               kCompressibilityHigh, "1/Pa, tested stable range");
  requireRange(problems, "fluid.viscosity", viscosity, 1e-7, 1e3, "Pa s");
  const PermeabilityOptions& k = permeability;
  if (k.model == PermeabilityModel::kImposed) {
    requireRange(problems, "fluid.permeability", k.imposed, kPermeabilityLow, kPermeabilityHigh,
                 "m^2, tested stable range");
  } else {
    requireRange(problems, "grains.diameter_mean", k.grainDiameter, 1e-7, 1.0,
                 "m, the Carman-Kozeny grain size");
    requireRange(problems, "fluid.kozeny_constant", k.kozenyConstant, 1e-3, 1e6, "dimensionless");
  }
  requireRange(problems, "fluid option permeability_min", k.minimum, kPermeabilityLow,
               kPermeabilityHigh, "m^2");
  requireRange(problems, "fluid option permeability_max", k.maximum, kPermeabilityLow,
               kPermeabilityHigh, "m^2");
  if (k.minimum > k.maximum)
    problems.push_back("fluid option permeability_min > fluid option permeability_max");
  requireRange(problems, "fluid option porosity_min", porosityMin, 1e-3, 0.999,
               "2D porosity clamp");
  requireRange(problems, "fluid option porosity_max", porosityMax, 1e-3, 0.999,
               "2D porosity clamp");
  if (porosityMin >= porosityMax)
    problems.push_back("fluid option porosity_min >= fluid option porosity_max");
  requireRange(problems, "fluid.grid_spacing", cellSize, 1e-7, 10.0, "m");
  requireRange(problems, "fluid option solver_tolerance", cgRelTolerance, 1e-16, 1e-2,
               "relative residual");
  requireRange(problems, "fluid.coefficient_tolerance", coefficientTolerance, 0.0, 0.1,
               "relative change before the matrix is refreshed");
  if (substeps < 0 || substeps > 1000)
    problems.push_back("fluid.substeps = " + std::to_string(substeps) +
                       ": must be in [0, 1000] (0 = automatic)");
  if (cgMaxIterations < 1) problems.push_back("fluid option solver_max_iterations must be >= 1");
  requireRange(problems, "fluid.lumped_ratio_max", lumpedRatioMax, 0.0, 1e6, "dimensionless");
  if (!std::isfinite(bottomPressure) || !std::isfinite(topPressure))
    problems.push_back("fluid option bottom_pressure / top_pressure must be finite");
  // Absolute pressures: the floor must lie below P = 0 (the saturation state and the drained
  // walls' value), and a negative cavitation pressure is a tensile strength of the water.
  requireRange(problems, "fluid.ambient_pressure", ambientPressure, 1.0, 1e9, "Pa, absolute");
  requireRange(problems, "fluid.cavitation_pressure", cavitationPressure, -1e9, 1e9,
               "Pa, absolute; negative: the water's tensile strength");
  if (std::isfinite(ambientPressure) && std::isfinite(cavitationPressure) &&
      cavitationPressure >= ambientPressure) {
    std::ostringstream s;
    s << std::setprecision(6) << "fluid.cavitation_pressure = " << cavitationPressure
      << ": must be below fluid.ambient_pressure = " << ambientPressure
      << " (P = 0, the saturation state, would already be below the floor)";
    problems.push_back(s.str());
  }
  if (model == FluidModel::kLumped &&
      (bottom == FluidBoundary::kDrained || top == FluidBoundary::kDrained))
    problems.push_back(
        "fluid.model = lumped needs fluid.boundary = undrained (a drained wall makes P "
        "non-uniform)");
  return problems;
}

void FluidOptions::validate() const {
  const std::vector<std::string> bad = problems();
  if (bad.empty()) return;
  std::string msg = "invalid fluid options: " + bad.front();
  for (std::size_t i = 1; i < bad.size(); ++i) msg += "; " + bad[i];
  throw InputError(msg);
}

}  // namespace liqcrit::sim::fluid
