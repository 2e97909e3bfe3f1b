// Contact forces written by hand for the traction tests: grains at (x, z) and pairs (i, j) with
// the force on grain i, viewed as the simulator's ContactForcesView.
#pragma once

#include <cstdint>
#include <vector>

#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim::test {

struct Contacts {
  std::vector<double> x, z, shift, fx, fz;
  std::vector<std::uint32_t> i, j;
  ContactForcesView view() const {
    return {i.size(),  x.size(),  i.data(), j.data(), shift.data(),
            fx.data(), fz.data(), x.data(), z.data()};
  }
};

}  // namespace liqcrit::sim::test
