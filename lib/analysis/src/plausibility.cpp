#include "liqcrit/analysis/plausibility.hpp"

#include <cmath>
#include <sstream>
#include <utility>

namespace liqcrit::analysis {

namespace {

std::string pa(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v << " Pa";
  return os.str();
}

}  // namespace

FrameCounts countFrame(const FieldView& f, double sigmaN) {
  FrameCounts c;
  c.cells = f.grid->cells();
  double sum = 0.0;
  for (std::size_t i = 0; i < c.cells; ++i) {
    const double v = f.values[i];
    if (isMissing(v)) {
      ++c.masked;
      continue;
    }
    sum += v;
    if (v < -sigmaN) ++c.belowLoad;
    if (isMissing(c.lowest) || v < c.lowest) c.lowest = v;
  }
  if (c.masked < c.cells) c.mean = sum / static_cast<double>(c.cells - c.masked);
  return c;
}

PlausibilityCheck::PlausibilityCheck(std::string where, std::string units, double unitFactor)
    : where_(std::move(where)), units_(std::move(units)), unitFactor_(unitFactor) {}

std::vector<std::string> PlausibilityCheck::frame(std::size_t index, const FieldView& f,
                                                  double sigmaN) {
  std::vector<std::string> out;
  if (!(sigmaN > 0.0) || !std::isfinite(sigmaN)) return out;  // refused elsewhere, one line
  const FrameCounts c = countFrame(f, sigmaN);
  const std::string at = where_ + ": frame " + std::to_string(index) + ": ";
  if (!meanSaid_ && c.mean > 3.0 * sigmaN) {
    meanSaid_ = true;
    out.push_back(at + "the layer mean " + pa(c.mean) + " is above 3 sigma_n (sigma_n = " +
                  pa(sigmaN) + "): are the pressure units and sigma_n right?");
  }
  // A map in kPa (or larger units) with sigma_n below 1 kPa: sigma_n was likely meant in them.
  if (!sigmaSaid_ && unitFactor_ >= 1e3 && sigmaN < 1e3) {
    sigmaSaid_ = true;
    out.push_back(where_ + ": sigma_n = " + pa(sigmaN) + " is below 1 kPa for a map given in " +
                  units_ + ": was sigma_n meant in " + units_ + "?");
  }
  if (!belowSaid_ && c.belowLoad > 0) {
    belowSaid_ = true;
    out.push_back(at + std::to_string(c.belowLoad) + " of " + std::to_string(c.cells) +
                  " cells below -sigma_n (" + pa(-sigmaN) + "; lowest " + pa(c.lowest) +
                  "): suction beyond the load, or a missing-value marker such as -999 "
                  "(declare it as _FillValue or missing_value)");
  }
  if (!maskedSaid_ && c.masked > 0) {
    maskedSaid_ = true;
    out.push_back(at + std::to_string(c.masked) + " of " + std::to_string(c.cells) +
                  " cells masked (missing values): the criteria use the valid cells only");
  }
  return out;
}

}  // namespace liqcrit::analysis
