#include "liqcrit/io/axes.hpp"

#include "reader_common.hpp"

namespace liqcrit::io {

std::optional<std::string> dimensionRole(const std::string& name, const std::string& axis,
                                         const std::string& standardName, bool hasPositive,
                                         const std::string& units) {
  using namespace detail;
  std::optional<Role> r = roleFromAxis(axis);
  if (!r) r = roleFromName(name);
  if (!r) r = roleFromStandardName(standardName);
  if (!r && hasPositive) r = Role::kZ;
  if (!r && lower(units).find(" since ") != std::string::npos) r = Role::kTime;
  if (!r) return std::nullopt;
  return std::string(roleName(*r));
}

double lengthFactor(const std::string& units, const std::string& where) {
  return detail::lengthUnitFactor(units, where);
}

}  // namespace liqcrit::io
