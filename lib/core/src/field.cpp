#include "liqcrit/field.hpp"

#include <utility>

namespace liqcrit {

double Axis::spacing() const {
  if (centres.size() < 2) return 1.0;
  return (centres.back() - centres.front()) / static_cast<double>(centres.size() - 1);
}

double Axis::cellWidth(std::size_t i) const {
  const std::size_t n = centres.size();
  if (n < 2) return 1.0;
  if (i == 0) return centres[1] - centres[0];
  if (i == n - 1) return centres[n - 1] - centres[n - 2];
  return 0.5 * (centres[i + 1] - centres[i - 1]);
}

Axis Axis::uniform(std::string name, std::size_t n, double d, double origin, bool periodic) {
  Axis a;
  a.name = std::move(name);
  a.periodic = periodic;
  a.centres.resize(n);
  for (std::size_t i = 0; i < n; ++i) a.centres[i] = origin + (static_cast<double>(i) + 0.5) * d;
  return a;
}

Grid Grid::uniform2D(std::size_t nz, std::size_t nx, double dz, double dx, bool periodicX) {
  Grid g;
  g.z = Axis::uniform("z", nz, dz);
  g.x = Axis::uniform("x", nx, dx, 0.0, periodicX);
  return g;
}

Grid Grid::uniform3D(std::size_t nz, std::size_t ny, std::size_t nx, double dz, double dy,
                     double dx, bool periodicX, bool periodicY) {
  Grid g;
  g.z = Axis::uniform("z", nz, dz);
  g.y = Axis::uniform("y", ny, dy, 0.0, periodicY);
  g.x = Axis::uniform("x", nx, dx, 0.0, periodicX);
  return g;
}

std::size_t countValid(const FieldView& f) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < f.size(); ++c) n += isMissing(f.values[c]) ? 0 : 1;
  return n;
}

}  // namespace liqcrit
