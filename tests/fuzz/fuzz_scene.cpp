// libFuzzer target over scene descriptions: parse, validate (every problem in one message), and
// for a valid scene the cost estimate and the round trip parseScene(formatScene(s)) == s.
// A clean InputError is the expected outcome for a bad scene.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_tally.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace {
liqcrit::fuzz::Tally gTally;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gTally.started();
  using namespace liqcrit;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sim::SceneDef s = sim::loadScene(text, {}, "fuzz.ini");
    const sim::SceneCost cost = sim::estimateCost(s);
    if (!(cost.steps > 0.0) || !(cost.memoryBytes > 0.0)) std::abort();
    const std::string formatted = sim::formatScene(s);
    const sim::SceneDef back = sim::loadScene(formatted, {}, "formatted");
    if (sim::formatScene(back) != formatted) std::abort();  // the round trip must be exact
  } catch (const InputError&) {
    ++gTally.cleanErrors;
  }
  return 0;
}
