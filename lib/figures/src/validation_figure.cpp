// The validation figure (validation_figure.hpp): plain SVG 1.1, one panel below the other on a
// shared time axis.
#include "liqcrit/figures/validation_figure.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <string_view>
#include <utility>

#include "liqcrit/figures/map_figure.hpp"

namespace liqcrit::figures {

namespace {

// kRight holds the labels of the reference lines (sigma_n, threshold), outside the data.
constexpr double kWidth = 900, kLeft = 80, kRight = 74, kPanelH = 110, kGap = 38;
constexpr double kEm = 0.6;  // text width estimate: about 0.6 em per character

struct Axis {
  double t0, t1, x0, x1;
  double x(double t) const { return x0 + (t - t0) / (t1 - t0) * (x1 - x0); }
};

// A time-series panel: frame, y ticks, label, and the y mapping.
struct Panel {
  double top, lo, hi;
  double y(double v) const {
    return top + kPanelH - (std::clamp(v, lo, hi) - lo) / (hi - lo) * kPanelH;
  }
};

void frame(std::ostringstream& o, const Axis& ax, const Panel& p, const std::string& id,
           const std::string& label, bool timeLabels) {
  o << "<g id=\"" << id << "\">\n<rect x=\"" << ax.x0 << "\" y=\"" << p.top << "\" width=\""
    << ax.x1 - ax.x0 << "\" height=\"" << kPanelH << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (double v : svg::niceTicks(p.lo, p.hi, 4)) {
    o << "<line x1=\"" << ax.x0 - 4 << "\" x2=\"" << ax.x0 << "\" y1=\"" << p.y(v) << "\" y2=\""
      << p.y(v) << "\" stroke=\"#444\"/><text x=\"" << ax.x0 - 6 << "\" y=\"" << p.y(v) + 4
      << "\" text-anchor=\"end\">" << svg::num(v, 3) << "</text>\n";
  }
  for (double t : svg::niceTicks(ax.t0, ax.t1, 8)) {
    o << "<line x1=\"" << ax.x(t) << "\" x2=\"" << ax.x(t) << "\" y1=\"" << p.top + kPanelH
      << "\" y2=\"" << p.top + kPanelH + 4 << "\" stroke=\"#444\"/>\n";
    if (timeLabels)
      o << "<text x=\"" << ax.x(t) << "\" y=\"" << p.top + kPanelH + 16
        << "\" text-anchor=\"middle\">" << svg::num(t, 3) << "</text>\n";
  }
  o << "<text x=\"" << ax.x0 << "\" y=\"" << p.top - 6 << "\" font-weight=\"bold\">"
    << svg::escape(label) << "</text>\n</g>\n";
}

void line(std::ostringstream& o, const Axis& ax, const Panel& p, const std::vector<double>& t,
          const std::vector<double>& v, double scale, const std::string& colour,
          const std::string& id) {
  o << "<polyline id=\"" << id << "\" fill=\"none\" stroke=\"" << colour
    << "\" stroke-width=\"1\" points=\"";
  // At most about two points per pixel column.
  const std::size_t step = std::max<std::size_t>(1, t.size() / 1600);
  for (std::size_t k = 0; k < t.size() && k < v.size(); k += step)
    if (std::isfinite(v[k])) o << ax.x(t[k]) << "," << p.y(v[k] * scale) << " ";
  o << "\"/>\n";
}

// A dashed reference line across the panel, labelled in the right margin (clear of the data).
void hline(std::ostringstream& o, const Axis& ax, const Panel& p, double v, const std::string& c,
           const std::string& label) {
  o << "<line x1=\"" << ax.x0 << "\" x2=\"" << ax.x1 << "\" y1=\"" << p.y(v) << "\" y2=\"" << p.y(v)
    << "\" stroke=\"" << c << "\" stroke-dasharray=\"5,3\"/><text x=\"" << ax.x1 + 4 << "\" y=\""
    << p.y(v) + 4 << "\" fill=\"" << c << "\">" << svg::escape(label) << "</text>\n";
}

// Numbers written with more than 4 significant digits (a caption's "t = 0.00149997 s") at 4.
// A number here: -?D+.D+ with an optional exponent, after the start, a space, '(' or '=', and
// before the end, a space or one of "),;:" (so names such as "k2.5" are left alone).
std::string fourDigits(const std::string& text) {
  const auto digits = [&](std::size_t i) {
    std::size_t j = i;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    return j;
  };
  const auto before = [&](std::size_t i) {
    return i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '(' ||
           text[i - 1] == '=';
  };
  const auto after = [&](std::size_t i) {
    return i == text.size() || std::isspace(static_cast<unsigned char>(text[i])) ||
           std::string_view("),;:").find(text[i]) != std::string_view::npos;
  };
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t j = i;
    if (before(i)) {
      if (j < text.size() && text[j] == '-') ++j;
      const std::size_t intEnd = digits(j);
      std::size_t end = std::string::npos;
      if (intEnd > j && intEnd < text.size() && text[intEnd] == '.') {
        const std::size_t fracEnd = digits(intEnd + 1);
        if (fracEnd > intEnd + 1) {
          end = fracEnd;
          if (end < text.size() && (text[end] == 'e' || text[end] == 'E')) {
            std::size_t k = end + 1;
            if (k < text.size() && (text[k] == '-' || text[k] == '+')) ++k;
            const std::size_t expEnd = digits(k);
            if (expEnd > k) end = expEnd;
          }
        }
      }
      if (end != std::string::npos && after(end)) {
        out += svg::num(std::stod(text.substr(i, end - i)), 4);
        i = end;
        continue;
      }
    }
    out += text[i++];
  }
  return out;
}

// An attribute of the nested map drawing's root element ("" when absent).
std::string rootAttribute(const std::string& svgText, const std::string& name) {
  const auto root = svgText.find("<svg ");
  const auto end = svgText.find('>', root);
  const auto at = svgText.find(" " + name + "=\"", root);
  if (root == std::string::npos || at == std::string::npos || at > end) return "";
  const auto begin = at + name.size() + 3;
  return svgText.substr(begin, svgText.find('"', begin) - begin);
}

// The panel's value range: [min(lo, min v), max(hi, max v)] of the scaled finite values.
std::pair<double, double> rangeOf(const std::vector<double>& v, double scale, double lo,
                                  double hi) {
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x * scale), hi = std::max(hi, x * scale);
  return {lo, hi};
}

// The page being drawn: panels one below the other, lettered in the order they appear.
struct Page {
  std::ostringstream o;
  Axis ax;
  double width = kWidth, y = 50;
  char letter = 'a';
  std::string label(const std::string& text) { return std::string("(") + letter++ + ") " + text; }
};

std::string muLabel(const ValidationFigureData& d) {
  return "mu_a; arrows: events (mu_a < " + svg::num(d.muThreshold) +
         "): dark = explained by a plane, light = missed by planes, orange dot = only a surface "
         "explains it";
}

const char* const kRowsLabel = "rows with <P>_h >= sigma_n (dark), surface episodes (orange strip)";

// The caption of the map panel, its numbers at 4 digits; when it says a surface explains the
// event but the drawn frame's best surface is below sigma_n, the episode fell between frames.
std::string mapCaption(const ValidationFigureData& d) {
  std::string c = fourDigits(d.eventMapCaption);
  const std::string margin = rootAttribute(d.eventMap, "data-surface-margin");
  char* end = nullptr;
  const double m = margin.empty() ? kMissing : std::strtod(margin.c_str(), &end);
  if (c.find("a surface explains it") != std::string::npos && m < 0.0)
    c += " (the episode falls between frames)";
  return c;
}

// Wide enough for the longest line of text at its font size (the title: 14 px, the rest 11).
double pageWidth(const ValidationFigureData& d) {
  std::size_t chars = std::max(muLabel(d).size(), std::string(kRowsLabel).size()) + 4;
  if (!d.eventMap.empty()) chars = std::max(chars, mapCaption(d).size() + 4);
  const double text = kLeft + kEm * 11.0 * static_cast<double>(chars);
  const double title = kLeft + kEm * 14.0 * static_cast<double>(fourDigits(d.title).size());
  return std::max({kWidth, text + 20.0, title + 20.0});
}

void pressurePanels(Page& pg, const ValidationFigureData& d, double s) {
  const struct {
    const std::vector<double>& v;
    const char *id, *label, *line;
  } panels[] = {{d.pMean, "panel-a", "mean P / sigma_n", "mean-p"},
                {d.pMax, "panel-b", "max P / sigma_n", "max-p"}};
  for (const auto& pp : panels) {
    if (pp.v.empty()) continue;
    const auto [lo, hi] = rangeOf(pp.v, s, 0.0, 1.2);
    const Panel p{pg.y, lo, hi};
    frame(pg.o, pg.ax, p, pp.id, pg.label(pp.label), false);
    hline(pg.o, pg.ax, p, 1.0, "#c0392b", "sigma_n");
    line(pg.o, pg.ax, p, d.t, pp.v, s, "#1f4e9c", pp.line);
    pg.y += kPanelH + kGap;
  }
}

void rowsPanel(Page& pg, const ValidationFigureData& d) {
  if (d.rowsLiquefied.empty()) return;
  std::ostringstream& o = pg.o;
  const Axis& ax = pg.ax;
  const double y = pg.y;
  const std::size_t nz = d.rowsLiquefied.front().size();
  const Panel p{y, 0.0, static_cast<double>(nz)};
  frame(o, ax, p, "panel-c", pg.label(kRowsLabel), false);
  o << "<g id=\"liquefied-rows\">\n";
  for (std::size_t f = 0; f < d.frameTimes.size(); ++f) {
    const double xa = ax.x(d.frameTimes[f]);
    const double xb = f + 1 < d.frameTimes.size() ? ax.x(d.frameTimes[f + 1]) : xa + 1.5;
    for (std::size_t k = 0; k < nz; ++k)
      if (d.rowsLiquefied[f][k])
        o << "<rect x=\"" << xa << "\" y=\"" << p.y(static_cast<double>(k + 1)) << "\" width=\""
          << std::max(1.0, xb - xa) << "\" height=\"" << kPanelH / static_cast<double>(nz)
          << "\" fill=\"#222\"/>\n";
  }
  o << "</g>\n<g id=\"surface-episodes\">\n";
  for (std::size_t k = 0; k < d.surfaceLiquefied.size() && k < d.t.size(); ++k)
    if (d.surfaceLiquefied[k])
      o << "<rect x=\"" << ax.x(d.t[k]) << "\" y=\"" << y + 1 << "\" width=\"1\" height=\"5\" "
        << "fill=\"#e67e22\"/>\n";
  o << "</g>\n";
  o << "<text x=\"" << kLeft - 40 << "\" y=\"" << y + kPanelH / 2 << "\" transform=\"rotate(-90 "
    << kLeft - 40 << " " << y + kPanelH / 2 << ")\" text-anchor=\"middle\">row</text>\n";
  pg.y += kPanelH + kGap;
}

void muPanel(Page& pg, const ValidationFigureData& d) {
  std::ostringstream& o = pg.o;
  const Axis& ax = pg.ax;
  const auto [lo, hi] = rangeOf(d.mu, 1.0, -0.05, 0.3);
  const Panel p{pg.y, lo, hi * 1.15};
  frame(o, ax, p, "panel-d", pg.label(muLabel(d)), true);
  hline(o, ax, p, d.muThreshold, "#888", "threshold");
  line(o, ax, p, d.t, d.mu, 1.0, "#222", "mu-a");
  o << "<g id=\"events\">\n";
  for (const auto& e : d.events) {
    const double x = ax.x(e.onset);
    const std::string c = e.byPlane ? "#222" : "#bbb";
    o << "<path d=\"M" << x << "," << p.top + 4 << " L" << x << "," << p.top + 22 << " M" << x - 4
      << "," << p.top + 15 << " L" << x << "," << p.top + 22 << " L" << x + 4 << "," << p.top + 15
      << "\" stroke=\"" << c << "\" stroke-width=\"2\" fill=\"none\"/>\n";
    if (e.bySurface && !e.byPlane)
      o << "<circle cx=\"" << x << "\" cy=\"" << p.top + 28 << "\" r=\"3.5\" fill=\"#e67e22\"/>\n";
  }
  o << "</g>\n<text x=\"" << (ax.x0 + ax.x1) / 2 << "\" y=\"" << pg.y + kPanelH + 32
    << "\" text-anchor=\"middle\">shear time (s)</text>\n";
  pg.y += kPanelH + 50;
}

// The analyze drawing of the event's frame, nested: its root <svg> placed below the time
// panels, scaled down to the page's width. A uniform (lumped) map is not drawn: one colour
// says nothing that panels (a) and (b) do not.
void mapPanel(Page& pg, const ValidationFigureData& d) {
  if (d.eventMap.empty()) return;
  if (rootAttribute(d.eventMap, "data-uniform") == "yes") {
    pg.o << "<text id=\"no-map\" x=\"" << kLeft << "\" y=\"" << pg.y
         << "\" font-style=\"italic\">no pressure map: the pore pressure is uniform (lumped) in "
            "this run</text>\n";
    pg.y += 16;
    return;
  }
  std::string embedded = d.eventMap;
  const auto decl = embedded.find("?>");
  if (decl != std::string::npos) embedded = embedded.substr(decl + 2);
  const std::string root = "<svg xmlns=\"http://www.w3.org/2000/svg\"";
  const auto at = embedded.find(root);
  double w = 800, h = 400;
  const auto wAt = embedded.find("width=\""), hAt = embedded.find("height=\"");
  if (wAt != std::string::npos) w = std::stod(embedded.substr(wAt + 7));
  if (hAt != std::string::npos) h = std::stod(embedded.substr(hAt + 8));
  const double scale = std::min(1.0, (pg.width - 20.0) / w);
  const auto rootEnd = at == std::string::npos ? at : embedded.find(" viewBox=", at);
  if (rootEnd != std::string::npos) {
    std::ostringstream pos;
    pos << std::fixed << std::setprecision(2) << "<svg x=\"10\" y=\"" << pg.y + 10 << "\" width=\""
        << w * scale << "\" height=\"" << h * scale << "\"";
    embedded.replace(at, rootEnd - at, pos.str());
  }
  pg.o << "<text x=\"" << kLeft << "\" y=\"" << pg.y << "\" font-weight=\"bold\">"
       << svg::escape(pg.label(mapCaption(d))) << "</text>\n<g id=\"panel-f\">" << embedded
       << "</g>\n";
  pg.y += 20 + h * scale;
}

}  // namespace

void writeValidationFigure(std::ostream& out, const ValidationFigureData& d) {
  Page pg;
  pg.o << std::fixed << std::setprecision(2);
  pg.width = pageWidth(d);
  const double t0 = d.t.empty() ? 0.0 : d.t.front(), t1 = d.t.empty() ? 1.0 : d.t.back();
  pg.ax = Axis{t0, t1 > t0 ? t1 : t0 + 1.0, kLeft, pg.width - kRight};
  pressurePanels(pg, d, d.sigmaN > 0 ? 1.0 / d.sigmaN : 1.0);
  rowsPanel(pg, d);
  muPanel(pg, d);
  mapPanel(pg, d);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << std::fixed << std::setprecision(2)
      << pg.width << "\" height=\"" << pg.y << "\" viewBox=\"0 0 " << pg.width << " " << pg.y
      << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" << kLeft
      << "\" y=\"24\" font-size=\"14\" font-weight=\"bold\">" << svg::escape(fourDigits(d.title))
      << "</text>\n"
      << pg.o.str() << "</svg>\n";
}

}  // namespace liqcrit::figures
