// Surrogate maps for the null tests of the best surface's excess over the best plane
// (docs/validation.md "Null models"). A map is nz rows x nx columns, periodic in x, row-major
// ([z][x]); every surrogate keeps each row's mean, hence the best plane, and destroys some
// of the structure a connected surface could follow:
//
//   shuffle-rows  each row shifted circularly by its own random offset. Keeps every row's
//                 values and power spectrum; destroys every cross-spectrum between rows (the
//                 vertical correlation too, which biases the test where rows are correlated).
//   phase         multivariate phase randomisation (Prichard & Theiler 1994, Phys. Rev. Lett.
//                 73, 951): the real FFT of every row along x; at each wavenumber 1 .. ceil(nx/2)
//                 - 1 one uniform random phase, the same for every row, added to every row's
//                 coefficient; wavenumber 0 (the row mean) and, for even nx, the Nyquist term
//                 kept unchanged; inverse FFT. Keeps every row's mean, power spectrum and every
//                 cross-spectrum between rows (so the vertical correlation at every x-lag);
//                 destroys the alignment of phases across wavenumbers, i.e. localised,
//                 non-Gaussian structure such as a thin connected band. Values are no longer
//                 the original ones (Gaussianised).
//   iaaft         multivariate iterative amplitude-adjusted surrogate (Schreiber & Schmitz 1996,
//                 Phys. Rev. Lett. 77, 635; multivariate form Schreiber & Schmitz 2000, Physica D
//                 142, 346): starts from the phase surrogate above (one shared phase draw), then
//                 alternates (a) per row, replace the Fourier amplitudes by the original row's
//                 while rotating all rows' phases at wavenumber m by one common angle, the one
//                 closest to the current iterate (keeps the cross-spectra in this step), and
//                 (b) per row, rank-order the values onto the original row's sorted values;
//                 until no rank changes or `maxIterations`. Ends with step (b): every row holds
//                 exactly the original row's values (so its mean); spectra approximately.
//                 A surrogate can converge to a circular shift of the original map; it is then
//                 flagged (`Draw::collapsed`) and the caller decides (excessTest counts them).
//
// Masked cells (NaN): before the transform every masked cell is filled with the mean of its
// row's valid cells (0 for a row with none), and after it the NaN is put back in the same cell.
// The filled row keeps its mean exactly; the mean of the valid cells of a surrogate row then
// differs from the original's by the surrogate's values at the masked cells. shuffle-rows moves
// values and NaN together (the masked cells move with the row), as it always did.
//
// Deterministic: every draw comes from the caller's liqcrit::Rng, in a fixed order (one
// below(nx) per row for shuffle-rows; one uniform() per randomised wavenumber for phase/iaaft).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "liqcrit/field.hpp"
#include "liqcrit/rng.hpp"

namespace liqcrit::surrogates {

enum class Method { kShuffleRows, kPhase, kIaaft };

// "shuffle-rows", "phase", "iaaft"; throws InputError naming `option` and the value otherwise.
Method methodOf(const std::string& name, const std::string& option = "--null");
const char* nameOf(Method m);

struct SurrogateOptions {
  Method method = Method::kPhase;
  int maxIterations = 100;          // iaaft
  double collapseTolerance = 1e-9;  // iaaft: relative L2 distance to a shift that counts as one
};

// One surrogate's by-products.
struct Draw {
  bool collapsed = false;  // iaaft: the surrogate is a circular shift of the original
  int iterations = 0;      // iaaft: the iterations run
};

// Makes surrogates of maps of one shape (keeps its FFT plans and buffers; not thread-safe).
class SurrogateMaker {
 public:
  SurrogateMaker(std::size_t nz, std::size_t nx, SurrogateOptions options = {});
  ~SurrogateMaker();
  SurrogateMaker(const SurrogateMaker&) = delete;
  SurrogateMaker& operator=(const SurrogateMaker&) = delete;

  // Writes one surrogate of `values` (nz nx, [z][x]) to `out` (resized).
  Draw make(const double* values, Rng& rng, std::vector<double>& out);

  std::size_t nz() const;
  std::size_t nx() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The slow references of the tests: the phase surrogate by a direct O(nx^2) DFT per row,
// drawing the same phases in the same order as SurrogateMaker (NaN policy included).
std::vector<double> phaseSurrogateReference(const std::vector<double>& values, std::size_t nz,
                                            std::size_t nx, Rng& rng);
// Whether `s` is a circular shift (the same shift for every row) of `x` within a relative L2
// tolerance: min over shifts of |s - shift(x)| <= tol |x - row means| (masked cells skipped).
bool isCircularShift(const std::vector<double>& s, const std::vector<double>& x, std::size_t nz,
                     std::size_t nx, double tol);

// The null test of one map: the excess (best surface - best plane) / sigma_n of the map against
// that of `surrogates` surrogate maps (the core's planar criterion and 2D surface search, K = 1,
// evaluated on each). rank = 1 + the surrogates with an excess >= the map's (1: above all);
// pValue = rank / (surrogates + 1). Quantiles interpolate linearly (5, 50, 95%).
struct ExcessTest {
  double excess = 0, plane = 0, surface = 0;  // the map's excess; its plane, surface (Pa)
  std::size_t rank = 1;
  double pValue = 1;
  double q05 = 0, q50 = 0, q95 = 0, mean = 0;  // of the surrogates' excess
  double liquefiedShare = 0;  // surrogates with sigma_n - surface <= tolerance sigma_n
  std::size_t collapsed = 0;  // iaaft surrogates that were a shift of the map
  std::vector<double> surrogateExcess;
};

class ExcessTester {
 public:
  // `grid` is kept by pointer (it must outlive the tester).
  ExcessTester(const Grid& grid, SurrogateOptions options = {});
  ~ExcessTester();
  ExcessTester(const ExcessTester&) = delete;
  ExcessTester& operator=(const ExcessTester&) = delete;

  ExcessTest test(const double* values, double sigmaN, double tolerance, int surrogates, Rng& rng);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liqcrit::surrogates
