// Gravity on the free grains: F_z = -m g (N/m per unit depth, g in m/s^2 from grains.gravity).
// The top wall's share, -M g, is in its servo equation (stages/integrate.cpp). Off (g = 0) in
// the paper's runs, where sigma_n = 2.4 MPa dwarfs the weight of a 24 mm layer (~600 Pa).
#include "../world_state.hpp"

namespace liqcrit::sim {

void applyGravity(World::State& s) {
  const double g = s.scene.grains.gravity;
  if (g == 0.0) return;
  for (std::size_t k = 0; k < s.nFree; ++k) s.g.fz[k] -= s.g.mass[k] * g;
}

}  // namespace liqcrit::sim
