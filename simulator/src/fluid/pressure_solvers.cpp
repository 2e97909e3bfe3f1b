// Linear solvers for the SPD pressure step (pressure_step.hpp): the direct reference
// (SimplicialLDLT), the same with the symbolic analysis done once, warm-started incomplete-
// Cholesky CG, and PCG preconditioned by the x-averaged operator, which the discrete Fourier
// transform along the periodic x axis diagonalises into one tridiagonal system in z per mode.
#include <fftw3.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "liqcrit/sim/fluid/pressure_step.hpp"

namespace liqcrit::sim::fluid {

namespace {

// M = x-averaged (D + L): translation invariant in x, so M^{-1} r is FFT_x, a tridiagonal solve
// in z per wavenumber m with symbol 2 T_x (1 - cos(2 pi m / nx)), and the inverse FFT.
class FftPreconditioner {
 public:
  ~FftPreconditioner() { release(); }

  void setup(const PressureSystem& s) {
    const FluidGrid& g = s.grid();
    if (g.nx != nx_ || g.nz != nz_) allocate(g.nx, g.nz);
    const auto nz = static_cast<std::size_t>(nz_);
    diag_.assign(nz, 0.0);
    east_.assign(nz, 0.0);
    north_.assign(nz, 0.0);
    const FaceTransmissibilities& t = s.faces();
    const double inv = 1.0 / nx_;
    for (int k = 0; k < nz_; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      for (int i = 0; i < nx_; ++i) {
        const std::size_t c = g.index(k, i);
        const auto ui = static_cast<std::size_t>(i);
        double d = s.storageDiagonal()[c];
        if (k == 0) d += t.bottomWall[ui];
        if (k == nz_ - 1) d += t.topWall[ui];
        diag_[uk] += d * inv;
        east_[uk] += t.east[c] * inv;
        if (k + 1 < nz_) north_[uk] += t.north[c] * inv;
      }
    }
  }

  // z = M^{-1} r
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_);
    std::copy(r.data(), r.data() + n, real_);
    fftw_execute(forward_);
    const int modes = nx_ / 2 + 1;
    const auto nz = static_cast<std::size_t>(nz_);
    std::vector<double> cprime(nz);
    std::vector<std::complex<double>> dprime(nz);
    for (int m = 0; m < modes; ++m) {
      const double symbol = 2.0 * (1.0 - std::cos(2.0 * std::numbers::pi * m / nx_));
      // Thomas algorithm: a_k x_{k-1} + b_k x_k + c_k x_{k+1} = f_k, a_k = -north_{k-1}.
      for (int k = 0; k < nz_; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        const double below = k > 0 ? north_[uk - 1] : 0.0;
        const double above = k + 1 < nz_ ? north_[uk] : 0.0;
        const double b = diag_[uk] + below + above + symbol * east_[uk];
        auto* f = reinterpret_cast<std::complex<double>*>(spectrum_[k * modes + m]);
        if (k == 0) {
          cprime[uk] = -above / b;
          dprime[uk] = *f / b;
        } else {
          const double denom = b + below * cprime[uk - 1];  // b - a c'_{k-1}, a = -below
          cprime[uk] = -above / denom;
          dprime[uk] = (*f + below * dprime[uk - 1]) / denom;
        }
      }
      for (int k = nz_ - 1; k >= 0; --k) {
        const auto uk = static_cast<std::size_t>(k);
        if (k + 1 < nz_) dprime[uk] -= cprime[uk] * dprime[uk + 1];
        *reinterpret_cast<std::complex<double>*>(spectrum_[k * modes + m]) = dprime[uk];
      }
    }
    fftw_execute(backward_);
    const double scale = 1.0 / nx_;
    for (std::size_t c = 0; c < n; ++c) z[static_cast<Eigen::Index>(c)] = real_[c] * scale;
  }

 private:
  void allocate(int nx, int nz) {
    release();
    nx_ = nx;
    nz_ = nz;
    const int modes = nx / 2 + 1;
    real_ = fftw_alloc_real(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz));
    spectrum_ = fftw_alloc_complex(static_cast<std::size_t>(modes) * static_cast<std::size_t>(nz));
    int n[1] = {nx};
    forward_ = fftw_plan_many_dft_r2c(1, n, nz, real_, nullptr, 1, nx, spectrum_, nullptr, 1, modes,
                                      FFTW_ESTIMATE);
    backward_ = fftw_plan_many_dft_c2r(1, n, nz, spectrum_, nullptr, 1, modes, real_, nullptr, 1,
                                       nx, FFTW_ESTIMATE);
  }
  void release() {
    if (forward_) fftw_destroy_plan(forward_);
    if (backward_) fftw_destroy_plan(backward_);
    if (real_) fftw_free(real_);
    if (spectrum_) fftw_free(spectrum_);
    forward_ = backward_ = nullptr;
    real_ = nullptr;
    spectrum_ = nullptr;
    nx_ = nz_ = 0;
  }

  int nx_ = 0, nz_ = 0;
  double* real_ = nullptr;
  fftw_complex* spectrum_ = nullptr;
  fftw_plan forward_ = nullptr, backward_ = nullptr;
  std::vector<double> diag_, east_, north_;
};

}  // namespace

struct PressureLinearSolver::Impl {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt;
  int analysedPattern = -1;
  bool factorised = false;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>
      cg;
  FftPreconditioner fft;
  Eigen::VectorXd r, z, p, ap;
};

FluidSolver resolveSolver(FluidSolver requested, std::size_t cells) {
  if (requested != FluidSolver::kAuto) return requested;
  return cells < 1024 ? FluidSolver::kDirectReuse : FluidSolver::kFftPcg;
}

PressureLinearSolver::PressureLinearSolver(FluidSolver kind, double relTolerance, int maxIterations)
    : kind_(kind), tol_(relTolerance), maxIt_(maxIterations), impl_(std::make_unique<Impl>()) {}

PressureLinearSolver::~PressureLinearSolver() = default;

void PressureLinearSolver::solve(const PressureSystem& system, Eigen::VectorXd& x) {
  const SparseMatrix& a = system.matrix();
  const Eigen::VectorXd& b = system.rhs();
  const FluidSolver kind = resolveSolver(kind_, static_cast<std::size_t>(b.size()));
  Impl& m = *impl_;
  lastIterations_ = 0;
  switch (kind) {
    case FluidSolver::kAuto:
    case FluidSolver::kDirect:
      m.ldlt.compute(a);
      ++factorisations_;
      x = m.ldlt.solve(b);
      lastConverged_ = m.ldlt.info() == Eigen::Success;
      return;
    case FluidSolver::kDirectReuse:
      if (m.analysedPattern != system.patternVersion()) {
        m.ldlt.analyzePattern(a);
        m.analysedPattern = system.patternVersion();
        m.factorised = false;
      }
      if (!m.factorised || system.matrixChanged()) {
        m.ldlt.factorize(a);
        m.factorised = true;
        ++factorisations_;
      }
      x = m.ldlt.solve(b);
      lastConverged_ = m.ldlt.info() == Eigen::Success;
      return;
    case FluidSolver::kCg:
      if (!m.factorised || system.matrixChanged() || m.analysedPattern != system.patternVersion()) {
        m.cg.setTolerance(tol_);
        m.cg.setMaxIterations(maxIt_);
        m.cg.compute(a);
        m.analysedPattern = system.patternVersion();
        m.factorised = true;
        ++factorisations_;
      }
      x = m.cg.solveWithGuess(b, x);
      lastIterations_ = static_cast<int>(m.cg.iterations());
      lastConverged_ = m.cg.info() == Eigen::Success;
      return;
    case FluidSolver::kFftPcg: {
      m.fft.setup(system);
      const double bnorm = b.norm();
      if (bnorm == 0.0) {
        x.setZero();
        lastConverged_ = true;
        return;
      }
      lastConverged_ = false;
      m.r = b - a * x;
      m.z.resize(b.size());
      m.fft.apply(m.r, m.z);
      m.p = m.z;
      double rz = m.r.dot(m.z);
      for (int it = 0; it <= maxIt_; ++it) {
        if (m.r.norm() <= tol_ * bnorm) {
          lastConverged_ = true;
          break;
        }
        if (it == maxIt_) break;
        m.ap = a * m.p;
        const double alpha = rz / m.p.dot(m.ap);
        x += alpha * m.p;
        m.r -= alpha * m.ap;
        ++lastIterations_;
        m.fft.apply(m.r, m.z);
        const double rzNew = m.r.dot(m.z);
        m.p = m.z + (rzNew / rz) * m.p;
        rz = rzNew;
      }
      return;
    }
  }
}

}  // namespace liqcrit::sim::fluid
