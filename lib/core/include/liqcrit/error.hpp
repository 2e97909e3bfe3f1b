// Errors a user can act on. The message is one line naming the file, variable, key or value that
// is wrong; apps print it after "liqcrit: " and exit non-zero. Programming errors stay asserts.
#pragma once

#include <stdexcept>
#include <string>

namespace liqcrit {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// A user's value as a message echoes it: whole up to `max` characters, else its first `max`
// and "..." (a 5,000-character value must not make a 5,000-character line).
inline std::string shortened(const std::string& value, std::size_t max = 80) {
  return value.size() <= max ? value : value.substr(0, max) + "...";
}

}  // namespace liqcrit
