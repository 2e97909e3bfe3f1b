#include <algorithm>
#include <cctype>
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

}  // namespace liqcrit::io
