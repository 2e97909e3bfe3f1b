// `validate --figure FILE.svg`: the time history of one run in the layout of the seed paper's
// Figure 2 (docs/validation.md), one panel below the other, lettered (a), (b), ... in the order
// they appear:
//   mean P / sigma_n; max P / sigma_n;
//   the rows where the row average <P>_h >= (1 - tol) sigma_n at every frame, with the
//       episodes where the best surface is liquefied as a strip above;
//   mu_a with an arrow at every event: dark when a plane explains it, light when planes miss
//       it, and a mark where only a surface explains it;
//   the pressure map at a chosen event (the frame at or before its onset) with its best
//       plane and best surface (the `analyze --figure` drawing); not drawn when the map is
//       uniform (a lumped pressure: one colour), and its caption says when the episode falls
//       between frames (the caption says a surface explains the event, but the drawn frame's
//       best surface is below sigma_n).
// Without in-run criteria or maps the panels that need them are left out, so the same drawing
// gives the paper's Figure 1 for an undrained run (P and mu_a over time). Element ids name the
// panels by kind (panel-a: mean P, panel-b: max P, panel-c: rows, panel-d: mu_a, panel-f: the
// map), whatever their letters. The width grows to hold the longest line of text; numbers in
// the title and caption are written with 4 significant digits.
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
  // The rows panel: per frame, its time and the liquefied flag of each row (bottom row first).
  std::vector<double> frameTimes;
  std::vector<std::vector<char>> rowsLiquefied;
  // The map panel: a complete SVG document from writeFigureSvg, or empty. Its root element's
  // data-uniform="yes" (every cell equal) and data-surface-margin (the drawn best surface's
  // margin) decide the two cases above.
  std::string eventMap;
  std::string eventMapCaption;
};

void writeValidationFigure(std::ostream& out, const ValidationFigureData& d);

}  // namespace liqcrit::figures
