#include "frame_table.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "liqcrit/criteria.hpp"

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
                       double firstSigmaN, const TableSettings& settings)
    : os_(os),
      criteria_(criteria),
      unit_(figures::pressureUnit(firstSigmaN)),
      settings_(settings),
      tally_(criteria.size()) {
  for (const Criterion* c : criteria_) sufficient_.push_back(criterionEntry(c->name()).sufficient);
}

void FrameTable::header(const FrameReport& first) {
  os_ << "# pressures in " << unit_.name
      << "; margin = (best - sigma_n) / sigma_n; liquefied: sigma_n - best <= "
      << settings_.tolerance << " sigma_n\n";
  const double valid = first.scalar("p_mean", "valid_cells");
  const double slope = first.scalar("surface", "slope");  // after --max-angle's conversion
  os_ << "# periodic: " << (settings_.periodic ? "yes" : "no")
      << "; surface slope K = " << (std::isnan(slope) ? settings_.slope : static_cast<int>(slope))
      << " (rows per column); coarse-graining: " << settings_.coarseGrain << "; masked cells: "
      << (std::isnan(valid) ? std::string("?")
                            : std::to_string(settings_.cells - static_cast<std::size_t>(valid)))
      << " of " << settings_.cells << " (frame " << first.index << ")\n";
  os_ << std::left << std::setw(7) << "frame" << std::setw(11) << "time_s" << std::setw(10)
      << "sigma_n";
  for (const Criterion* c : criteria_) {
    os_ << std::setw(kValue) << c->name() << std::setw(kMargin) << "margin";
    if (c->name() == "planar") os_ << std::setw(kValue) << "plane_z_m";
    if (c->name() == "surface")
      os_ << std::setw(kValue) << "surf_z_m" << std::setw(kValue) << "z_range_m"
          << std::setw(kMargin) << "excess";
  }
  os_ << std::setw(kVerdict) << "liquefied"
      << " p>=sn\n";
}

// The best surface's mean height, height range and (surface - plane) / sigma_n.
void FrameTable::surfaceColumns(const FrameReport& r) {
  const std::vector<double>* z = r.field("surface", "z");
  double mean = kMissing, range = kMissing;
  if (z && !z->empty() && std::none_of(z->begin(), z->end(), isMissing)) {
    double sum = 0.0;
    for (double v : *z) sum += v;
    mean = sum / static_cast<double>(z->size());
    const auto [lo, hi] = std::minmax_element(z->begin(), z->end());
    range = *hi - *lo;
  }
  const CriterionRecord* surface = r.find("surface");
  const CriterionRecord* plane = r.find("planar");
  const double excess = surface && plane ? (surface->best - plane->best) / r.sigmaN : kMissing;
  os_ << std::setw(kValue) << fmt(mean, 4) << std::setw(kValue) << fmt(range, 4)
      << std::setw(kMargin) << fmt(excess, 3);
}

void FrameTable::row(const FrameReport& r) {
  if (frames_ == 0) header(r);
  os_ << std::left << std::setw(7) << r.index << std::setw(11) << (r.time ? fmt(*r.time, 5) : "-")
      << std::setw(10) << fmt(r.sigmaN * unit_.scale, 5);
  std::string liquefied, reached;
  for (std::size_t c = 0; c < criteria_.size(); ++c) {
    const CriterionRecord& rec = r.records[c];
    os_ << std::setw(kValue) << fmt(rec.best * unit_.scale, 6) << std::setw(kMargin)
        << fmt(rec.margin, 3);
    if (rec.name == "planar") os_ << std::setw(kValue) << fmt(r.scalar("planar", "best_z"), 4);
    if (rec.name == "surface") surfaceColumns(r);
    if (sufficient_[c] && rec.liquefied) liquefied += (liquefied.empty() ? "" : ",") + rec.name;
    if (!sufficient_[c] && rec.best >= r.sigmaN) reached += (reached.empty() ? "" : ",") + rec.name;
    Tally& t = tally_[c];
    t.liquefied += (sufficient_[c] ? rec.liquefied : rec.best >= r.sigmaN) ? 1 : 0;
    if (!std::isnan(rec.margin) && (std::isnan(t.bestMargin) || rec.margin > t.bestMargin)) {
      t.bestMargin = rec.margin;
      t.bestFrame = r.index;
    }
  }
  os_ << std::setw(kVerdict) << (liquefied.empty() ? "-" : liquefied) << ' '
      << (reached.empty() ? "-" : reached) << "\n";
  ++frames_;
}

void FrameTable::summary() {
  os_ << "# " << frames_ << " frames analysed\n";
  for (std::size_t c = 0; c < criteria_.size(); ++c) {
    const Tally& t = tally_[c];
    os_ << "# " << std::left << std::setw(12) << criteria_[c]->name()
        << (sufficient_[c] ? " liquefied in " : " >= sigma_n in ") << t.liquefied << " of "
        << frames_ << " frames; highest margin " << fmt(t.bestMargin, 3);
    if (!std::isnan(t.bestMargin)) os_ << " (frame " << t.bestFrame << ")";
    if (!sufficient_[c]) os_ << " (a diagnostic, not a verdict)";
    os_ << "\n";
  }
}

}  // namespace liqcrit::analysis
