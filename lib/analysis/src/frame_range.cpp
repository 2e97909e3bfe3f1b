#include "liqcrit/analysis/frame_range.hpp"

#include <charconv>

#include "liqcrit/error.hpp"

namespace liqcrit::analysis {

namespace {

// Parses an optional signed integer; empty -> fallback. Negative values count from the end.
long long parseBound(const std::string& s, long long fallback, std::size_t count,
                     const std::string& text) {
  if (s.empty()) return fallback;
  long long v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size())
    throw InputError("--frames '" + shortened(text) + "': '" + shortened(s) +
                     "' is not an integer (use A:B, A:, :B or N)");
  if (v < 0) v += static_cast<long long>(count);
  return v;
}

}  // namespace

FrameRange parseFrameRange(const std::string& text, std::size_t count) {
  const auto n = static_cast<long long>(count);
  long long b = 0, e = n;
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    b = parseBound(text, 0, count, text);
    if (text.empty()) throw InputError("--frames is empty (use A:B, A:, :B or N)");
    if (b < 0 || b >= n)
      throw InputError("--frames '" + shortened(text) + "': frame " + shortened(text) +
                       " is outside 0.." + std::to_string(n - 1));
    e = b + 1;
  } else {
    b = parseBound(text.substr(0, colon), 0, count, text);
    e = parseBound(text.substr(colon + 1), n, count, text);
    if (b < 0) b = 0;
    if (e > n) e = n;
  }
  if (b >= e)
    throw InputError("--frames '" + shortened(text) + "' selects no frame of the " +
                     std::to_string(n) + " in the file");
  return {static_cast<std::size_t>(b), static_cast<std::size_t>(e)};
}

}  // namespace liqcrit::analysis
