#include "liqcrit/field.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "liqcrit/error.hpp"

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

namespace {
std::string shortNumber(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}
void checkAxis(const Axis& a, const char* role) {
  const std::string name = std::string(role) + " axis '" + a.name + "'";
  for (std::size_t i = 0; i < a.centres.size(); ++i) {
    if (!std::isfinite(a.centres[i]))
      throw InputError(name + ": coordinate " + std::to_string(i) + " is not finite");
    if (i > 0 && !(a.centres[i] > a.centres[i - 1]))
      throw InputError(name + ": coordinates are not strictly increasing at " + std::to_string(i));
  }
  const double d = a.spacing();
  if (!(d > 0.0) || !(d <= kMaxSpacing))
    throw InputError(name + ": spacing " + shortNumber(d) + " m is outside (0, " +
                     shortNumber(kMaxSpacing) + "] m (check its units)");
}
}  // namespace

double largestMagnitude(const FieldView& f) {
  // Four running maxima (a chain of dependent comparisons is the bottleneck otherwise); max is
  // exact in any order. A NaN (missing) cell fails `a > m` and is skipped.
  double m[4] = {0.0, 0.0, 0.0, 0.0};
  const std::size_t n = f.size();
  std::size_t c = 0;
  for (; c + 4 <= n; c += 4) {
    for (std::size_t l = 0; l < 4; ++l) {
      const double a = std::abs(f.values[c + l]);
      m[l] = a > m[l] ? a : m[l];
    }
  }
  for (; c < n; ++c) {
    const double a = std::abs(f.values[c]);
    m[0] = a > m[0] ? a : m[0];
  }
  return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
}

void checkFieldLimits(const FieldView& f) {
  checkFieldLimits(f, largestMagnitude(f));
}

void checkFieldLimits(const FieldView& f, double largest) {
  const Grid& g = *f.grid;
  if (g.cells() == 0) throw InputError("the frame has no cells");
  checkAxis(g.z, "z");
  checkAxis(g.x, "x");
  if (g.rank() == 3) checkAxis(g.y, "y");
  if (!(largest <= kMaxPressureSum / static_cast<double>(g.cells())))
    throw InputError("pressure values up to " + shortNumber(largest) + " Pa over " +
                     std::to_string(g.cells()) +
                     " cells would overflow the averages (check the units, scale_factor and "
                     "add_offset)");
}

}  // namespace liqcrit
