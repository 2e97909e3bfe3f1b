// The cavitation floor P >= P_cav = p_cav - p_amb as the obstacle problem
//   A P - b_eff = w >= 0,  P >= P_cav,  w (P - P_cav) = 0,  b_eff = b - v^n / dt,  v^{n+1} = dt w
// (cavitation.hpp): the matrix-free operator, the projected Gauss-Seidel reference, the
// primal-dual active-set solve over the banded Cholesky, and the vapour update. Units: A in
// m^2/(Pa s), b and w in m^2/s, P in Pa, v in m^2 per metre. References: Cottle, Pang & Stone
// (1992) section 3.11; Hintermueller, Ito & Kunisch, SIAM J. Optim. 13 (2003); Cryer, SIAM J.
// Control 9 (1971).
#include "liqcrit/sim/fluid/cavitation.hpp"

#include <algorithm>
#include <cmath>

namespace liqcrit::sim::fluid {

namespace {

// Calls f(c, e, T) once per interior face of the 5-point periodic-x stencil (as
// PressureSystem::assemble: the east face of every cell when nx > 1, the north face below the
// top row).
template <class F>
void forEachFace(const FluidGrid& g, const FaceTransmissibilities& t, F&& f) {
  for (int k = 0; k < g.nz; ++k) {
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = g.index(k, i);
      if (g.nx > 1) f(c, g.index(k, (i + 1) % g.nx), t.east[c]);
      if (k + 1 < g.nz) f(c, g.index(k + 1, i), t.north[c]);
    }
  }
}

// Cell c's own diagonal part: storage plus the wall conductances.
double ownDiagonal(const PressureOperator& a, int k, int i) {
  const FluidGrid& g = *a.grid;
  const auto ui = static_cast<std::size_t>(i);
  double d = (*a.storageDiagonal)[g.index(k, i)];
  if (k == 0) d += a.faces->bottomWall[ui];
  if (k == g.nz - 1) d += a.faces->topWall[ui];
  return d;
}

}  // namespace

void PressureOperator::apply(const double* x, double* out) const {
  const FluidGrid& g = *grid;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) out[g.index(k, i)] = ownDiagonal(*this, k, i) * x[g.index(k, i)];
  forEachFace(g, *faces, [&](std::size_t c, std::size_t e, double tf) {
    const double flux = tf * (x[c] - x[e]);
    out[c] += flux;
    out[e] -= flux;
  });
}

double PressureOperator::diagonal(std::size_t c) const {
  const FluidGrid& g = *grid;
  const int k = static_cast<int>(c / static_cast<std::size_t>(g.nx));
  const int i = static_cast<int>(c % static_cast<std::size_t>(g.nx));
  double d = ownDiagonal(*this, k, i);
  if (g.nx > 1) d += faces->east[c] + faces->east[g.index(k, (i + g.nx - 1) % g.nx)];
  if (k + 1 < g.nz) d += faces->north[c];
  if (k > 0) d += faces->north[g.index(k - 1, i)];
  return d;
}

double shareAtOrBelow(const std::vector<double>& pressure, double floor) {
  if (pressure.empty()) return 0.0;
  std::size_t n = 0;
  for (double p : pressure) n += p <= floor ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(pressure.size());
}

int projectedGaussSeidel(const PressureOperator& a, const double* b, double floor, double* x,
                         double relTolerance, int maxSweeps, bool* converged) {
  const FluidGrid& g = *a.grid;
  const FaceTransmissibilities& t = *a.faces;
  const std::size_t n = g.cells();
  std::vector<double> inverse(n);
  for (std::size_t c = 0; c < n; ++c) inverse[c] = 1.0 / a.diagonal(c);
  int sweep = 0;
  bool done = false;
  while (sweep < maxSweeps && !done) {
    ++sweep;
    double change = 0.0, size = 0.0;
    for (int k = 0; k < g.nz; ++k) {
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t c = g.index(k, i);
        double s = b[c];
        if (g.nx > 1) {
          const std::size_t w = g.index(k, (i + g.nx - 1) % g.nx);
          s += t.east[c] * x[g.index(k, (i + 1) % g.nx)] + t.east[w] * x[w];
        }
        if (k + 1 < g.nz) s += t.north[c] * x[g.index(k + 1, i)];
        if (k > 0) s += t.north[g.index(k - 1, i)] * x[g.index(k - 1, i)];
        const double value = std::max(floor, s * inverse[c]);
        change = std::max(change, std::abs(value - x[c]));
        size = std::max(size, std::abs(value));
        x[c] = value;
      }
    }
    done = change <= relTolerance * size;
  }
  if (converged) *converged = done;
  return sweep;
}

int CavitationSolver::solve(const PressureOperator& a, const double* b, double floor, double* x) {
  const FluidGrid& g = *a.grid;
  const FaceTransmissibilities& t = *a.faces;
  const std::size_t n = g.cells();
  active_.assign(n, 0);
  for (std::size_t c = 0; c < n; ++c) active_[c] = x[c] < floor ? 1 : 0;
  rhs_.resize(n);
  ax_.resize(n);
  next_.resize(n);
  // Set changes below these are round-off: a cell is released only when its vapour rate is
  // clearly negative, and added only when clearly below the floor (the set cannot then cycle).
  double scale = 0.0;
  for (std::size_t c = 0; c < n; ++c)
    scale = std::max(scale, std::abs(b[c]) + a.diagonal(c) * std::abs(floor));
  const double rateTolerance = 1e-12 * scale, floorTolerance = 1e-12 * std::abs(floor);
  lastConverged_ = false;
  int it = 0;
  while (it < kMaxIterations) {
    ++it;
    // Free cells: (A x)_c = b_c with the active neighbours' known floor moved to the right.
    for (std::size_t c = 0; c < n; ++c) rhs_[c] = active_[c] ? floor : b[c];
    forEachFace(g, t, [&](std::size_t c, std::size_t e, double tf) {
      if (active_[c] && !active_[e]) rhs_[e] += tf * floor;
      if (active_[e] && !active_[c]) rhs_[c] += tf * floor;
    });
    banded_.factorise(g, *a.storageDiagonal, t, &active_);
    banded_.solve(rhs_.data(), x);
    for (std::size_t c = 0; c < n; ++c)
      if (active_[c]) x[c] = floor;
    a.apply(x, ax_.data());
    bool same = true;
    for (std::size_t c = 0; c < n; ++c) {
      const char now = active_[c] ? (ax_[c] - b[c] >= -rateTolerance ? 1 : 0)
                                  : (x[c] < floor - floorTolerance ? 1 : 0);
      next_[c] = now;
      same = same && now == active_[c];
    }
    if (same) {
      lastConverged_ = true;
      break;
    }
    active_.swap(next_);
  }
  // Free cells within round-off of the floor are put on it (the floor holds exactly).
  std::size_t count = 0;
  for (std::size_t c = 0; c < n; ++c) {
    x[c] = std::max(x[c], floor);
    count += active_[c] ? 1 : 0;
  }
  lastIterations_ = it;
  lastActive_ = count;
  return it;
}

void updateVapour(const PressureOperator& a, const double* bEffective, const double* x,
                  double floor, double dt, std::vector<double>& vapour) {
  const std::size_t n = a.grid->cells();
  std::vector<double> ax(n);
  a.apply(x, ax.data());
  vapour.resize(n);
  for (std::size_t c = 0; c < n; ++c)
    vapour[c] = x[c] <= floor ? dt * std::max(0.0, ax[c] - bEffective[c]) : 0.0;
}

}  // namespace liqcrit::sim::fluid
