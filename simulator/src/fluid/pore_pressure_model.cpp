// Choice between the grid and lumped models and their construction (pore_pressure_model.hpp).
// Ratio R = tau_1 / dt, tau_1 = beta Phi eta H^2 / (pi^2 k_min): the decay time of the slowest
// no-flux pressure mode cos(pi z / H), s.
#include "liqcrit/sim/fluid/pore_pressure_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/lumped_pressure.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"

namespace liqcrit::sim::fluid {

ModelChoice chooseModel(const FluidOptions& options, const GrainsView& grains,
                        const WallsState& walls, double lx, double dt) {
  ModelChoice choice;
  choice.model = options.model;
  if (options.model == FluidModel::kNone) {
    choice.reason = "fluid.model = none";
    return choice;
  }
  const FluidGrid grid = FluidGrid::forLayer(lx, walls.zBottom, walls.zTop, options.cellSize);
  SolidFields solid;
  depositSolid(grid, grains, solid);
  std::vector<double> k;
  computePermeability(options, solid.solidFraction, k);
  const double kMin = *std::min_element(k.begin(), k.end());
  double phi = 0.0;
  for (double rho : solid.solidFraction) phi += storagePorosity(options, rho);
  phi /= static_cast<double>(solid.solidFraction.size());
  const double h = grid.height();
  const double tau1 = options.compressibility * phi * options.viscosity * h * h /
                      (std::numbers::pi * std::numbers::pi * kMin);
  choice.ratio = tau1 / dt;
  const bool sealed =
      options.bottom == FluidBoundary::kUndrained && options.top == FluidBoundary::kUndrained;
  std::ostringstream why;
  why << "tau_1 / dt = " << choice.ratio << " (tau_1 = " << tau1 << " s, dt = " << dt << " s)";
  if (options.model == FluidModel::kAuto) {
    choice.model =
        sealed && choice.ratio <= options.lumpedRatioMax ? FluidModel::kLumped : FluidModel::kGrid;
    why << (sealed ? "" : ", a wall is drained") << ": auto -> " << toString(choice.model);
  } else {
    why << ": fluid.model = " << toString(options.model);
  }
  choice.reason = why.str();
  return choice;
}

std::unique_ptr<PorePressureModel> makePorePressureModel(const FluidOptions& options,
                                                         const GrainsView& grains,
                                                         const WallsState& walls, double lx,
                                                         double dt) {
  if (options.model == FluidModel::kNone) return nullptr;
  if (!(dt > 0.0)) throw InputError("fluid: time step must be positive");
  if (!(walls.zTop > walls.zBottom))
    throw InputError("fluid: the top wall must be above the bottom wall");
  const ModelChoice choice = chooseModel(options, grains, walls, lx, dt);
  const FluidGrid grid = FluidGrid::forLayer(lx, walls.zBottom, walls.zTop, options.cellSize);
  if (choice.model == FluidModel::kLumped)
    return std::make_unique<LumpedPressureModel>(options, grid, grains);
  auto model = std::make_unique<GridPressureModel>(options, grid);
  model->deposit(grains, walls);
  return model;
}

}  // namespace liqcrit::sim::fluid
