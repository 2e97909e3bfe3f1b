// Solid fraction and solid velocity deposited with the tent kernel:
//   rho_c = sum_p w_c V_p / A_c,  u_s,c = sum_p w_c V_p v_p / sum_p w_c V_p   (solid_fields.hpp)
// Units: rho dimensionless (2D), u in m/s. Reference: McNamara et al. (2000).
#include <numbers>

#include "liqcrit/sim/fluid/solid_fields.hpp"

namespace liqcrit::sim::fluid {

double solidArea(const GrainsView& grains) {
  double a = 0.0;
  for (std::size_t p = 0; p < grains.count; ++p) a += grains.radius[p] * grains.radius[p];
  return std::numbers::pi * a;
}

void depositSolid(const FluidGrid& grid, const GrainsView& grains, SolidFields& out,
                  std::vector<TentStencil>* stencils) {
  const std::size_t n = grid.cells();
  out.solidFraction.assign(n, 0.0);
  out.ux.assign(n, 0.0);
  out.uz.assign(n, 0.0);
  // Accumulate sum w V (in solidFraction) and sum w V v (in ux, uz), then normalise.
  const TentKernel kernel(grid);
  if (stencils) stencils->resize(grains.count);
  for (std::size_t p = 0; p < grains.count; ++p) {
    const double v = std::numbers::pi * grains.radius[p] * grains.radius[p];
    const TentStencil s = kernel(grains.x[p], grains.z[p]);
    if (stencils) (*stencils)[p] = s;
    for (int j = 0; j < 4; ++j) {
      const double wv = s.weight[j] * v;
      out.solidFraction[s.cell[j]] += wv;
      out.ux[s.cell[j]] += wv * grains.vx[p];
      out.uz[s.cell[j]] += wv * grains.vz[p];
    }
  }
  const double inverseArea = 1.0 / grid.cellArea();
  for (std::size_t c = 0; c < n; ++c) {
    const double wv = out.solidFraction[c];
    if (wv > 0.0) {
      out.ux[c] /= wv;
      out.uz[c] /= wv;
    }
    out.solidFraction[c] = wv * inverseArea;
  }
}

}  // namespace liqcrit::sim::fluid
