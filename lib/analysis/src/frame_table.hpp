// analyze's table: one line a frame (pressures in the unit of the first frame's sigma_n), then a
// closing line per criterion (frames liquefied, the highest margin and its frame).
#pragma once

#include <ostream>
#include <vector>

#include "liqcrit/figures/pressure_unit.hpp"
#include "liqcrit/frame_report.hpp"

namespace liqcrit::analysis {

class FrameTable {
 public:
  FrameTable(std::ostream& os, const std::vector<const Criterion*>& criteria, double firstSigmaN,
             double tolerance);
  void row(const FrameReport& r);
  void summary();

 private:
  struct Tally {
    std::size_t liquefied = 0, bestFrame = 0;
    double bestMargin = kMissing;
  };
  static constexpr int kValue = 12, kMargin = 10;
  std::ostream& os_;
  std::vector<const Criterion*> criteria_;
  figures::PressureUnit unit_;
  std::vector<Tally> tally_;
  std::size_t frames_ = 0;
};

}  // namespace liqcrit::analysis
