#include "liqcrit/figures/map_figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/figures/pressure_unit.hpp"

namespace liqcrit::figures {

namespace svg {

// "Nice" tick positions covering [lo, hi] (about n ticks).
std::vector<double> niceTicks(double lo, double hi, int n) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string num(double v, int precision) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

}  // namespace svg

using svg::escape;
using svg::niceTicks;
using svg::num;

namespace {

// Viridis, sampled at 9 points (perceptually uniform, readable in grey and by most colour-blind
// readers); linear interpolation between samples.
constexpr std::array<std::array<double, 3>, 9> kViridis{{{68, 1, 84},
                                                         {71, 44, 122},
                                                         {59, 81, 139},
                                                         {44, 113, 142},
                                                         {33, 144, 141},
                                                         {39, 173, 129},
                                                         {92, 200, 99},
                                                         {170, 220, 50},
                                                         {253, 231, 37}}};

std::string colour(double t) {
  if (!std::isfinite(t)) return "#d9d9d9";
  t = std::clamp(t, 0.0, 1.0) * (kViridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(i);
  char buf[8];
  const auto c = [&](int ch) {
    return static_cast<int>(std::lround(kViridis[i][ch] * (1 - f) + kViridis[i + 1][ch] * f));
  };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c(0), c(1), c(2));
  return buf;
}

// What the figure draws, taken from the frame's criterion records.
struct Scene {
  const Grid* g = nullptr;
  FieldView view;
  const FrameReport* r = nullptr;
  std::size_t jSection = 0;               // 3D: the x-z section through the maximum's y
  double x0 = 0, x1 = 0, z0 = 0, z1 = 0;  // physical extents (cell edges), m
  double vmin = 0, vmax = 1;              // colour range, Pa
  PressureUnit pu{1.0, "Pa"};
  bool masked = false;   // some cell of the section is masked
  bool uniform = false;  // every valid cell equal (a lumped, uniform pressure)
  // Best plane, best surface (heights per column of the section), planar profile.
  double planeZ = kMissing, planeBest = kMissing, planeMargin = kMissing;
  bool planeLiquefied = false;
  std::vector<double> surfaceZ;
  double surfaceBest = kMissing, surfaceMargin = kMissing;
  bool surfaceLiquefied = false, surfaceSearched = false;
  std::string surfaceLabel;
  const std::vector<double>* profile = nullptr;
  const std::vector<double>* intervals = nullptr;

  double cell(std::size_t k, std::size_t i) const { return view(k, jSection, i); }
};

// Text width estimate: about 0.6 em per character (Helvetica's average advance).
constexpr double kEm = 0.6, kMaxWidth = 2400;

struct Layout {
  double mapX = 80, mapY = 0, mapW = 0, mapH = 0;
  double barX = 0, barW = 16;
  double profX = 0, profW = 240;
  double legendY = 0, width = 0, height = 0;
  double titleY = 22, lineH = 16;
  int subtitleLines = 2;
};

Scene makeScene(const FigureInput& in) {
  Scene s;
  s.g = in.grid;
  s.view = in.view;
  s.r = in.report;
  const Grid& g = *s.g;
  const FrameReport& r = *s.r;
  const std::size_t nz = g.nz(), nx = g.nx();
  if (g.rank() == 3) {
    const double yMax = r.scalar("p_max", "y");
    std::size_t best = 0;
    for (std::size_t j = 0; j < g.ny(); ++j)
      if (std::abs(g.y.centres[j] - yMax) < std::abs(g.y.centres[best] - yMax)) best = j;
    s.jSection = best;
  }
  s.x0 = g.x.centres.front() - 0.5 * g.x.cellWidth(0);
  s.x1 = g.x.centres.back() + 0.5 * g.x.cellWidth(nx - 1);
  s.z0 = g.z.centres.front() - 0.5 * g.z.cellWidth(0);
  s.z1 = g.z.centres.back() + 0.5 * g.z.cellWidth(nz - 1);
  double vmin = r.sigmaN, vmax = r.sigmaN;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = s.cell(k, i);
      if (std::isfinite(v))
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
      else
        s.masked = true;
    }
  double lo = kMissing, hi = kMissing;
  for (std::size_t c = 0; c < g.cells(); ++c) {
    const double v = s.view.values[c];
    if (std::isfinite(v))
      lo = std::isnan(lo) ? v : std::min(lo, v), hi = std::isnan(hi) ? v : std::max(hi, v);
  }
  s.uniform = std::isfinite(lo) && lo == hi;
  if (!(vmax > vmin)) vmax = vmin + 1.0;
  s.vmin = vmin;
  s.vmax = vmax;
  s.pu = pressureUnit(std::max(std::abs(vmin), std::abs(vmax)));
  if (const CriterionRecord* p = r.find("planar")) {
    s.planeZ = r.scalar("planar", "best_z");
    s.planeBest = p->best;
    s.planeMargin = p->margin;
    s.planeLiquefied = p->liquefied;
    s.profile = r.field("planar", "profile");
    s.intervals = r.field("planar", "intervals");
  }
  if (const CriterionRecord* sr = r.find("surface")) {
    s.surfaceBest = sr->best;
    s.surfaceMargin = sr->margin;
    s.surfaceLiquefied = sr->liquefied;
    const std::vector<double>* z = r.field("surface", "z");
    s.surfaceSearched = !std::isnan(sr->best) && z && z->size() == g.rowCells();
    if (s.surfaceSearched)
      s.surfaceZ.assign(z->begin() + static_cast<std::ptrdiff_t>(s.jSection * nx),
                        z->begin() + static_cast<std::ptrdiff_t>((s.jSection + 1) * nx));
    std::ostringstream label;
    const double k = r.scalar("surface", "slope"), angle = r.scalar("surface", "slope_angle_deg");
    if (s.surfaceSearched) {
      label << "best surface (K = " << num(k) << ", " << num(angle, 3)
            << " deg) <P> = " << num(s.surfaceBest * s.pu.scale) << " " << s.pu.name << ": "
            << (s.surfaceLiquefied ? "LIQUEFIED" : "not liquefied") << " (margin "
            << num(100 * s.surfaceMargin, 3) << "%)";
    } else {
      const std::string certificate = r.category("surface", "certificate");
      label << "surface criterion proven by " << (certificate.empty() ? "bounds" : certificate)
            << ": " << (s.surfaceLiquefied ? "LIQUEFIED" : "not liquefied");
    }
    s.surfaceLabel = label.str();
  }
  return s;
}

// The title and subtitle lines (the surface's line is Scene::surfaceLabel).
struct TitleText {
  std::string title, subtitle;
};

TitleText titleText(const Scene& s, const FigureInput& in) {
  const FrameReport& r = *s.r;
  std::ostringstream title;
  title << in.source << " (" << in.variable << "), frame " << r.index;
  if (r.time) title << ", t = " << num(*r.time) << " s";
  if (s.g->rank() == 3) title << ", section y = " << num(s.g->y.centres[s.jSection]) << " m";
  if (!in.coarseGrain.empty() && in.coarseGrain != "none")
    title << ", coarse-grained: " << in.coarseGrain;
  std::ostringstream sub;
  sub << "sigma_n = " << num(r.sigmaN * s.pu.scale) << " " << s.pu.name << ", tolerance "
      << num(r.tolerance) << ";  best plane <P>_h = " << num(s.planeBest * s.pu.scale) << " "
      << s.pu.name << " at z = " << num(s.planeZ)
      << " m: " << (s.planeLiquefied ? "LIQUEFIED" : "not liquefied") << " (margin "
      << num(100 * s.planeMargin, 3) << "%)";
  return {title.str(), sub.str()};
}

// Map sized to the physical aspect within limits; colour bar; profile panel; legend below. The
// width also holds the title lines (about kEm of the font size per character).
Layout makeLayout(const Scene& s, const TitleText& text) {
  Layout L;
  const double aspect = (s.x1 - s.x0) / (s.z1 - s.z0);
  const double maxW = aspect > 2.0 ? 720 : 520, maxH = 560, minSide = 160;
  L.mapW = maxW;
  L.mapH = maxW / aspect;
  if (L.mapH > maxH) {
    L.mapH = maxH;
    L.mapW = maxH * aspect;
  }
  L.mapW = std::max(L.mapW, minSide);
  L.mapH = std::max(L.mapH, minSide);
  L.subtitleLines = s.surfaceLabel.empty() ? 1 : 2;
  L.mapY = L.titleY + L.lineH * (L.subtitleLines + 1) + 24;
  L.barX = L.mapX + L.mapW + 18;
  // Colour-bar ticks and label (~90 px), then the profile's z tick labels and label (~70 px).
  L.profX = L.barX + L.barW + 170;
  const double textW = std::max({kEm * 15.0 * static_cast<double>(text.title.size()),
                                 kEm * 12.0 * static_cast<double>(text.subtitle.size()),
                                 kEm * 12.0 * static_cast<double>(s.surfaceLabel.size())});
  L.width = std::min(std::max({L.profX + L.profW + 40, 760.0, L.mapX + textW + 20}), kMaxWidth);
  L.legendY = L.mapY + L.mapH + 52;
  L.height = L.legendY + 3 * L.lineH + 12;
  return L;
}

struct Mapper {
  const Scene& s;
  const Layout& L;
  double x(double v) const { return L.mapX + (v - s.x0) / (s.x1 - s.x0) * L.mapW; }
  double z(double v) const { return L.mapY + L.mapH - (v - s.z0) / (s.z1 - s.z0) * L.mapH; }
};

void drawTitle(std::ostringstream& o, const Scene& s, const Layout& L, const TitleText& text) {
  std::string t = text.title;
  const auto maxChars = static_cast<std::size_t>((L.width - L.mapX) / (kEm * 15.0));
  if (t.size() > maxChars) t = "..." + t.substr(t.size() - maxChars + 3);  // beyond kMaxWidth
  o << "<text x=\"" << L.mapX << "\" y=\"" << L.titleY
    << "\" font-size=\"15\" font-weight=\"bold\">" << escape(t) << "</text>\n"
    << "<text x=\"" << L.mapX << "\" y=\"" << L.titleY + L.lineH + 4 << "\">"
    << escape(text.subtitle) << "</text>\n";
  if (!s.surfaceLabel.empty())
    o << "<text x=\"" << L.mapX << "\" y=\"" << L.titleY + 2 * L.lineH + 4 << "\">"
      << escape(s.surfaceLabel) << "</text>\n";
}

void drawMap(std::ostringstream& o, const Scene& s, const Mapper& m) {
  const Grid& g = *s.g;
  const std::size_t nz = g.nz(), nx = g.nx();
  // Block-averaged to at most 256 x 256 rectangles (masked cells stay out of means).
  const std::size_t bz = (nz + 255) / 256, bx = (nx + 255) / 256;
  o << "<g id=\"map\" shape-rendering=\"crispEdges\">\n";
  for (std::size_t k = 0; k < nz; k += bz) {
    for (std::size_t i = 0; i < nx; i += bx) {
      double sum = 0;
      int c = 0;
      for (std::size_t kk = k; kk < std::min(nz, k + bz); ++kk)
        for (std::size_t ii = i; ii < std::min(nx, i + bx); ++ii) {
          const double v = s.cell(kk, ii);
          if (std::isfinite(v)) sum += v, ++c;
        }
      const double v = c ? sum / c : kMissing;
      const std::size_t ke = std::min(nz, k + bz) - 1, ie = std::min(nx, i + bx) - 1;
      const double xa = m.x(g.x.centres[i] - 0.5 * g.x.cellWidth(i));
      const double xb = m.x(g.x.centres[ie] + 0.5 * g.x.cellWidth(ie));
      const double za = m.z(g.z.centres[ke] + 0.5 * g.z.cellWidth(ke));
      const double zb = m.z(g.z.centres[k] - 0.5 * g.z.cellWidth(k));
      o << "<rect x=\"" << xa << "\" y=\"" << za << "\" width=\"" << (xb - xa + 0.3)
        << "\" height=\"" << (zb - za + 0.3) << "\" fill=\""
        << colour((v - s.vmin) / (s.vmax - s.vmin)) << "\"/>\n";
    }
  }
  o << "</g>\n";
}

// The sigma_n contour by marching squares on the cell-centre lattice; on a periodic layer the
// square between the last and the first column is drawn at both edges (clipped to the map).
// White over a dark casing, so it reads on every colour of the scale.
void drawContour(std::ostringstream& o, const Scene& s, const Mapper& m) {
  const Grid& g = *s.g;
  const std::size_t nz = g.nz(), nx = g.nx();
  const double level = s.r->sigmaN;
  const double period = s.x1 - s.x0;
  std::ostringstream d;
  d << std::fixed << std::setprecision(2);
  const auto square = [&](std::size_t k, std::size_t i, std::size_t i2, double xa, double xb) {
    const double a = s.cell(k, i), b = s.cell(k, i2), c = s.cell(k + 1, i2), e = s.cell(k + 1, i);
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || !std::isfinite(e)) return;
    const double xs[4] = {xa, xb, xb, xa};
    const double zs[4] = {g.z.centres[k], g.z.centres[k], g.z.centres[k + 1], g.z.centres[k + 1]};
    const double vs[4] = {a, b, c, e};
    std::vector<std::pair<double, double>> pts;
    for (int q = 0; q < 4; ++q) {
      const int f = (q + 1) % 4;
      if ((vs[q] >= level) != (vs[f] >= level)) {
        const double t = (level - vs[q]) / (vs[f] - vs[q]);
        pts.emplace_back(xs[q] + t * (xs[f] - xs[q]), zs[q] + t * (zs[f] - zs[q]));
      }
    }
    for (std::size_t p = 0; p + 1 < pts.size(); p += 2)
      d << "M" << m.x(pts[p].first) << " " << m.z(pts[p].second) << "L" << m.x(pts[p + 1].first)
        << " " << m.z(pts[p + 1].second);
  };
  for (std::size_t k = 0; k + 1 < nz; ++k) {
    for (std::size_t i = 0; i + 1 < nx; ++i)
      square(k, i, i + 1, g.x.centres[i], g.x.centres[i + 1]);
    if (g.x.periodic && nx > 1) {
      const double xa = g.x.centres[nx - 1], xb = g.x.centres[0] + period;
      square(k, nx - 1, 0, xa, xb);
      square(k, nx - 1, 0, xa - period, xb - period);
    }
  }
  const std::string path = d.str();
  o << "<g id=\"sigma-n-contour\" clip-path=\"url(#map-clip)\" fill=\"none\">\n"
    << "<path stroke=\"#222\" stroke-width=\"3.2\" d=\"" << path << "\"/>\n"
    << "<path stroke=\"white\" stroke-width=\"1.6\" d=\"" << path << "\"/>\n</g>\n";
}

// Best surface first (wide, orange), best plane on top (dashed red): both stay visible where
// they coincide.
void drawPlaneAndSurface(std::ostringstream& o, const Scene& s, const Layout& L, const Mapper& m) {
  const Grid& g = *s.g;
  const std::size_t nx = g.nx();
  if (s.surfaceSearched && s.surfaceZ.size() == nx) {
    const double zFirst = s.surfaceZ.front(), zLast = s.surfaceZ.back();
    const bool periodic = g.x.periodic;
    const double zEdge0 = periodic ? 0.5 * (zFirst + zLast) : zFirst;
    const double zEdge1 = periodic ? 0.5 * (zFirst + zLast) : zLast;
    o << "<path id=\"best-surface\" fill=\"none\" stroke=\"#ff7f00\" stroke-width=\"4\" "
         "stroke-linejoin=\"round\" stroke-opacity=\"0.9\" d=\"M"
      << m.x(s.x0) << " " << m.z(zEdge0);
    for (std::size_t i = 0; i < nx; ++i)
      o << "L" << m.x(g.x.centres[i]) << " " << m.z(s.surfaceZ[i]);
    o << "L" << m.x(s.x1) << " " << m.z(zEdge1) << "\"/>\n";
  }
  if (std::isfinite(s.planeZ)) {
    const double y = m.z(s.planeZ);
    o << "<line id=\"best-plane\" x1=\"" << L.mapX << "\" y1=\"" << y << "\" x2=\""
      << L.mapX + L.mapW << "\" y2=\"" << y
      << "\" stroke=\"#e41a1c\" stroke-width=\"2\" stroke-dasharray=\"7 4\"/>\n";
  }
}

void drawAxes(std::ostringstream& o, const Scene& s, const Layout& L, const Mapper& m) {
  o << "<rect x=\"" << L.mapX << "\" y=\"" << L.mapY << "\" width=\"" << L.mapW << "\" height=\""
    << L.mapH << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double t : niceTicks(s.x0, s.x1)) {
    const double x = m.x(t);
    o << "<line x1=\"" << x << "\" y1=\"" << L.mapY + L.mapH << "\" x2=\"" << x << "\" y2=\""
      << L.mapY + L.mapH + 5 << "\" stroke=\"black\"/><text x=\"" << x << "\" y=\""
      << L.mapY + L.mapH + 18 << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
  }
  for (double t : niceTicks(s.z0, s.z1)) {
    const double y = m.z(t);
    o << "<line x1=\"" << L.mapX - 5 << "\" y1=\"" << y << "\" x2=\"" << L.mapX << "\" y2=\"" << y
      << "\" stroke=\"black\"/><text x=\"" << L.mapX - 8 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">" << num(t) << "</text>\n";
  }
  o << "<text x=\"" << L.mapX + L.mapW / 2 << "\" y=\"" << L.mapY + L.mapH + 36
    << "\" text-anchor=\"middle\">x (m)</text>\n"
    << "<text transform=\"translate(" << L.mapX - 58 << "," << L.mapY + L.mapH / 2
    << ") rotate(-90)\" text-anchor=\"middle\">z (m)</text>\n";
}

void drawColourBar(std::ostringstream& o, const Scene& s, const Layout& L) {
  const int steps = 64;
  o << "<g id=\"colour-bar\">\n";
  for (int q = 0; q < steps; ++q) {
    const double y = L.mapY + L.mapH - (q + 1) * L.mapH / steps;
    o << "<rect x=\"" << L.barX << "\" y=\"" << y << "\" width=\"" << L.barW << "\" height=\""
      << L.mapH / steps + 0.5 << "\" fill=\"" << colour((q + 0.5) / steps) << "\"/>\n";
  }
  o << "<rect x=\"" << L.barX << "\" y=\"" << L.mapY << "\" width=\"" << L.barW << "\" height=\""
    << L.mapH << "\" fill=\"none\" stroke=\"black\"/>\n";
  const auto sb = [&](double v) {
    return L.mapY + L.mapH - (v - s.vmin) / (s.vmax - s.vmin) * L.mapH;
  };
  double widest = 0;
  const double ySigma = sb(s.r->sigmaN);
  for (double t : niceTicks(s.vmin * s.pu.scale, s.vmax * s.pu.scale)) {
    const double y = sb(t / s.pu.scale);
    const std::string label = num(t);
    widest = std::max(widest, 7.0 * static_cast<double>(label.size()));
    o << "<line x1=\"" << L.barX + L.barW << "\" y1=\"" << y << "\" x2=\"" << L.barX + L.barW + 4
      << "\" y2=\"" << y << "\" stroke=\"black\"/>";
    if (std::abs(y - ySigma) > 11)  // the sigma_n label takes precedence
      o << "<text x=\"" << L.barX + L.barW + 7 << "\" y=\"" << y + 4 << "\">" << label << "</text>";
    o << "\n";
  }
  o << "<line x1=\"" << L.barX - 4 << "\" y1=\"" << ySigma << "\" x2=\"" << L.barX + L.barW + 4
    << "\" y2=\"" << ySigma << "\" stroke=\"#222\" stroke-width=\"3.2\"/>"
    << "<line x1=\"" << L.barX - 4 << "\" y1=\"" << ySigma << "\" x2=\"" << L.barX + L.barW + 4
    << "\" y2=\"" << ySigma << "\" stroke=\"white\" stroke-width=\"1.6\"/>"
    << "<text x=\"" << L.barX + L.barW + 7 << "\" y=\"" << ySigma + 4
    << "\" font-weight=\"bold\">sigma_n</text>\n"
    << "<text id=\"colour-bar-label\" transform=\"translate("
    << L.barX + L.barW + 26 + std::max(widest, 52.0) << "," << L.mapY + L.mapH / 2
    << ") rotate(-90)\" text-anchor=\"middle\">pore pressure P (" << s.pu.name
    << ")</text>\n</g>\n";
}

// <P>_h(z) against z on the map's z scale, with the intervals where it reaches the level.
void drawProfile(std::ostringstream& o, const Scene& s, const Layout& L, const Mapper& m) {
  if (!s.profile) return;
  const Grid& g = *s.g;
  const double level = liquefactionLevel(s.r->sigmaN, s.r->tolerance);
  double pmin = s.r->sigmaN, pmax = s.r->sigmaN;
  for (double v : *s.profile)
    if (std::isfinite(v)) pmin = std::min(pmin, v), pmax = std::max(pmax, v);
  if (std::isfinite(s.surfaceBest))
    pmin = std::min(pmin, s.surfaceBest), pmax = std::max(pmax, s.surfaceBest);
  const double pad = 0.05 * (pmax - pmin) + 1e-12 * std::abs(pmax) + 1e-300;
  pmin -= pad;
  pmax += pad;
  const double profY = L.mapY;
  const auto sp = [&](double p) { return L.profX + (p - pmin) / (pmax - pmin) * L.profW; };
  o << "<g id=\"profile\">\n";
  if (s.intervals)
    for (std::size_t q = 0; q + 1 < s.intervals->size(); q += 2) {
      const double ya = m.z((*s.intervals)[q + 1]), yb = m.z((*s.intervals)[q]);
      o << "<rect x=\"" << L.profX << "\" y=\"" << ya << "\" width=\"" << L.profW << "\" height=\""
        << std::max(yb - ya, 1.0) << "\" fill=\"#fcbba1\"/>\n";
    }
  o << "<line x1=\"" << sp(s.r->sigmaN) << "\" y1=\"" << profY << "\" x2=\"" << sp(s.r->sigmaN)
    << "\" y2=\"" << profY + L.mapH << "\" stroke=\"#555\" stroke-dasharray=\"4 3\"/>\n";
  if (level < s.r->sigmaN && sp(level) > L.profX)
    o << "<line x1=\"" << sp(level) << "\" y1=\"" << profY << "\" x2=\"" << sp(level) << "\" y2=\""
      << profY + L.mapH << "\" stroke=\"#aaa\" stroke-dasharray=\"1 2\"/>\n";
  if (std::isfinite(s.surfaceBest))
    o << "<line x1=\"" << sp(s.surfaceBest) << "\" y1=\"" << profY << "\" x2=\""
      << sp(s.surfaceBest) << "\" y2=\"" << profY + L.mapH
      << "\" stroke=\"#ff7f00\" stroke-width=\"2\" stroke-dasharray=\"2 3\"/>\n";
  o << "<path fill=\"none\" stroke=\"#3b528b\" stroke-width=\"2\" d=\"";
  bool pen = false;
  for (std::size_t k = 0; k < g.nz() && k < s.profile->size(); ++k) {
    const double v = (*s.profile)[k];
    if (!std::isfinite(v)) {
      pen = false;
      continue;
    }
    o << (pen ? "L" : "M") << sp(v) << " " << m.z(g.z.centres[k]);
    pen = true;
  }
  o << "\"/>\n";
  if (std::isfinite(s.planeBest))
    o << "<circle cx=\"" << sp(s.planeBest) << "\" cy=\"" << m.z(s.planeZ)
      << "\" r=\"4\" fill=\"#e41a1c\"/>\n";
  o << "<rect x=\"" << L.profX << "\" y=\"" << profY << "\" width=\"" << L.profW << "\" height=\""
    << L.mapH << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double t : niceTicks(pmin * s.pu.scale, pmax * s.pu.scale, 4)) {
    const double x = sp(t / s.pu.scale);
    o << "<line x1=\"" << x << "\" y1=\"" << profY + L.mapH << "\" x2=\"" << x << "\" y2=\""
      << profY + L.mapH + 5 << "\" stroke=\"black\"/><text x=\"" << x << "\" y=\""
      << profY + L.mapH + 18 << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
  }
  for (double t : niceTicks(s.z0, s.z1)) {
    const double y = m.z(t);
    o << "<line x1=\"" << L.profX - 5 << "\" y1=\"" << y << "\" x2=\"" << L.profX << "\" y2=\"" << y
      << "\" stroke=\"black\"/><text x=\"" << L.profX - 8 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">" << num(t) << "</text>\n";
  }
  o << "<text x=\"" << L.profX + L.profW / 2 << "\" y=\"" << profY + L.mapH + 36
    << "\" text-anchor=\"middle\">plane average &lt;P&gt;_h (" << s.pu.name << ")</text>\n"
    << "<text transform=\"translate(" << L.profX - 58 << "," << profY + L.mapH / 2
    << ") rotate(-90)\" text-anchor=\"middle\">z (m)</text>\n"
    << "<text x=\"" << L.profX << "\" y=\"" << profY - 8
    << "\" fill=\"#555\">planar profile</text>\n"
    << "</g>\n";
}

// One legend entry per drawn element, in rows below the panels; returns the last row's y.
double drawLegend(std::ostringstream& o, const Scene& s, const Layout& L) {
  struct Item {
    std::string swatch, text;
  };
  std::vector<Item> items;
  const auto lineSwatch = [](const char* stroke, const char* extra) {
    return std::string("<line x1=\"0\" y1=\"-4\" x2=\"26\" y2=\"-4\" stroke=\"") + stroke + "\" " +
           extra + "/>";
  };
  items.push_back(
      {lineSwatch("#222", "stroke-width=\"3.2\"") + lineSwatch("white", "stroke-width=\"1.6\""),
       "P = sigma_n contour"});
  if (std::isfinite(s.planeZ))
    items.push_back(
        {lineSwatch("#e41a1c", "stroke-width=\"2\" stroke-dasharray=\"7 4\""), "best plane"});
  if (s.surfaceSearched)
    items.push_back({lineSwatch("#ff7f00", "stroke-width=\"4\""), "best surface"});
  if (s.surfaceSearched && s.profile)
    items.push_back({lineSwatch("#ff7f00", "stroke-width=\"2\" stroke-dasharray=\"2 3\""),
                     "best surface average (profile)"});
  if (s.profile) {
    items.push_back({lineSwatch("#3b528b", "stroke-width=\"2\""), "planar profile <P>_h(z)"});
    if (std::isfinite(s.planeBest))
      items.push_back(
          {"<circle cx=\"13\" cy=\"-4\" r=\"4\" fill=\"#e41a1c\"/>", "best plane on the profile"});
    items.push_back({lineSwatch("#555", "stroke-dasharray=\"4 3\""), "sigma_n (profile)"});
    if (liquefactionLevel(s.r->sigmaN, s.r->tolerance) < s.r->sigmaN)
      items.push_back(
          {lineSwatch("#aaa", "stroke-dasharray=\"1 2\""), "sigma_n (1 - tolerance) (profile)"});
    items.push_back({"<rect x=\"6\" y=\"-11\" width=\"14\" height=\"12\" fill=\"#fcbba1\"/>",
                     "profile: <P>_h >= sigma_n (1 - tolerance)"});
  }
  if (s.masked)
    items.push_back(
        {"<rect x=\"6\" y=\"-11\" width=\"14\" height=\"12\" fill=\"#d9d9d9\" "
         "stroke=\"#999\"/>",
         "masked cell (no value)"});
  items.push_back({"", s.g->x.periodic ? "periodic in x: surfaces close across the side edges"
                                       : "not periodic: side walls, surfaces run wall to wall "
                                         "(--periodic yes for a layer that wraps around)"});
  o << "<g id=\"legend\">\n";
  double x = L.mapX, y = L.legendY;
  for (const Item& it : items) {
    const double w = 34 + kEm * 12.0 * static_cast<double>(it.text.size()) + 16;
    if (x + w > L.width - 10 && x > L.mapX) {
      x = L.mapX;
      y += L.lineH + 4;
    }
    o << "<g transform=\"translate(" << x << "," << y << ")\">" << it.swatch << "<text x=\""
      << (it.swatch.empty() ? 0 : 34) << "\" y=\"0\">" << escape(it.text) << "</text></g>\n";
    x += w;
  }
  o << "</g>\n";
  return y;
}

}  // namespace

void writeFigureSvg(std::ostream& out, const FigureInput& in) {
  const Scene s = makeScene(in);
  const TitleText text = titleText(s, in);
  Layout L = makeLayout(s, text);
  const Mapper m{s, L};
  std::ostringstream body;
  body << std::fixed << std::setprecision(2);
  drawTitle(body, s, L, text);
  drawMap(body, s, m);
  drawContour(body, s, m);
  drawPlaneAndSurface(body, s, L, m);
  drawAxes(body, s, L, m);
  drawColourBar(body, s, L);
  drawProfile(body, s, L, m);
  L.height = drawLegend(body, s, L) + L.lineH + 12;

  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << L.width << "\" height=\"" << L.height
    << "\" viewBox=\"0 0 " << L.width << " " << L.height
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\""
    // For the validation figure, which nests this drawing: a uniform (lumped) map, and the
    // drawn surface's margin.
    << (s.uniform ? " data-uniform=\"yes\"" : "") << " data-surface-margin=\""
    << (std::isfinite(s.surfaceMargin) ? num(s.surfaceMargin, 6) : std::string("nan")) << "\">\n"
    << "<defs><clipPath id=\"map-clip\"><rect x=\"" << L.mapX << "\" y=\"" << L.mapY
    << "\" width=\"" << L.mapW << "\" height=\"" << L.mapH << "\"/></clipPath></defs>\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << body.str() << "</svg>\n";

  out << o.str();
}

}  // namespace liqcrit::figures
