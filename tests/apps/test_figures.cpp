// The SVG drawings (lib/figures): width from the text, 4-digit numbers, consecutive panel letters,
// the legend's lines, no map for a uniform run, and the caption of an episode between frames.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "liqcrit/criteria.hpp"
#include "liqcrit/figures/map_figure.hpp"
#include "liqcrit/figures/validation_figure.hpp"

namespace liqcrit::test {
namespace {

// The number in attribute `name` of the element that starts at `at` (NaN when absent). Plain
// string search: <regex> makes GCC 12 warn (maybe-uninitialized) in the sanitizer build.
double attributeAt(const std::string& svg, std::size_t at, const std::string& name) {
  if (at == std::string::npos) return std::nan("");
  const std::size_t end = svg.find('>', at);
  const std::size_t a = svg.find(" " + name + "=\"", at);
  if (a == std::string::npos || a > end) return std::nan("");
  return std::stod(svg.substr(a + name.size() + 3));
}

double svgWidth(const std::string& svg) {
  const double w = attributeAt(svg, svg.find("<svg "), "width");
  EXPECT_TRUE(std::isfinite(w));
  return std::isfinite(w) ? w : 0.0;
}

// One frame's drawing: a 4 x 6 map with a band of `band` Pa at row 2 under sigma_n = 1 Pa.
std::string mapSvg(const std::vector<double>& values, const std::string& source) {
  static const Grid grid = Grid::uniform2D(4, 6, 0.001, 0.001);
  auto owned = makeCriteria(selectCriteria("planar,surface", 2), grid, CriteriaOptions{});
  FrameReport r;
  r.index = 3;
  r.time = 0.00149997;
  r.sigmaN = 1.0;
  for (const auto& c : owned) r.criteria.push_back(c.get());
  const FieldView view{&grid, values.data()};
  r.records = evaluateCriteria(owned, view, CriterionContext{1.0, kDefaultTolerance});
  std::ostringstream os;
  figures::writeFigureSvg(os, figures::FigureInput{&grid, view, &r, source, "p", "none"});
  return os.str();
}

TEST(Figures, MapWidthHoldsTheTitleAndTheLegendNamesEveryLine) {
  std::vector<double> v(24, 0.2);
  for (int i = 0; i < 6; ++i) v[2 * 6 + i] = 0.8;
  const std::string source(150, 'a');
  const std::string svg = mapSvg(v, source);
  // The title (15 px bold, ~0.6 em a character) starts at x = 80 and is not cut.
  EXPECT_GE(svgWidth(svg), 80 + 0.6 * 15 * static_cast<double>(source.size() + 25));
  EXPECT_NE(svg.find(source + " (p), frame 3, t = 0.0015 s"), std::string::npos);
  for (const char* item :
       {"planar profile &lt;P&gt;_h(z)", "sigma_n (profile)", "sigma_n (1 - tolerance) (profile)",
        "best plane on the profile", "best surface average (profile)"})
    EXPECT_NE(svg.find(item), std::string::npos) << item;
  EXPECT_EQ(svg.find("data-uniform"), std::string::npos);
  EXPECT_NE(mapSvg(std::vector<double>(24, 0.5), "u.nc").find("data-uniform=\"yes\""),
            std::string::npos);
}

TEST(Figures, ValidationPanelsAreLetteredInOrderAndTheCaptionSaysBetweenFrames) {
  figures::ValidationFigureData d;
  d.title = "run.nc: validation (tolerance 0.04, window 0.001 s)";
  d.sigmaN = 1.0;
  d.t = {0.0, 0.001, 0.002};
  d.mu = {0.3, 0.005, 0.3};
  d.events = {{0.001, false, true}};
  std::vector<double> v(24, 0.2);  // the drawn frame's best surface is below sigma_n
  v[0] = 0.3;
  d.eventMap = mapSvg(v, "run.nc");
  d.eventMapCaption =
      "event 0 at t = 0.00149997 s (planes miss it, a surface explains it): frame 3 at t = "
      "0.00149997 s";
  std::ostringstream os;
  figures::writeValidationFigure(os, d);
  const std::string svg = os.str();
  // No mean, max or rows panels: mu_a is (a), the map (b).
  EXPECT_NE(svg.find(">(a) mu_a; arrows"), std::string::npos);
  EXPECT_NE(svg.find(">(b) event 0 at t = 0.0015 s (planes miss it, a surface explains it): "
                     "frame 3 at t = 0.0015 s (the episode falls between frames)</text>"),
            std::string::npos)
      << svg.substr(0, 3000);
  // The threshold's label sits in the right margin, outside the panel.
  const std::size_t label = svg.find(">threshold<");
  ASSERT_NE(label, std::string::npos);
  const double x = attributeAt(svg, svg.rfind("<text ", label), "x");
  ASSERT_TRUE(std::isfinite(x));
  EXPECT_GT(x, svgWidth(svg) - 74);
  d.eventMap = mapSvg(std::vector<double>(24, 0.5), "run.nc");
  std::ostringstream uniform;
  figures::writeValidationFigure(uniform, d);
  EXPECT_EQ(uniform.str().find("panel-f"), std::string::npos);
}

}  // namespace
}  // namespace liqcrit::test
