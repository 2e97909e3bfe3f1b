// The surrogate maps (surrogates.hpp): row shifts, the multivariate phase surrogate and the
// multivariate IAAFT, on FFTW's real transforms of all rows at once.
#include "liqcrit/surrogates/surrogates.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "liqcrit/error.hpp"

namespace liqcrit::surrogates {

namespace {

constexpr double kTwoPi = 6.283185307179586;
using Complex = std::complex<double>;

// The rows with their masked cells filled by the mean of the row's valid cells (0 for none);
// returns whether any cell was masked.
bool fillMasked(const double* values, std::size_t nz, std::size_t nx, std::vector<double>& out) {
  out.assign(values, values + nz * nx);
  bool any = false;
  for (std::size_t k = 0; k < nz; ++k) {
    double sum = 0, n = 0;
    for (std::size_t i = 0; i < nx; ++i)
      if (std::isfinite(out[k * nx + i])) sum += out[k * nx + i], n += 1;
    const double mean = n > 0 ? sum / n : 0.0;
    for (std::size_t i = 0; i < nx; ++i)
      if (!std::isfinite(out[k * nx + i])) out[k * nx + i] = mean, any = true;
  }
  return any;
}

void restoreMask(const double* values, std::vector<double>& out) {
  for (std::size_t c = 0; c < out.size(); ++c)
    if (!std::isfinite(values[c])) out[c] = values[c];
}

// The randomised wavenumbers 1 .. (nx - 1) / 2: below the Nyquist term of an even nx.
std::size_t randomisedWavenumbers(std::size_t nx) {
  return nx >= 1 ? (nx - 1) / 2 : 0;
}

}  // namespace

Method methodOf(const std::string& name, const std::string& option) {
  if (name == "shuffle-rows") return Method::kShuffleRows;
  if (name == "phase") return Method::kPhase;
  if (name == "iaaft") return Method::kIaaft;
  throw InputError(option + " " + name + ": expected shuffle-rows, phase or iaaft");
}

const char* nameOf(Method m) {
  switch (m) {
    case Method::kShuffleRows:
      return "shuffle-rows";
    case Method::kPhase:
      return "phase";
    case Method::kIaaft:
      return "iaaft";
  }
  return "?";
}

struct SurrogateMaker::Impl {
  std::size_t nz, nx, nc;  // nc = nx / 2 + 1 coefficients per row
  SurrogateOptions o;
  double* real = nullptr;
  fftw_complex* spec = nullptr;
  fftw_plan forward = nullptr, backward = nullptr;
  std::vector<double> filled, sorted;  // sorted: each row's values, ascending (iaaft)
  std::vector<Complex> original;       // the filled map's coefficients (iaaft)
  std::vector<std::size_t> order, lastOrder;

  Impl(std::size_t z, std::size_t x, SurrogateOptions opt) : nz(z), nx(x), nc(x / 2 + 1), o(opt) {
    if (nz == 0 || nx == 0) throw InputError("surrogates: empty map");
    real = fftw_alloc_real(nz * nx);
    spec = fftw_alloc_complex(nz * nc);
    const int n[1] = {static_cast<int>(nx)};
    const int rows = static_cast<int>(nz), dist = static_cast<int>(nx),
              cdist = static_cast<int>(nc);
    forward = fftw_plan_many_dft_r2c(1, n, rows, real, nullptr, 1, dist, spec, nullptr, 1, cdist,
                                     FFTW_ESTIMATE);
    backward = fftw_plan_many_dft_c2r(1, n, rows, spec, nullptr, 1, cdist, real, nullptr, 1, dist,
                                      FFTW_ESTIMATE);
  }
  ~Impl() {
    fftw_destroy_plan(forward);
    fftw_destroy_plan(backward);
    fftw_free(real);
    fftw_free(spec);
  }
  Complex& coef(std::size_t k, std::size_t m) {
    return reinterpret_cast<Complex*>(spec)[k * nc + m];  // fftw_complex is layout-compatible
  }

  void shuffleRows(const double* values, Rng& rng, std::vector<double>& out) const {
    for (std::size_t k = 0; k < nz; ++k) {
      const std::size_t shift = rng.below(nx);
      for (std::size_t i = 0; i < nx; ++i) out[k * nx + (i + shift) % nx] = values[k * nx + i];
    }
  }

  // The phase surrogate of `filled` into `out` (no mask handling).
  void phase(Rng& rng, std::vector<double>& out) {
    std::copy(filled.begin(), filled.end(), real);
    fftw_execute(forward);
    for (std::size_t m = 1; m <= randomisedWavenumbers(nx); ++m) {
      const Complex rot = std::polar(1.0, kTwoPi * rng.uniform());
      for (std::size_t k = 0; k < nz; ++k) coef(k, m) *= rot;
    }
    fftw_execute(backward);  // unnormalised: x nx
    for (std::size_t c = 0; c < nz * nx; ++c) out[c] = real[c] / static_cast<double>(nx);
  }

  // Rank-orders every row of `s` onto the original row's sorted values; false when no rank
  // moved since the previous call.
  bool rankOrder(std::vector<double>& s) {
    bool changed = lastOrder.empty();
    order.resize(nz * nx);
    for (std::size_t k = 0; k < nz; ++k) {
      std::size_t* idx = order.data() + k * nx;
      std::iota(idx, idx + nx, std::size_t{0});
      const double* row = s.data() + k * nx;
      std::stable_sort(idx, idx + nx,
                       [row](std::size_t a, std::size_t b) { return row[a] < row[b]; });
    }
    if (!changed) changed = order != lastOrder;
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t r = 0; r < nx; ++r) s[k * nx + order[k * nx + r]] = sorted[k * nx + r];
    lastOrder = order;
    return changed;
  }

  // The spectral step: every row gets the original amplitudes; at each wavenumber all rows are
  // rotated by the one angle closest (least squares) to the iterate: arg sum_k Y_k conj(X_k).
  // The Nyquist coefficient is real: the common factor is +-1.
  void spectralStep(std::vector<double>& s) {
    std::copy(s.begin(), s.end(), real);
    fftw_execute(forward);
    for (std::size_t m = 0; m < nc; ++m) {
      Complex z = 0;
      for (std::size_t k = 0; k < nz; ++k) z += coef(k, m) * std::conj(original[k * nc + m]);
      Complex rot = 1.0;
      const bool nyquist = nx % 2 == 0 && m == nx / 2;
      if (m > 0 && std::abs(z) > 0)
        rot = nyquist ? Complex(z.real() < 0 ? -1.0 : 1.0) : z / std::abs(z);
      for (std::size_t k = 0; k < nz; ++k) coef(k, m) = original[k * nc + m] * rot;
    }
    fftw_execute(backward);
    for (std::size_t c = 0; c < nz * nx; ++c) s[c] = real[c] / static_cast<double>(nx);
  }

  Draw iaaft(Rng& rng, std::vector<double>& out) {
    Draw d;
    std::copy(filled.begin(), filled.end(), real);
    fftw_execute(forward);
    original.assign(reinterpret_cast<Complex*>(spec), reinterpret_cast<Complex*>(spec) + nz * nc);
    sorted = filled;
    for (std::size_t k = 0; k < nz; ++k)
      std::sort(sorted.begin() + static_cast<std::ptrdiff_t>(k * nx),
                sorted.begin() + static_cast<std::ptrdiff_t>((k + 1) * nx));
    phase(rng, out);
    lastOrder.clear();
    while (rankOrder(out) && d.iterations < o.maxIterations) {
      spectralStep(out);
      ++d.iterations;
    }
    d.collapsed = isCircularShift(out, filled, nz, nx, o.collapseTolerance);
    return d;
  }
};

SurrogateMaker::SurrogateMaker(std::size_t nz, std::size_t nx, SurrogateOptions options)
    : impl_(std::make_unique<Impl>(nz, nx, options)) {}
SurrogateMaker::~SurrogateMaker() = default;
std::size_t SurrogateMaker::nz() const {
  return impl_->nz;
}
std::size_t SurrogateMaker::nx() const {
  return impl_->nx;
}

Draw SurrogateMaker::make(const double* values, Rng& rng, std::vector<double>& out) {
  Impl& m = *impl_;
  out.resize(m.nz * m.nx);
  if (m.o.method == Method::kShuffleRows) {
    m.shuffleRows(values, rng, out);
    return {};
  }
  const bool masked = fillMasked(values, m.nz, m.nx, m.filled);
  Draw d;
  if (m.o.method == Method::kPhase)
    m.phase(rng, out);
  else
    d = m.iaaft(rng, out);
  if (masked) restoreMask(values, out);
  return d;
}

std::vector<double> phaseSurrogateReference(const std::vector<double>& values, std::size_t nz,
                                            std::size_t nx, Rng& rng) {
  std::vector<double> filled;
  const bool masked = fillMasked(values.data(), nz, nx, filled);
  const std::size_t nr = randomisedWavenumbers(nx);
  std::vector<Complex> rot(nx, 1.0);
  for (std::size_t m = 1; m <= nr; ++m) {
    rot[m] = std::polar(1.0, kTwoPi * rng.uniform());
    rot[nx - m] = std::conj(rot[m]);  // the real signal's mirrored coefficient
  }
  std::vector<double> out(nz * nx);
  const double n = static_cast<double>(nx);
  for (std::size_t k = 0; k < nz; ++k) {
    std::vector<Complex> c(nx);
    for (std::size_t m = 0; m < nx; ++m)
      for (std::size_t i = 0; i < nx; ++i)
        c[m] += filled[k * nx + i] * std::polar(1.0, -kTwoPi * static_cast<double>(m * i % nx) / n);
    for (std::size_t i = 0; i < nx; ++i) {
      Complex v = 0;
      for (std::size_t m = 0; m < nx; ++m)
        v += c[m] * rot[m] * std::polar(1.0, kTwoPi * static_cast<double>(m * i % nx) / n);
      out[k * nx + i] = v.real() / n;
    }
  }
  if (masked) restoreMask(values.data(), out);
  return out;
}

bool isCircularShift(const std::vector<double>& s, const std::vector<double>& x, std::size_t nz,
                     std::size_t nx, double tol) {
  double scale = 0;
  for (std::size_t k = 0; k < nz; ++k) {
    double sum = 0, n = 0;
    for (std::size_t i = 0; i < nx; ++i)
      if (std::isfinite(x[k * nx + i])) sum += x[k * nx + i], n += 1;
    for (std::size_t i = 0; i < nx; ++i)
      if (std::isfinite(x[k * nx + i])) scale += std::pow(x[k * nx + i] - sum / n, 2);
  }
  const double limit = tol * tol * scale;
  for (std::size_t shift = 0; shift < nx; ++shift) {
    double d = 0;
    for (std::size_t k = 0; k < nz && d <= limit; ++k)
      for (std::size_t i = 0; i < nx; ++i) {
        const double a = s[k * nx + (i + shift) % nx], b = x[k * nx + i];
        if (std::isfinite(a) && std::isfinite(b)) d += (a - b) * (a - b);
      }
    if (d <= limit) return true;
  }
  return false;
}

}  // namespace liqcrit::surrogates
