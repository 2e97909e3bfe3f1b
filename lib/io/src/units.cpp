#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <string>

#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "reader_common.hpp"

namespace liqcrit::io {

double pressureUnitFactor(const std::string& units, const std::string& where) {
  std::string u;
  for (char c : units) {
    if (!std::isspace(static_cast<unsigned char>(c))) u.push_back(c);
  }
  // Spaces are gone: "N m-2" is "Nm-2".
  if (u.empty() || u == "Pa" || u == "pa" || u == "pascal" || u == "pascals" || u == "N/m2" ||
      u == "Nm-2" || u == "N/m^2" || u == "Nm^-2" || u == "kgm-1s-2")
    return 1.0;
  if (u == "kPa" || u == "kpa") return 1e3;
  if (u == "MPa" || u == "mpa") return 1e6;
  if (u == "GPa") return 1e9;
  if (u == "hPa" || u == "mbar") return 1e2;
  if (u == "bar") return 1e5;
  if (u == "dbar") return 1e4;               // oceanographic pressure
  if (u == "atm") return 101325.0;           // standard atmosphere
  if (u == "psi") return 6894.757293168361;  // lbf/in^2 (NIST SP 811)
  throw InputError(where + ": units '" + detail::shortText(units) +
                   "' are not a pressure unit liqcrit converts " +
                   "(Pa, hPa, kPa, MPa, GPa, mbar, bar, dbar, atm, psi)");
}

double parsePressure(const std::string& text, const std::string& where) {
  return detail::parsePressureText(text, where);
}

std::optional<bool> periodicFromText(const std::string& text) {
  return detail::parseYesNo(text);
}

namespace {

// A number with an optional unit: `factor` turns the unit into SI (throwing InputError for one
// it does not know). `expected` and `units` complete the one-line refusals; `sinceRefused`
// refuses CF time axes ("days since ...").
double parseQuantity(const std::string& text, const std::string& where, const char* expected,
                     const char* units, double (*factor)(const std::string&, const std::string&),
                     bool sinceRefused) {
  const std::string t = detail::trim(text);
  const char* begin = t.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  const std::string unit = detail::trim(std::string(end));
  const bool number = end != begin && errno == 0 && std::isfinite(v);
  if (!number || (sinceRefused && unit.find("since") != std::string::npos))
    throw InputError(where + " '" + detail::shortText(text) + "': expected " + expected);
  try {
    return v * factor(unit, where);
  } catch (const InputError&) {
    throw InputError(where + " '" + detail::shortText(text) + "': '" + detail::shortText(unit) +
                     "' is not " + units);
  }
}

}  // namespace

double parseDuration(const std::string& text, const std::string& where) {
  return parseQuantity(text, where, "a time in seconds or with a unit ('0.02 s', '20 ms')",
                       "a time unit (s, ms, us, min, h, d)", detail::timeUnitFactor, true);
}

double parseLength(const std::string& text, const std::string& where) {
  return parseQuantity(text, where, "a length in metres or with a unit ('0.004', '4 mm')",
                       "a length unit (m, cm, mm, um)", detail::lengthUnitFactor, false);
}

CoarseGrain parseCoarseGrain(const std::string& text, const std::string& where) {
  const std::string t = detail::trim(text);
  if (t == "none") return CoarseGrain::none();
  if (t == "model") return CoarseGrain::model();
  double length = 0.0;
  try {
    length = parseLength(t, where);
  } catch (const InputError&) {
    throw InputError(where + " '" + detail::shortText(text) +
                     "': expected none, model or a length (in m, or with a unit: '4 mm')");
  }
  if (!(length > 0.0))
    throw InputError(where + " '" + detail::shortText(text) +
                     "': a coarse-graining length must be positive");
  return CoarseGrain::tent(length);
}

}  // namespace liqcrit::io

namespace liqcrit::io {

namespace {
std::string numberText(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}
}  // namespace

double frameSigmaN(const std::optional<double>& given, const FrameSource& src, std::size_t k) {
  double s = kMissing;
  std::string from;
  if (given) {
    s = *given;
    from = "--sigma-n";
  } else if (src.sigmaN().size() == 1) {
    s = src.sigmaN()[0];
    from = src.path() + ": sigma_n";
  } else if (src.sigmaN().size() == src.frameCount() && !src.sigmaN().empty()) {
    s = src.sigmaN()[k];
    from = src.path() + ": sigma_n[" + std::to_string(k) + "]";
  } else {
    throw InputError(src.path() +
                     ": no sigma_n in the file (attribute or variable); give --sigma-n PA");
  }
  if (!(s > 0.0) || !std::isfinite(s))
    throw InputError(from + " = " + (std::isnan(s) ? std::string("nan") : numberText(s)) +
                     " Pa: sigma_n must be a positive number of pascals");
  return s;
}

double sigmaNFromAttributes(const std::optional<double>& number,
                            const std::optional<std::string>& text, const std::string& units,
                            const std::string& where) {
  std::optional<std::vector<double>> numbers;
  if (number) numbers = std::vector<double>{*number};
  const std::optional<std::vector<double>> v =
      detail::sigmaNFromAttribute(numbers, number ? std::nullopt : text, units, 1, where);
  if (!v || v->empty()) throw InputError(where + ": no sigma_n");
  return v->front();
}

std::vector<double> sigmaNFromAttributes(const std::optional<std::vector<double>>& numbers,
                                         const std::optional<std::string>& text,
                                         const std::string& units, std::size_t frameCount,
                                         const std::string& where) {
  return detail::sigmaNFromAttribute(numbers, numbers ? std::nullopt : text, units, frameCount,
                                     where)
      .value_or(std::vector<double>{});
}

}  // namespace liqcrit::io
