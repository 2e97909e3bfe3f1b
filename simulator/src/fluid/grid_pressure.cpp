// The grid pore-pressure model: deposit -> k, beta Phi, div u_s -> implicit step -> grad P
// (grid_pressure.hpp, pressure_step.hpp).
#include "liqcrit/sim/fluid/grid_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/cavitation.hpp"
#include "liqcrit/sim/fluid/permeability.hpp"
#include "liqcrit/sim/fluid/solid_divergence.hpp"
#include "liqcrit/sim/fluid/storage_porosity.hpp"

namespace liqcrit::sim::fluid {

GridPressureModel::GridPressureModel(const FluidOptions& options, const FluidGrid& grid)
    : options_(options),
      grid_(grid),
      solver_(options.solver, options.cgRelTolerance, options.cgMaxIterations) {
  pressure_.assign(grid.cells(), 0.0);
  gx_.assign(grid.cells(), 0.0);
  gz_.assign(grid.cells(), 0.0);
  solid_.solidFraction.assign(grid.cells(), 0.0);
  // Where auto would pick the reused sparse factorisation, the banded one is the same solve
  // without Eigen's sparse overhead (tests/sim/test_fluid_banded.cpp compares them).
  banded_ = options.solver == FluidSolver::kAuto &&
            resolveSolver(FluidSolver::kAuto, grid.cells()) == FluidSolver::kDirectReuse;
}

WallPressures GridPressureModel::wallPressures() const {
  WallPressures w;
  w.drainedBottom = options_.bottom == FluidBoundary::kDrained;
  w.drainedTop = options_.top == FluidBoundary::kDrained;
  w.bottom = options_.bottomPressure;
  w.top = options_.topPressure;
  return w;
}

void GridPressureModel::deposit(const GrainsView& grains, const WallsState& walls) {
  grid_.zBottom = walls.zBottom;
  grid_.zTop = walls.zTop;
  depositSolid(grid_, grains, solid_, &stencils_);
  scaledGradient_.clear();  // grad P / rho of the old solid fraction: recomputed by solve()
  computeSolidDivergence(grid_, solid_, walls, divergence_);
}

namespace {

// Jacobi stops when its error bound is below this fraction of max |P| (the sparse direct solvers
// agree with each other to about 1e-12).
constexpr double kJacobiRelTolerance = 1e-13;

// Whether max_c |a_c - b_c| / |b_c| > tol (without a division per cell).
bool changedMoreThan(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  bool changed = false;
  for (std::size_t c = 0; c < a.size(); ++c)
    changed |= std::abs(a[c] - b[c]) > tol * std::max(std::abs(b[c]), 1e-300);
  return changed;
}

}  // namespace

// The state that carries from step to step; everything else (solid fields, stencils, source,
// gradient) is recomputed by the next advance(), and the matrix, its factorisation and the
// Jacobi setup are rebuilt from the saved coefficients exactly as the last refresh built them.
void GridPressureModel::save(CheckpointWriter& out) const {
  out.put("grid", grid_);
  out.put("pressure", pressure_);
  out.put("previous", previous_);
  out.put("k", k_);
  out.put("storage", storage_);
  out.put("k_fresh", kFresh_);
  out.put("storage_fresh", storageFresh_);
  out.put("matrix_grid", matrixGrid_);
  out.put("matrix_dt", matrixDt_);
  out.put("matrix_valid", matrixValid_);
  out.put("refreshes", refreshes_);
  out.put("non_converged", nonConverged_);
  if (options_.cavitation) out.put("vapour", vapour_);
}

void GridPressureModel::load(CheckpointReader& in) {
  const FluidGrid built = grid_;  // the scene's grid: the checkpoint must have it
  in.get("grid", grid_);
  in.get("pressure", pressure_);
  in.get("previous", previous_);
  in.get("k", k_);
  in.get("storage", storage_);
  in.get("k_fresh", kFresh_);
  in.get("storage_fresh", storageFresh_);
  in.get("matrix_grid", matrixGrid_);
  in.get("matrix_dt", matrixDt_);
  in.get("matrix_valid", matrixValid_);
  in.get("refreshes", refreshes_);
  in.get("non_converged", nonConverged_);
  if (options_.cavitation) in.get("vapour", vapour_);
  if (!sameGridShape(grid_, built) || (matrixValid_ && !sameGridShape(matrixGrid_, built)))
    throw InputError("checkpoint " + in.path() + ": grid: not the scene's fluid grid");
  const std::size_t n = grid_.cells();
  if (pressure_.size() != n || (!previous_.empty() && previous_.size() != n) ||
      (matrixValid_ && (k_.size() != n || storage_.size() != n)) ||
      (!vapour_.empty() && vapour_.size() != n))
    throw InputError("checkpoint " + in.path() + ": fluid arrays do not match the grid");
  gx_.assign(n, 0.0);
  gz_.assign(n, 0.0);
  solid_.solidFraction.assign(n, 0.0);
  if (!matrixValid_) return;
  const WallPressures wp = wallPressures();
  computeTransmissibilities(matrixGrid_, k_, options_.viscosity, wp.drainedBottom, wp.drainedTop,
                            faces_);
  if (banded_) {
    const double area = matrixGrid_.cellArea();
    diagonal_.resize(n);
    for (std::size_t c = 0; c < n; ++c) diagonal_[c] = storage_[c] * area / matrixDt_;
    iterate_ = jacobiSolver_.setup(matrixGrid_, diagonal_, faces_) <= kJacobiMaxRatio;
    if (!iterate_) bandedSolver_.factorise(matrixGrid_, diagonal_, faces_);
  }
}

void GridPressureModel::noteConvergence(bool converged) {
  if (converged) return;
  if (++nonConverged_ > kMaxNonConvergedSolves)
    throw std::runtime_error("fluid: " + std::to_string(nonConverged_) +
                             " pressure solves stopped short of their tolerance (the pressure "
                             "system is ill-conditioned: try fluid.solver = direct)");
}

void GridPressureModel::solve(const WallsState& walls, double dt) {
  (void)walls;
  const std::size_t n = grid_.cells();
  // An imposed k does not depend on the porosity: computed once.
  const bool imposedK = options_.permeability.model == PermeabilityModel::kImposed;
  if (!imposedK || kFresh_.size() != n)
    computePermeability(options_, solid_.solidFraction, kFresh_);
  storageFresh_.resize(n);
  for (std::size_t c = 0; c < n; ++c)
    storageFresh_[c] =
        options_.compressibility * storagePorosity(options_, solid_.solidFraction[c]);
  const double tol = options_.coefficientTolerance;
  const bool refresh = !matrixValid_ || tol <= 0.0 || std::abs(dt - matrixDt_) > tol * matrixDt_ ||
                       std::abs(grid_.dz() - matrixGrid_.dz()) > tol * matrixGrid_.dz() ||
                       (!imposedK && changedMoreThan(kFresh_, k_, tol)) ||
                       changedMoreThan(storageFresh_, storage_, tol);
  const WallPressures wp = wallPressures();
  if (refresh) {
    k_.swap(kFresh_);
    storage_.swap(storageFresh_);
    matrixGrid_ = grid_;
    matrixDt_ = dt;
    matrixValid_ = true;
    ++refreshes_;
    computeTransmissibilities(grid_, k_, options_.viscosity, wp.drainedBottom, wp.drainedTop,
                              faces_);
  }
  // Between refreshes the matrix (and its factorisation) stays that of the last refresh; the
  // step length used is the refreshed one, within the tolerance of the true one.
  const double area = matrixGrid_.cellArea();
  const std::vector<double>* diagonal = &diagonal_;
  // The cavitation floor (cavitation.hpp): vapour left by earlier steps must be filled first
  // (b_eff = b - v^n / dt); the floor is imposed by the solve, below.
  const bool cavitate = options_.cavitation;
  const double floor = options_.cavitationFloor();
  const bool vapourLeft =
      cavitate && std::any_of(vapour_.begin(), vapour_.end(), [](double v) { return v > 0.0; });
  const double* bEffective = nullptr;
  if (banded_) {
    if (refresh) {
      diagonal_.resize(n);
      for (std::size_t c = 0; c < n; ++c) diagonal_[c] = storage_[c] * area / matrixDt_;
      iterate_ = jacobiSolver_.setup(matrixGrid_, diagonal_, faces_) <= kJacobiMaxRatio;
      if (!iterate_) bandedSolver_.factorise(matrixGrid_, diagonal_, faces_);
    }
    // The right-hand side of PressureSystem::assemble: D P^n - s A + T_wall P_wall.
    rhs_.resize(n);
    for (std::size_t c = 0; c < n; ++c)
      rhs_[c] = diagonal_[c] * pressure_[c] - divergence_[c] * area;
    for (int i = 0; i < grid_.nx; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (wp.drainedBottom) rhs_[grid_.index(0, i)] += faces_.bottomWall[ui] * wp.bottom;
      if (wp.drainedTop) rhs_[grid_.index(grid_.nz - 1, i)] += faces_.topWall[ui] * wp.top;
    }
    if (vapourLeft)
      for (std::size_t c = 0; c < n; ++c) rhs_[c] -= vapour_[c] / matrixDt_;
    bEffective = rhs_.data();
    if (iterate_) {
      // Warm start: linear extrapolation 2 P^n - P^{n-1}, error O(dt^2) rather than O(dt).
      x_.resize(static_cast<Eigen::Index>(n));
      const bool extrapolate = previous_.size() == n;
      for (std::size_t c = 0; c < n; ++c)
        x_[static_cast<Eigen::Index>(c)] =
            extrapolate ? 2.0 * pressure_[c] - previous_[c] : pressure_[c];
      // Projected Jacobi with the floor: the same sweeps, each cell held at or above it.
      jacobiSolver_.solve(rhs_.data(), x_.data(), kJacobiRelTolerance, 200,
                          cavitate ? &floor : nullptr);
      noteConvergence(jacobiSolver_.lastConverged());
    } else {
      x_.resize(static_cast<Eigen::Index>(n));
      bandedSolver_.solve(rhs_.data(), x_.data());
    }
  } else {
    const std::vector<double>* source = &divergence_;
    if (vapourLeft) {
      // b - v^n / dt through the source: s_c + v_c / (dt A_c).
      sourceEffective_.resize(n);
      for (std::size_t c = 0; c < n; ++c)
        sourceEffective_[c] = divergence_[c] + vapour_[c] / (matrixDt_ * area);
      source = &sourceEffective_;
    }
    system_.assemble(matrixGrid_, storage_, faces_, *source, wp, matrixDt_, pressure_);
    x_ = Eigen::Map<const Eigen::VectorXd>(pressure_.data(), static_cast<Eigen::Index>(n));
    solver_.solve(system_, x_);
    noteConvergence(solver_.lastConverged());
    diagonal = &system_.storageDiagonal();
    bEffective = system_.rhs().data();
  }
  std::vector<double> vapourBefore;
  if (cavitate) {
    const PressureOperator op{&matrixGrid_, diagonal, &faces_};
    // Every path but Jacobi's: the unconstrained solution stands where it is above the floor
    // everywhere (then w = 0: no vapour); otherwise the active-set solve from it.
    if (!(banded_ && iterate_) && x_.size() > 0 && x_.minCoeff() < floor) {
      cavitationSolver_.solve(op, bEffective, floor, x_.data());
      noteConvergence(cavitationSolver_.lastConverged());
    }
    vapourBefore = vapour_;
    if (vapourBefore.size() != n) vapourBefore.assign(n, 0.0);
    updateVapour(op, bEffective, x_.data(), floor, matrixDt_, vapour_);
  }

  // Volume balance: storage change + source + wall outflow = 0 (the Laplacian sums to zero).
  double residual = 0.0, scale = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const double store = (*diagonal)[c] * (x_[static_cast<Eigen::Index>(c)] - pressure_[c]);
    residual += store + divergence_[c] * area;
    scale += std::abs(store) + std::abs(divergence_[c] * area);
  }
  for (int i = 0; i < grid_.nx; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double out0 =
        faces_.bottomWall[ui] * (x_[static_cast<Eigen::Index>(grid_.index(0, i))] - wp.bottom);
    const double out1 =
        faces_.topWall[ui] * (x_[static_cast<Eigen::Index>(grid_.index(grid_.nz - 1, i))] - wp.top);
    residual += out0 + out1;
    scale += std::abs(out0) + std::abs(out1);
  }
  if (cavitate) {
    // The vapour opened (or filled) this step closes the balance (cavitation.hpp).
    for (std::size_t c = 0; c < n; ++c) {
      const double opened = (vapour_[c] - vapourBefore[c]) / matrixDt_;
      residual -= opened;
      scale += std::abs(opened);
    }
  }
  balanceResidual_ = residual;
  balanceScale_ = scale;

  previous_.swap(pressure_);
  pressure_.assign(x_.data(), x_.data() + n);
  updateGradient();
}

void GridPressureModel::updateGradient() {
  computePressureGradient(grid_, pressure_, gx_, gz_);
  scaledPressureGradient(grid_, gx_, gz_, solid_.solidFraction, scaledGradient_);
}

void GridPressureModel::advance(const GrainsView& grains, const WallsState& walls, double dt) {
  deposit(grains, walls);
  solve(walls, dt);
}

void GridPressureModel::addGrainForces(const GrainsView& grains, GrainForcesOut out) const {
  addFluidForces(grid_, gx_, gz_, solid_.solidFraction, grains, out);
}

void GridPressureModel::addGrainForcesAtDeposit(const GrainsView& grains,
                                                GrainForcesOut out) const {
  if (stencils_.size() != grains.count || scaledGradient_.empty()) {
    addGrainForces(grains, out);
    return;
  }
  addFluidForcesRange(grid_, scaledGradient_, stencils_, 0, grains.count, out);
}

void GridPressureModel::addGrainForcesAtDeposit(const GrainsView& grains, std::size_t first,
                                                std::size_t last, GrainForcesOut out) const {
  if (stencils_.size() != grains.count || scaledGradient_.empty()) {
    throw std::logic_error("GridPressureModel: forces asked for grains other than the deposit's");
  }
  addFluidForcesRange(grid_, scaledGradient_, stencils_, first, last, out);
}

double GridPressureModel::topWallForce() const {
  return topWallFluidForce(grid_, pressure_);
}

double GridPressureModel::meanPressure() const {
  double s = 0.0;
  for (double p : pressure_) s += p;
  return pressure_.empty() ? 0.0 : s / static_cast<double>(pressure_.size());
}

double GridPressureModel::maxPressure() const {
  return pressure_.empty() ? 0.0 : *std::max_element(pressure_.begin(), pressure_.end());
}

double GridPressureModel::minPressure() const {
  return pressure_.empty() ? 0.0 : *std::min_element(pressure_.begin(), pressure_.end());
}

double GridPressureModel::vapourArea() const {
  double s = 0.0;
  for (double v : vapour_) s += v;
  return s;
}

void GridPressureModel::porosityMap(const GrainsView&, std::vector<double>& out) const {
  out.resize(solid_.solidFraction.size());
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = 1.0 - solid_.solidFraction[c];
}

}  // namespace liqcrit::sim::fluid
