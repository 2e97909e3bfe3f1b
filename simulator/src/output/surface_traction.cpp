// Contact traction and pressure form drag across a surface (surface_traction.hpp).
#include "surface_traction.hpp"

#include <cmath>

namespace liqcrit::sim {

double surfaceHeight(const SurfaceLine& s, double x) {
  const std::size_t n = s.h.size();
  double u = x / s.dx - 0.5;  // column-centre coordinate
  u -= static_cast<double>(n) * std::floor(u / static_cast<double>(n));
  const double c = std::floor(u);
  const double w = u - c;
  const std::size_t a = static_cast<std::size_t>(c) % n, b = (a + 1) % n;
  return (1.0 - w) * s.h[a] + w * s.h[b];
}

ContactTraction contactTraction(const SurfaceLine& s, const ContactForcesView& c) {
  std::vector<char> above(c.grains);
  for (std::size_t g = 0; g < c.grains; ++g) above[g] = c.z[g] > surfaceHeight(s, c.x[g]);
  double ux = 0.0, uz = 0.0;  // force on the upper block from the lower one (N/m)
  ContactTraction t;
  for (std::size_t k = 0; k < c.pairs; ++k) {
    const bool a = above[c.i[k]] != 0, b = above[c.j[k]] != 0;
    if (a == b) continue;
    // fx, fz act on grain i: on the upper block when i is above, else on the lower one.
    const double sign = a ? 1.0 : -1.0;
    ux += sign * c.fx[k];
    uz += sign * c.fz[k];
    t.pairs += c.fx[k] != 0.0 || c.fz[k] != 0.0;
  }
  const double lx = s.dx * static_cast<double>(s.h.size());
  t.normal = uz / lx;
  t.shear = -ux / lx;
  return t;
}

double formDrag(const SurfaceLine& s, const std::vector<double>& p) {
  const std::size_t n = s.h.size();
  double sum = 0.0;
  for (std::size_t c = 0; c + 1 < n; ++c) sum += 0.5 * (p[c] + p[c + 1]) * (s.h[c + 1] - s.h[c]);
  if (s.periodic && n > 1) sum += 0.5 * (p[n - 1] + p[0]) * (s.h[0] - s.h[n - 1]);
  return sum / (s.dx * static_cast<double>(n));
}

}  // namespace liqcrit::sim
