// analyze's table: two comment lines (units, margin and tolerance; periodicity, slope bound,
// coarse-graining and the masked cells of the first frame), a header, one line a frame
// (pressures in the unit of the first frame's sigma_n), then a closing line per criterion
// (frames liquefied, the highest margin and its frame).
//
// The `liquefied` column lists the sufficient criteria (CriterionEntry::sufficient) that call
// the frame liquefied; the diagnostics p_mean and p_max go to `p>=sn` when they reach sigma_n.
// The best surface's columns: its mean height, its height range, and its excess over the best
// plane, (surface - plane) / sigma_n.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "liqcrit/figures/pressure_unit.hpp"
#include "liqcrit/frame_report.hpp"

namespace liqcrit::analysis {

// What the table's second line states about the analysis.
struct TableSettings {
  double tolerance = kDefaultTolerance;
  bool periodic = false;
  int slope = 1;
  std::size_t cells = 0;             // cells of a frame
  std::string coarseGrain = "none";  // CoarseGrain::describe() of the scale used
};

class FrameTable {
 public:
  FrameTable(std::ostream& os, const std::vector<const Criterion*>& criteria, double firstSigmaN,
             const TableSettings& settings);
  void row(const FrameReport& r);
  void summary();

 private:
  struct Tally {
    std::size_t liquefied = 0, bestFrame = 0;
    double bestMargin = kMissing;
  };
  void header(const FrameReport& first);
  void surfaceColumns(const FrameReport& r);
  static constexpr int kValue = 12, kMargin = 10, kVerdict = 31;  // planar,surface,arc,percolation
  std::ostream& os_;
  std::vector<const Criterion*> criteria_;
  std::vector<bool> sufficient_;
  figures::PressureUnit unit_;
  TableSettings settings_;
  std::vector<Tally> tally_;
  std::size_t frames_ = 0;
};

}  // namespace liqcrit::analysis
