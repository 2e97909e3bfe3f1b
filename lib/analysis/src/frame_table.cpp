#include "frame_table.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace liqcrit::analysis {

namespace {
std::string fmt(double v, int precision) {
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}
}  // namespace

FrameTable::FrameTable(std::ostream& os, const std::vector<const Criterion*>& criteria,
                       double firstSigmaN, double tolerance)
    : os_(os),
      criteria_(criteria),
      unit_(figures::pressureUnit(firstSigmaN)),
      tally_(criteria.size()) {
  os_ << "# pressures in " << unit_.name
      << "; margin = (best - sigma_n) / sigma_n; liquefied: sigma_n - best <= " << tolerance
      << " sigma_n\n";
  os_ << std::left << std::setw(7) << "frame" << std::setw(11) << "time_s" << std::setw(10)
      << "sigma_n";
  for (const Criterion* c : criteria_) {
    os_ << std::setw(kValue) << c->name() << std::setw(kMargin) << "margin";
    if (c->name() == "planar") os_ << std::setw(kValue) << "plane_z_m";
  }
  os_ << "liquefied\n";
}

void FrameTable::row(const FrameReport& r) {
  os_ << std::left << std::setw(7) << r.index << std::setw(11) << (r.time ? fmt(*r.time, 5) : "-")
      << std::setw(10) << fmt(r.sigmaN * unit_.scale, 5);
  std::string liquefied;
  for (std::size_t c = 0; c < criteria_.size(); ++c) {
    const CriterionRecord& rec = r.records[c];
    os_ << std::setw(kValue) << fmt(rec.best * unit_.scale, 6) << std::setw(kMargin)
        << fmt(rec.margin, 3);
    if (rec.name == "planar") os_ << std::setw(kValue) << fmt(r.scalar("planar", "best_z"), 4);
    if (rec.liquefied) liquefied += (liquefied.empty() ? "" : ",") + rec.name;
    Tally& t = tally_[c];
    t.liquefied += rec.liquefied ? 1 : 0;
    if (!std::isnan(rec.margin) && (std::isnan(t.bestMargin) || rec.margin > t.bestMargin)) {
      t.bestMargin = rec.margin;
      t.bestFrame = r.index;
    }
  }
  os_ << (liquefied.empty() ? "-" : liquefied) << "\n";
  ++frames_;
}

void FrameTable::summary() {
  os_ << "# " << frames_ << " frames analysed\n";
  for (std::size_t c = 0; c < criteria_.size(); ++c) {
    const Tally& t = tally_[c];
    os_ << "# " << std::left << std::setw(12) << criteria_[c]->name() << " liquefied in "
        << t.liquefied << " of " << frames_ << " frames; highest margin " << fmt(t.bestMargin, 3);
    if (!std::isnan(t.bestMargin)) os_ << " (frame " << t.bestFrame << ")";
    os_ << "\n";
  }
}

}  // namespace liqcrit::analysis
