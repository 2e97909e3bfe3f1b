// The lumped (uniform) pore-pressure model for sealed layers in which pressure diffuses much
// faster than it is generated.
//
// Integrating beta Phi dP/dt = div((k/eta) grad P) - div(u_s) over a sealed domain of area A
// (no flux through either wall) with P uniform gives, because sum_c s_c A_c = dA/dt and the
// grains are incompressible (dA_pore/dt = dA/dt):
//
//   dP/dt = -(1 / (beta Phi)) (1/A) dA/dt,         Phi the mean storage porosity.
//
// With Phi = Phi_2D = A_pore / A this is dP = -(1/beta) dA_pore / A_pore, integrated exactly per
// step: P^{n+1} = P^n - (1/beta) ln(A_pore^{n+1} / A_pore^n), which equals the undrained
// compaction law P - P0 = -(1/beta) ln[Phi (1 - Phi0) / (Phi0 (1 - Phi))]. With Phi = Phi_3D
// (the default, storage_porosity.hpp) the step uses the cell mean of Phi_3D at the end of the
// step (first order in dt, as the grid model): P^{n+1} = P^n - ln(A^{n+1} / A^n) / (beta Phi_3D).
// Units: Pa. The fluid force on grains is zero (grad P = 0); the top wall feels +lx P. Reference:
// docs/physics.md sections 1.1, 4.3.
#pragma once

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/pore_pressure_model.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"

namespace liqcrit::sim::fluid {

class LumpedPressureModel final : public PorePressureModel {
 public:
  LumpedPressureModel(const FluidOptions& options, const FluidGrid& outputGrid,
                      const GrainsView& grains);

  FluidModel kind() const override { return FluidModel::kLumped; }
  void advance(const GrainsView& grains, const WallsState& walls, double dt) override;
  void addGrainForces(const GrainsView&, GrainForcesOut) const override {}
  void addGrainForcesAtDeposit(const GrainsView&, std::size_t, std::size_t,
                               GrainForcesOut) const override {}  // grad P = 0
  double topWallForce() const override { return grid_.lx * pressure_; }
  double meanPressure() const override { return pressure_; }
  double maxPressure() const override { return pressure_; }
  double minPressure() const override { return pressure_; }
  // The vapour area of the cavitation floor: S beta Phi A (cavitation.hpp).
  double vapourArea() const override;
  const FluidGrid& grid() const override { return grid_; }
  void pressureMap(std::vector<double>& out) const override;
  void porosityMap(const GrainsView& grains, std::vector<double>& out) const override;

  void save(CheckpointWriter& out) const override {
    out.put("lumped_grid", grid_);
    out.put("lumped_phi3d", phi3D_);
    out.put("lumped_phi3d_area", phi3DArea_);
    out.put("lumped_solid_area", solidArea_);
    out.put("lumped_pressure", pressure_);
    if (options_.cavitation) out.put("lumped_deficit", deficit_);
  }
  void load(CheckpointReader& in) override {
    const FluidGrid built = grid_;  // the scene's grid: the checkpoint must have it
    in.get("lumped_grid", grid_);
    if (!sameGridShape(grid_, built))
      throw InputError("checkpoint " + in.path() + ": lumped_grid: not the scene's fluid grid");
    in.get("lumped_phi3d", phi3D_);
    in.get("lumped_phi3d_area", phi3DArea_);
    in.get("lumped_solid_area", solidArea_);
    in.get("lumped_pressure", pressure_);
    if (options_.cavitation) in.get("lumped_deficit", deficit_);
  }

  double pressure() const { return pressure_; }
  void setPressure(double p) { pressure_ = p; }
  double deficit() const { return deficit_; }
  double porosity2D() const { return 1.0 - solidArea_ / (grid_.lx * grid_.height()); }

 private:
  FluidOptions options_;
  FluidGrid grid_;     // its walls follow the layer; used for the output maps only
  SolidFields solid_;  // scratch for the Phi_3D mean
  double phi3D_ = 0.0, phi3DArea_ = 0.0;
  double solidArea_ = 0.0;
  double pressure_ = 0.0;
  // fluid.cavitation = on: S = P - Q >= 0 (Pa), Q the pressure without the floor.
  double deficit_ = 0.0;
};

}  // namespace liqcrit::sim::fluid
