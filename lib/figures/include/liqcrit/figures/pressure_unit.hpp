// The unit a pressure of this magnitude is shown in (tables and figures): MPa, kPa or Pa.
#pragma once

namespace liqcrit::figures {

struct PressureUnit {
  double scale;      // multiply Pa by this
  const char* name;  // "MPa", "kPa" or "Pa"
};

inline PressureUnit pressureUnit(double magnitude) {
  if (magnitude >= 1e6) return {1e-6, "MPa"};
  if (magnitude >= 1e3) return {1e-3, "kPa"};
  return {1.0, "Pa"};
}

}  // namespace liqcrit::figures
