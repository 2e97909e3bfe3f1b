// Plausibility of a map against its sigma_n: the mistakes a lab user makes that still give an
// answer (pressures in the wrong unit, sigma_n in kPa read as Pa, a missing-value marker such
// as -999 read as a pressure, masked cells). analyze prints each warning once on stderr and
// the Python module raises it with warnings.warn; neither changes the results or the exit code.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "liqcrit/field.hpp"

namespace liqcrit::analysis {

// What the checks count on one frame.
struct FrameCounts {
  std::size_t cells = 0, masked = 0;
  std::size_t belowLoad = 0;  // valid cells below -sigma_n
  double mean = kMissing;     // of the valid cells, Pa
  double lowest = kMissing;   // Pa
};
FrameCounts countFrame(const FieldView& f, double sigmaN);

class PlausibilityCheck {
 public:
  // `where` names the input ("FILE: variable 'p'", "DataArray 'p'"); `units` are the units the
  // values were given in ("" for none) and `unitFactor` Pa per one of them.
  PlausibilityCheck(std::string where, std::string units, double unitFactor);

  // The warnings frame `index` raises that no earlier frame raised, one line each (no prefix):
  //   the layer mean above 3 sigma_n; sigma_n below 1 kPa for a map given in kPa or larger
  //   units; cells below -sigma_n, with their count; masked cells, with their count.
  std::vector<std::string> frame(std::size_t index, const FieldView& f, double sigmaN);

 private:
  std::string where_, units_;
  double unitFactor_;
  bool meanSaid_ = false, sigmaSaid_ = false, belowSaid_ = false, maskedSaid_ = false;
};

}  // namespace liqcrit::analysis
