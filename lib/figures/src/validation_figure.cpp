// The validation figure (validation_figure.hpp): plain SVG 1.1, one panel below the other on a
// shared time axis.
#include "liqcrit/figures/validation_figure.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>

#include "liqcrit/figures/map_figure.hpp"

namespace liqcrit::figures {

namespace {

constexpr double kWidth = 900, kLeft = 80, kRight = 30, kPanelH = 110, kGap = 38;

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

void hline(std::ostringstream& o, const Axis& ax, const Panel& p, double v, const std::string& c,
           const std::string& label) {
  o << "<line x1=\"" << ax.x0 << "\" x2=\"" << ax.x1 << "\" y1=\"" << p.y(v) << "\" y2=\"" << p.y(v)
    << "\" stroke=\"" << c << "\" stroke-dasharray=\"5,3\"/><text x=\"" << ax.x1 - 4 << "\" y=\""
    << p.y(v) - 3 << "\" text-anchor=\"end\" fill=\"" << c << "\">" << svg::escape(label)
    << "</text>\n";
}

// The panel's value range: [min(lo, min v), max(hi, max v)] of the scaled finite values.
std::pair<double, double> rangeOf(const std::vector<double>& v, double scale, double lo,
                                  double hi) {
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x * scale), hi = std::max(hi, x * scale);
  return {lo, hi};
}

}  // namespace

void writeValidationFigure(std::ostream& out, const ValidationFigureData& d) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  const double t0 = d.t.empty() ? 0.0 : d.t.front(), t1 = d.t.empty() ? 1.0 : d.t.back();
  const Axis ax{t0, t1 > t0 ? t1 : t0 + 1.0, kLeft, kWidth - kRight};
  const double s = d.sigmaN > 0 ? 1.0 / d.sigmaN : 1.0;
  double y = 50;
  // (a) and (b): the same panel for the mean and the maximum.
  const struct {
    const std::vector<double>& v;
    const char *id, *label, *line;
  } pressurePanels[] = {{d.pMean, "panel-a", "(a) mean P / sigma_n", "mean-p"},
                        {d.pMax, "panel-b", "(b) max P / sigma_n", "max-p"}};
  for (const auto& pp : pressurePanels) {
    if (pp.v.empty()) continue;
    const auto [lo, hi] = rangeOf(pp.v, s, 0.0, 1.2);
    const Panel p{y, lo, hi};
    frame(o, ax, p, pp.id, pp.label, false);
    hline(o, ax, p, 1.0, "#c0392b", "sigma_n");
    line(o, ax, p, d.t, pp.v, s, "#1f4e9c", pp.line);
    y += kPanelH + kGap;
  }
  if (!d.rowsLiquefied.empty()) {
    const std::size_t nz = d.rowsLiquefied.front().size();
    const Panel p{y, 0.0, static_cast<double>(nz)};
    frame(o, ax, p, "panel-c",
          "(c) rows with <P>_h >= sigma_n (dark), surface episodes (orange strip)", false);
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
    y += kPanelH + kGap;
  }
  {
    const auto [lo, hi] = rangeOf(d.mu, 1.0, -0.05, 0.3);
    const Panel p{y, lo, hi * 1.15};
    frame(o, ax, p, "panel-d",
          "(d) mu_a; arrows: events (mu_a < " + svg::num(d.muThreshold) +
              "): dark = explained by a plane, light = missed by planes, orange dot = only a "
              "surface explains it",
          true);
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
        o << "<circle cx=\"" << x << "\" cy=\"" << p.top + 28
          << "\" r=\"3.5\" fill=\"#e67e22\"/>\n";
    }
    o << "</g>\n<text x=\"" << (ax.x0 + ax.x1) / 2 << "\" y=\"" << y + kPanelH + 32
      << "\" text-anchor=\"middle\">shear time (s)</text>\n";
    y += kPanelH + 50;
  }
  double height = y;
  std::string embedded;
  if (!d.eventMap.empty()) {
    // The analyze drawing, nested: its root <svg> placed below the time panels.
    embedded = d.eventMap;
    const auto decl = embedded.find("?>");
    if (decl != std::string::npos) embedded = embedded.substr(decl + 2);
    const std::string root = "<svg xmlns=\"http://www.w3.org/2000/svg\"";
    const auto at = embedded.find(root);
    // Its size, scaled down to the figure's width (the viewBox keeps the proportions).
    double w = 800, h = 400;
    const auto wAt = embedded.find("width=\""), hAt = embedded.find("height=\"");
    if (wAt != std::string::npos) w = std::stod(embedded.substr(wAt + 7));
    if (hAt != std::string::npos) h = std::stod(embedded.substr(hAt + 8));
    const double scale = std::min(1.0, (kWidth - 20.0) / w);
    const auto rootEnd = at == std::string::npos ? at : embedded.find(" viewBox=", at);
    if (rootEnd != std::string::npos) {
      std::ostringstream pos;
      pos << std::fixed << std::setprecision(2) << "<svg x=\"10\" y=\"" << y + 10 << "\" width=\""
          << w * scale << "\" height=\"" << h * scale << "\"";
      embedded.replace(at, rootEnd - at, pos.str());
    }
    o << "<text x=\"" << kLeft << "\" y=\"" << y << "\" font-weight=\"bold\">(f) "
      << svg::escape(d.eventMapCaption) << "</text>\n<g id=\"panel-f\">" << embedded << "</g>\n";
    height += 20 + h * scale;
  }
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
      << std::fixed << std::setprecision(2) << height << "\" viewBox=\"0 0 " << kWidth << " "
      << height << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" << kLeft
      << "\" y=\"24\" font-size=\"14\" font-weight=\"bold\">" << svg::escape(d.title) << "</text>\n"
      << o.str() << "</svg>\n";
}

}  // namespace liqcrit::figures
