#include "figure_svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include "liqcrit/error.hpp"

namespace liqcrit::app {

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

// "Nice" tick positions covering [lo, hi] (about n ticks).
std::vector<double> niceTicks(double lo, double hi, int n = 5) {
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

std::string num(double v, int precision = 4) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

// Pressure with a unit chosen by magnitude.
struct PressureUnit {
  double scale;
  const char* name;
};
PressureUnit pressureUnit(double magnitude) {
  if (magnitude >= 1e6) return {1e-6, "MPa"};
  if (magnitude >= 1e3) return {1e-3, "kPa"};
  return {1.0, "Pa"};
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

}  // namespace

void writeFigureSvg(const std::string& path, const FigureInput& in) {
  if (path.size() < 4 || path.substr(path.size() - 4) != ".svg")
    throw InputError("--figure " + path + ": only .svg figures are written (name it FILE.svg)");
  const Grid& g = *in.grid;
  const FrameReport& r = *in.report;
  const std::size_t nz = g.nz(), nx = g.nx();
  // A 3D frame is drawn as its x-z section through the maximum's y.
  const std::size_t jSection = g.rank() == 3 ? r.basic.maxJ : 0;
  const auto cell = [&](std::size_t k, std::size_t i) { return in.view(k, jSection, i); };

  // Physical extents (cell edges) of the map.
  const double x0 = g.x.centres.front() - 0.5 * g.x.cellWidth(0);
  const double x1 = g.x.centres.back() + 0.5 * g.x.cellWidth(nx - 1);
  const double z0 = g.z.centres.front() - 0.5 * g.z.cellWidth(0);
  const double z1 = g.z.centres.back() + 0.5 * g.z.cellWidth(nz - 1);

  // Layout: map panel sized to the physical aspect within limits, then the profile panel.
  // Long thin layers get a wider panel so that they stay readable at their true aspect.
  const double aspect = (x1 - x0) / (z1 - z0);
  const double maxW = aspect > 2.0 ? 720 : 520, maxH = 560, minSide = 140;
  double mapW = maxW, mapH = maxW / aspect;
  if (mapH > maxH) {
    mapH = maxH;
    mapW = maxH * aspect;
  }
  mapW = std::max(mapW, minSide);
  mapH = std::max(mapH, minSide);
  const double left = 80, top = 88, gap = 110, profW = 260, barW = 16;
  const double mapX = left, mapY = top;
  const double barX = mapX + mapW + 18;
  const double profX = barX + barW + gap, profY = top;
  const double width = profX + profW + 60, height = top + mapH + 80;

  // Value range for colours: include sigma_n so the contour level sits on the bar.
  double vmin = r.basic.max, vmax = r.basic.max;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = cell(k, i);
      if (std::isfinite(v)) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    }
  vmin = std::min(vmin, r.sigmaN);
  vmax = std::max(vmax, r.sigmaN);
  if (!(vmax > vmin)) vmax = vmin + 1.0;
  const PressureUnit pu = pressureUnit(std::max(std::abs(vmin), std::abs(vmax)));

  const auto sx = [&](double x) { return mapX + (x - x0) / (x1 - x0) * mapW; };
  const auto sz = [&](double z) { return mapY + mapH - (z - z0) / (z1 - z0) * mapH; };

  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

  // Title.
  std::ostringstream title;
  title << in.source << " (" << in.variable << "), frame " << r.index;
  if (r.time) title << ", t = " << num(*r.time) << " s";
  if (g.rank() == 3) title << ", section y = " << num(g.y.centres[jSection]) << " m";
  std::ostringstream sub;
  sub << "sigma_n = " << num(r.sigmaN * pu.scale) << " " << pu.name
      << "   best plane <P>_h = " << num(r.planar.bestAverage * pu.scale) << " " << pu.name
      << " at z = " << num(r.planar.bestZ)
      << " m: " << (r.planar.liquefied ? "LIQUEFIED" : "not liquefied") << " (margin "
      << num(100 * r.planar.margin, 3) << "%)";
  std::ostringstream sub2;
  const SurfaceResult* best = r.bestSurface();
  if (best && best->admissible)
    sub2 << "best surface (K = " << best->slope << ", " << num(best->slopeAngleDeg, 3)
         << " deg) <P> = " << num(best->average * pu.scale) << " " << pu.name << ": "
         << (surfaceLiquefied(*best, r.sigmaN) ? "LIQUEFIED" : "not liquefied") << " (margin "
         << num(100 * surfaceMargin(*best, r.sigmaN), 3) << "%)";
  else if (r.decision)
    sub2 << "surface criterion by " << r.decision->certificate << ": "
         << (r.decision->liquefied ? "LIQUEFIED" : "not liquefied");
  o << "<text x=\"" << left << "\" y=\"22\" font-size=\"15\" font-weight=\"bold\">"
    << escape(title.str()) << "</text>\n"
    << "<text x=\"" << left << "\" y=\"40\">" << escape(sub.str()) << "</text>\n"
    << "<text x=\"" << left << "\" y=\"56\">" << escape(sub2.str()) << "</text>\n";

  // Map cells, block-averaged to at most 256 x 256 rectangles (masked cells stay out of means).
  const std::size_t bz = (nz + 255) / 256, bx = (nx + 255) / 256;
  o << "<g shape-rendering=\"crispEdges\">\n";
  for (std::size_t k = 0; k < nz; k += bz) {
    for (std::size_t i = 0; i < nx; i += bx) {
      double s = 0;
      int c = 0;
      for (std::size_t kk = k; kk < std::min(nz, k + bz); ++kk)
        for (std::size_t ii = i; ii < std::min(nx, i + bx); ++ii) {
          const double v = cell(kk, ii);
          if (std::isfinite(v)) s += v, ++c;
        }
      const double v = c ? s / c : kMissing;
      const std::size_t ke = std::min(nz, k + bz) - 1, ie = std::min(nx, i + bx) - 1;
      const double xa = sx(g.x.centres[i] - 0.5 * g.x.cellWidth(i));
      const double xb = sx(g.x.centres[ie] + 0.5 * g.x.cellWidth(ie));
      const double za = sz(g.z.centres[ke] + 0.5 * g.z.cellWidth(ke));
      const double zb = sz(g.z.centres[k] - 0.5 * g.z.cellWidth(k));
      o << "<rect x=\"" << xa << "\" y=\"" << za << "\" width=\"" << (xb - xa + 0.3)
        << "\" height=\"" << (zb - za + 0.3) << "\" fill=\"" << colour((v - vmin) / (vmax - vmin))
        << "\"/>\n";
    }
  }
  o << "</g>\n";

  // sigma_n contour by marching squares on the cell-centre lattice.
  o << "<path fill=\"none\" stroke=\"white\" stroke-width=\"1.6\" d=\"";
  const double s = r.sigmaN;
  for (std::size_t k = 0; k + 1 < nz; ++k) {
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const double a = cell(k, i), b = cell(k, i + 1), c = cell(k + 1, i + 1), d = cell(k + 1, i);
      if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d))
        continue;
      // Corners counter-clockwise: (k,i) (k,i+1) (k+1,i+1) (k+1,i); edges between them.
      const double xs[4] = {g.x.centres[i], g.x.centres[i + 1], g.x.centres[i + 1], g.x.centres[i]};
      const double zs[4] = {g.z.centres[k], g.z.centres[k], g.z.centres[k + 1], g.z.centres[k + 1]};
      const double vs[4] = {a, b, c, d};
      std::vector<std::pair<double, double>> pts;
      for (int e = 0; e < 4; ++e) {
        const int f = (e + 1) % 4;
        if ((vs[e] >= s) != (vs[f] >= s)) {
          const double t = (s - vs[e]) / (vs[f] - vs[e]);
          pts.emplace_back(xs[e] + t * (xs[f] - xs[e]), zs[e] + t * (zs[f] - zs[e]));
        }
      }
      for (std::size_t p = 0; p + 1 < pts.size(); p += 2)
        o << "M" << sx(pts[p].first) << " " << sz(pts[p].second) << "L" << sx(pts[p + 1].first)
          << " " << sz(pts[p + 1].second);
    }
  }
  o << "\"/>\n";

  // Best plane.
  if (std::isfinite(r.planar.bestZ)) {
    const double y = sz(r.planar.bestZ);
    o << "<line x1=\"" << mapX << "\" y1=\"" << y << "\" x2=\"" << mapX + mapW << "\" y2=\"" << y
      << "\" stroke=\"#e41a1c\" stroke-width=\"2\" stroke-dasharray=\"7 4\"/>\n";
  }
  // Best surface: a polyline through the chosen cell centres (the section row j in 3D); across a
  // periodic boundary it meets the map edge halfway between the first and last column's heights.
  if (best && best->admissible && best->z.size() == g.rowCells()) {
    const std::size_t off = jSection * nx;
    const double zFirst = best->z[off], zLast = best->z[off + nx - 1];
    const double zEdge0 = best->periodic ? 0.5 * (zFirst + zLast) : zFirst;
    const double zEdge1 = best->periodic ? 0.5 * (zFirst + zLast) : zLast;
    o << "<path fill=\"none\" stroke=\"#ff7f00\" stroke-width=\"2.4\" stroke-linejoin=\"round\" "
         "d=\"M"
      << sx(x0) << " " << sz(zEdge0);
    for (std::size_t i = 0; i < nx; ++i)
      o << "L" << sx(g.x.centres[i]) << " " << sz(best->z[off + i]);
    o << "L" << sx(x1) << " " << sz(zEdge1) << "\"/>\n";
  }
  o << "<rect x=\"" << mapX << "\" y=\"" << mapY << "\" width=\"" << mapW << "\" height=\"" << mapH
    << "\" fill=\"none\" stroke=\"black\"/>\n";

  // Map axes (metres).
  for (double t : niceTicks(x0, x1)) {
    const double x = sx(t);
    o << "<line x1=\"" << x << "\" y1=\"" << mapY + mapH << "\" x2=\"" << x << "\" y2=\""
      << mapY + mapH + 5 << "\" stroke=\"black\"/><text x=\"" << x << "\" y=\"" << mapY + mapH + 18
      << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
  }
  for (double t : niceTicks(z0, z1)) {
    const double y = sz(t);
    o << "<line x1=\"" << mapX - 5 << "\" y1=\"" << y << "\" x2=\"" << mapX << "\" y2=\"" << y
      << "\" stroke=\"black\"/><text x=\"" << mapX - 8 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">" << num(t) << "</text>\n";
  }
  o << "<text x=\"" << mapX + mapW / 2 << "\" y=\"" << mapY + mapH + 38
    << "\" text-anchor=\"middle\">x (m)</text>\n"
    << "<text transform=\"translate(" << left - 55 << "," << mapY + mapH / 2
    << ") rotate(-90)\" text-anchor=\"middle\">z (m)</text>\n";

  // Colour bar with the sigma_n mark.
  const int steps = 64;
  for (int q = 0; q < steps; ++q) {
    const double y = mapY + mapH - (q + 1) * mapH / steps;
    o << "<rect x=\"" << barX << "\" y=\"" << y << "\" width=\"" << barW << "\" height=\""
      << mapH / steps + 0.5 << "\" fill=\"" << colour((q + 0.5) / steps) << "\"/>\n";
  }
  o << "<rect x=\"" << barX << "\" y=\"" << mapY << "\" width=\"" << barW << "\" height=\"" << mapH
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  const auto sb = [&](double v) { return mapY + mapH - (v - vmin) / (vmax - vmin) * mapH; };
  for (double t : niceTicks(vmin * pu.scale, vmax * pu.scale)) {
    const double y = sb(t / pu.scale);
    o << "<line x1=\"" << barX + barW << "\" y1=\"" << y << "\" x2=\"" << barX + barW + 4
      << "\" y2=\"" << y << "\" stroke=\"black\"/><text x=\"" << barX + barW + 7 << "\" y=\""
      << y + 4 << "\">" << num(t) << "</text>\n";
  }
  o << "<line x1=\"" << barX - 4 << "\" y1=\"" << sb(s) << "\" x2=\"" << barX + barW + 4
    << "\" y2=\"" << sb(s) << "\" stroke=\"white\" stroke-width=\"2\"/>\n"
    << "<text transform=\"translate(" << barX + barW + 62 << "," << mapY + mapH / 2
    << ") rotate(-90)\" text-anchor=\"middle\">P (" << pu.name << "), white: sigma_n</text>\n";

  // Profile panel: <P>_h(z) against z on the map's z scale.
  double pmin = r.sigmaN, pmax = r.sigmaN;
  for (double v : r.planar.profile)
    if (std::isfinite(v)) pmin = std::min(pmin, v), pmax = std::max(pmax, v);
  if (best && best->admissible && std::isfinite(best->average))
    pmin = std::min(pmin, best->average), pmax = std::max(pmax, best->average);
  const double pad = 0.05 * (pmax - pmin + 1e-300);
  pmin -= pad;
  pmax += pad;
  const auto sp = [&](double p) { return profX + (p - pmin) / (pmax - pmin) * profW; };
  for (const auto& iv : r.planar.intervals) {
    const double ya = sz(iv.end), yb = sz(iv.begin);
    o << "<rect x=\"" << profX << "\" y=\"" << ya << "\" width=\"" << profW << "\" height=\""
      << std::max(yb - ya, 1.0) << "\" fill=\"#fcbba1\"/>\n";
  }
  o << "<line x1=\"" << sp(s) << "\" y1=\"" << profY << "\" x2=\"" << sp(s) << "\" y2=\""
    << profY + mapH << "\" stroke=\"#555\" stroke-dasharray=\"4 3\"/>\n";
  if (best && best->admissible && best->average > pmin && best->average < pmax)
    o << "<line x1=\"" << sp(best->average) << "\" y1=\"" << profY << "\" x2=\""
      << sp(best->average) << "\" y2=\"" << profY + mapH
      << "\" stroke=\"#ff7f00\" stroke-width=\"2\" stroke-dasharray=\"2 3\"/>\n";
  o << "<path fill=\"none\" stroke=\"#3b528b\" stroke-width=\"2\" d=\"";
  bool pen = false;
  for (std::size_t k = 0; k < nz; ++k) {
    const double v = r.planar.profile[k];
    if (!std::isfinite(v)) {
      pen = false;
      continue;
    }
    o << (pen ? "L" : "M") << sp(v) << " " << sz(g.z.centres[k]);
    pen = true;
  }
  o << "\"/>\n";
  if (std::isfinite(r.planar.bestAverage))
    o << "<circle cx=\"" << sp(r.planar.bestAverage) << "\" cy=\"" << sz(r.planar.bestZ)
      << "\" r=\"4\" fill=\"#e41a1c\"/>\n";
  o << "<rect x=\"" << profX << "\" y=\"" << profY << "\" width=\"" << profW << "\" height=\""
    << mapH << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double t : niceTicks(pmin * pu.scale, pmax * pu.scale, 4)) {
    const double x = sp(t / pu.scale);
    o << "<line x1=\"" << x << "\" y1=\"" << profY + mapH << "\" x2=\"" << x << "\" y2=\""
      << profY + mapH + 5 << "\" stroke=\"black\"/><text x=\"" << x << "\" y=\""
      << profY + mapH + 18 << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
  }
  for (double t : niceTicks(z0, z1)) {
    const double y = sz(t);
    o << "<line x1=\"" << profX - 5 << "\" y1=\"" << y << "\" x2=\"" << profX << "\" y2=\"" << y
      << "\" stroke=\"black\"/>\n";
  }
  o << "<text x=\"" << profX + profW / 2 << "\" y=\"" << profY + mapH + 38
    << "\" text-anchor=\"middle\">plane average &lt;P&gt;_h (" << pu.name << ")</text>\n"
    << "<text x=\"" << profX << "\" y=\"" << profY - 8
    << "\" fill=\"#555\">dashed: sigma_n; shaded: &lt;P&gt;_h &gt;= sigma_n</text>\n"
    << "<text x=\"" << mapX << "\" y=\"" << height - 12
    << "\" fill=\"#e41a1c\">red dashed: best plane</text>\n"
    << "<text x=\"" << mapX + 150 << "\" y=\"" << height - 12
    << "\" fill=\"#ff7f00\">orange: best surface (on the profile: its average)</text>\n";
  o << "</svg>\n";

  std::ofstream f(path);
  if (!f) throw InputError("--figure " + path + ": cannot open for writing");
  f << o.str();
  if (!f) throw InputError("--figure " + path + ": write failed");
}

}  // namespace liqcrit::app
