// `--frames A:B` parsing: a half-open range of 0-based frame indices, Python-slice style.
//   "5"   -> frame 5 only        "2:7" -> 2,3,4,5,6
//   "3:"  -> 3 to the last       ":4"  -> 0,1,2,3        "-1" -> the last frame
// Negative bounds count from the end. The range is clipped to the series; an empty result is an
// error reported by the caller with the file name.
#pragma once

#include <cstddef>
#include <string>

namespace liqcrit::analysis {

struct FrameRange {
  std::size_t begin = 0, end = 0;  // [begin, end)
};

// Throws InputError naming `text` when it is not a valid selection for `count` frames.
FrameRange parseFrameRange(const std::string& text, std::size_t count);

}  // namespace liqcrit::analysis
