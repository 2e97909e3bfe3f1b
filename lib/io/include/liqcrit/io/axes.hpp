// How the readers name a dimension's role and convert coordinate units: the one table that the
// netCDF reader and the Python package (xarray objects) both use (docs/io.md "Frames and axes").
#pragma once

#include <optional>
#include <string>

namespace liqcrit::io {

// "time", "z", "y" or "x" for a dimension, decided in this order: the CF `axis` attribute of its
// coordinate (X, Y, Z, T), its name (time/t/frame..., z/height/depth/row..., y, x/col...), the
// coordinate's `standard_name`, a `positive` attribute (CF: vertical axes only), units
// "<unit> since <date>" (time). nullopt when none decides. Empty strings are absent attributes.
std::optional<std::string> dimensionRole(const std::string& name, const std::string& axis = "",
                                         const std::string& standardName = "",
                                         bool hasPositive = false, const std::string& units = "");

// Metres per unit of a length `units` string (m, mm, cm, dm, km, um and their long names;
// empty = m). Throws InputError naming `where` otherwise.
double lengthFactor(const std::string& units, const std::string& where);

}  // namespace liqcrit::io
