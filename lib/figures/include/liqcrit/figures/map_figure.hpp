// `analyze --figure FILE.svg`: one frame's pressure map with a colour scale, axes in metres, the
// sigma_n contour and the best plane (and best surface when computed), with the planar profile
// <P>_h(z) beside it. Plain SVG 1.1: opens in any browser, Inkscape or a LaTeX toolchain.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "liqcrit/field.hpp"
#include "liqcrit/frame_report.hpp"

namespace liqcrit::figures {

struct FigureInput {
  const Grid* grid = nullptr;
  FieldView view;
  const FrameReport* report = nullptr;
  std::string source;    // file name, for the title
  std::string variable;  // variable name, for the title
  // The scale of the map drawn (CoarseGrain::describe()), stated in the title unless empty or
  // "none" (the map as stored).
  std::string coarseGrain;
};

// Helpers shared by the SVG figures.
namespace svg {
std::vector<double> niceTicks(double lo, double hi, int n = 5);  // "nice" ticks over [lo, hi]
std::string num(double v, int precision = 4);
std::string escape(const std::string& s);  // for XML text and attributes
}  // namespace svg

// Writes the SVG document to `out` (the caller checks the stream).
void writeFigureSvg(std::ostream& out, const FigureInput& in);

}  // namespace liqcrit::figures
