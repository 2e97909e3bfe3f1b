// `validate --figure FILE.svg`: the time history of one run in the layout of the seed paper's
// Figure 2 (docs/validation.md):
//   (a) mean P / sigma_n; (b) max P / sigma_n;
//   (c) the rows where the row average <P>_h >= (1 - tol) sigma_n at every frame, with the
//       episodes where the best surface is liquefied as a strip above;
//   (d) mu_a with an arrow at every event: dark when a plane explains it, light when planes miss
//       it, and a mark where only a surface explains it;
//   (f) the pressure map at a chosen event (the frame at or before its onset) with its best
//       plane and best surface (the `analyze --figure` drawing).
// Without in-run criteria or maps the panels that need them are left out, so the same drawing
// gives the paper's Figure 1 for an undrained run (P and mu_a over time).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace liqcrit::figures {

struct ValidationFigureData {
  std::string title;
  double sigmaN = 0.0;
  std::vector<double> t, pMean, pMax, mu;  // series (p_* may be empty)
  std::vector<char> surfaceLiquefied;      // per record (may be empty)
  double muThreshold = 0.01;
  struct Event {
    double onset = 0.0;
    bool byPlane = false, bySurface = false;
  };
  std::vector<Event> events;
  // Panel (c): per frame, its time and the liquefied flag of each row (bottom row first).
  std::vector<double> frameTimes;
  std::vector<std::vector<char>> rowsLiquefied;
  // Panel (f): a complete SVG document (from writeFigureSvg) or empty.
  std::string eventMap;
  std::string eventMapCaption;
};

void writeValidationFigure(std::ostream& out, const ValidationFigureData& d);

}  // namespace liqcrit::figures
