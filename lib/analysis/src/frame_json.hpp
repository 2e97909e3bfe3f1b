// analyze's JSON: the frame object (the contract keys index, time, sigma_n, mean, max, max_at,
// then one object per criterion, named as in the list, with its declared fields).
#pragma once

#include "liqcrit/field.hpp"
#include "liqcrit/frame_report.hpp"
#include "liqcrit/io/json_writer.hpp"

namespace liqcrit::analysis {

void writeJsonFrame(io::JsonWriter& js, const Grid& g, const FrameReport& r);

}  // namespace liqcrit::analysis
