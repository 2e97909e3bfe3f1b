// I = |gamma_dot| d sqrt(rho_s / sigma_n) (liqcrit/sim/inertial_number.hpp: units, references).
#include "liqcrit/sim/inertial_number.hpp"

#include <cmath>

namespace liqcrit::sim {

double inertialNumber(double shearRate, double diameter, double density, double normalStress) {
  return std::abs(shearRate) * diameter * std::sqrt(density / normalStress);
}

}  // namespace liqcrit::sim
