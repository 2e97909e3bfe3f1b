// Lumped undrained pressure: dP/dt = -(1/(beta Phi)) (1/A) dA/dt, exact per step for
// Phi = Phi_2D: P^{n+1} = P^n - (1/beta) ln(A_pore^{n+1} / A_pore^n) (lumped_pressure.hpp).
// Units: Pa. Reference: docs/physics.md section 4.3.
#include "liqcrit/sim/fluid/lumped_pressure.hpp"

#include <algorithm>
#include <cmath>

#include "liqcrit/sim/fluid/storage_porosity.hpp"

namespace liqcrit::sim::fluid {

LumpedPressureModel::LumpedPressureModel(const FluidOptions& options, const FluidGrid& outputGrid,
                                         const GrainsView& grains)
    : options_(options), grid_(outputGrid), solidArea_(solidArea(grains)) {}

void LumpedPressureModel::advance(const GrainsView& grains, const WallsState& walls, double dt) {
  (void)dt;
  solidArea_ = solidArea(grains);
  const double area0 = grid_.lx * grid_.height();
  const double area1 = grid_.lx * (walls.zTop - walls.zBottom);
  grid_.zBottom = walls.zBottom;
  grid_.zTop = walls.zTop;
  if (area1 == area0) return;
  const double beta = options_.compressibility;
  if (options_.storage == FluidStorage::k2D) {
    pressure_ -= std::log((area1 - solidArea_) / (area0 - solidArea_)) / beta;
  } else {
    // Mean of Phi_3D over the deposited cells (as the grid model's sum of beta Phi_c A_c):
    // Phi_3D is non-linear in the local solid fraction, so Phi_3D of the mean solid fraction
    // would differ from it in a heterogeneous packing. Re-deposited only when the area has
    // changed by more than coefficientTolerance / 3 since (Phi_3D moves about 3x faster than
    // the area), which keeps the stale storage within the tolerance and the step O(1).
    if (!(phi3DArea_ > 0.0) ||
        std::abs(area1 - phi3DArea_) > options_.coefficientTolerance / 3.0 * phi3DArea_) {
      depositSolid(grid_, grains, solid_);
      phi3D_ = 0.0;
      for (double rho : solid_.solidFraction) phi3D_ += storagePorosity(options_, rho);
      phi3D_ /= static_cast<double>(solid_.solidFraction.size());
      phi3DArea_ = area1;
    }
    const double phi = phi3D_;
    pressure_ -= std::log(area1 / area0) / (beta * phi);
  }
  if (options_.cavitation) {
    // The one-cell obstacle problem (cavitation.hpp): Q = P - S follows the law above, the
    // floor holds P, and the deficit S (the vapour, in Pa of liquid strain) is filled first.
    const double q = pressure_ - deficit_;
    pressure_ = std::max(q, options_.cavitationFloor());
    deficit_ = pressure_ - q;
  }
}

double LumpedPressureModel::vapourArea() const {
  const double phi = options_.storage == FluidStorage::k2D ? porosity2D() : phi3D_;
  return deficit_ * options_.compressibility * phi * grid_.lx * grid_.height();
}

void LumpedPressureModel::pressureMap(std::vector<double>& out) const {
  out.assign(grid_.cells(), pressure_);
}

void LumpedPressureModel::porosityMap(const GrainsView& grains, std::vector<double>& out) const {
  SolidFields solid;
  depositSolid(grid_, grains, solid);
  out.resize(solid.solidFraction.size());
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = 1.0 - solid.solidFraction[c];
}

}  // namespace liqcrit::sim::fluid
