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

}  // namespace liqcrit
