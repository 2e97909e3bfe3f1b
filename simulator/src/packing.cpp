// Loose packing generation and the packing text format.
#include "liqcrit/sim/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/rng.hpp"

namespace liqcrit::sim {

namespace {

// Named Rng streams of a scene seed (one per independent use).
enum RngStream : std::uint64_t {
  kStreamFreeDiameters = 1,
  kStreamBottomDiameters = 2,
  kStreamTopDiameters = 3,
  kStreamPositions = 4,
  kStreamVelocities = 5,
};

// One diameter from the scene's Gaussian, clipped to [diameter_min, diameter_max] by
// grains.size_clip: drawn again (redraw) or set to the nearest bound (clamp).
double drawDiameter(const GrainsDef& grains, Rng& rng) {
  for (;;) {
    const double v = grains.diameter_mean + grains.diameter_sd * rng.normal();
    if (v >= grains.diameter_min && v <= grains.diameter_max) return v;
    if (grains.size_clip == SizeClip::kClamp)
      return v < grains.diameter_min ? grains.diameter_min : grains.diameter_max;
    if (grains.diameter_sd == 0.0) return v;  // validate() rejects a mean outside the bounds
  }
}

// One wall: glued grains with centres on the line z, diameters from the scene's distribution,
// side by side around the period (spacing scaled by lx / sum(d) <= 1, so neighbours overlap a
// little and no free grain can slip between them). Roughness comes from the size spread, or,
// with walls.grain_diameter, from glued grains all of that size (ceil(lx / D) of them, evenly
// spaced).
void addWall(const SceneDef& scene, std::uint64_t stream, double z, GrainKind kind, Packing& p) {
  std::vector<double> d;
  double sum = 0.0;
  const double fixed = scene.walls.grain_diameter;
  if (fixed > 0.0) {
    d.assign(static_cast<std::size_t>(std::ceil(p.lx / fixed)), fixed);
    sum = fixed * static_cast<double>(d.size());
  }
  Rng rng(scene.seed, stream);
  while (sum < p.lx) {
    d.push_back(drawDiameter(scene.grains, rng));
    sum += d.back();
  }
  const double scale = p.lx / sum;
  double at = 0.0;
  for (double dk : d) {
    PackedGrain g;
    g.x = (at + 0.5 * dk) * scale;
    g.z = z;
    g.radius = 0.5 * dk;
    g.kind = kind;
    p.grains.push_back(g);
    at += dk;
  }
}

}  // namespace

std::vector<double> drawDiameters(const GrainsDef& grains, std::uint64_t seed, std::uint64_t stream,
                                  std::size_t n) {
  Rng rng(seed, stream);
  std::vector<double> d(n);
  for (double& v : d) v = drawDiameter(grains, rng);
  return d;
}

Packing generateLoosePacking(const SceneDef& scene) {
  const GrainsDef& gd = scene.grains;
  Packing p;
  p.lx = gd.columns * gd.diameter_mean;
  const std::size_t nFree =
      static_cast<std::size_t>(gd.columns) * static_cast<std::size_t>(gd.rows);
  const std::vector<double> d = drawDiameters(gd, scene.seed, kStreamFreeDiameters, nFree);
  const double pitch = gd.initial_spacing * gd.diameter_max;
  const std::size_t perRow = std::max<std::size_t>(1, static_cast<std::size_t>(p.lx / pitch));
  const std::size_t rows = (nFree + perRow - 1) / perRow;
  const double dxCell = p.lx / static_cast<double>(perRow);
  // Clear of the bottom wall: one pitch, plus what glued grains larger than diameter_max add.
  const double wallExtra = std::max(0.0, 0.5 * (scene.walls.grain_diameter - gd.diameter_max));
  const double z0 = gd.initial_spacing * gd.diameter_max + wallExtra;
  Rng pos(scene.seed, kStreamPositions), vel(scene.seed, kStreamVelocities);
  for (std::size_t k = 0; k < nFree; ++k) {
    const std::size_t row = k / perRow, col = k % perRow;
    PackedGrain g;
    const double slackX = 0.5 * (dxCell - d[k]), slackZ = 0.5 * (pitch - d[k]);
    g.x = (static_cast<double>(col) + 0.5) * dxCell + slackX * (2.0 * pos.uniform() - 1.0);
    g.z = z0 + static_cast<double>(row) * pitch + slackZ * (2.0 * pos.uniform() - 1.0);
    g.vx = gd.initial_speed * vel.normal();
    g.vz = gd.initial_speed * vel.normal();
    g.radius = 0.5 * d[k];
    p.grains.push_back(g);
  }
  p.bottomZ = 0.0;
  p.topZ =
      z0 + static_cast<double>(rows - 1) * pitch + gd.initial_spacing * gd.diameter_max + wallExtra;
  addWall(scene, kStreamBottomDiameters, p.bottomZ, GrainKind::kBottom, p);
  addWall(scene, kStreamTopDiameters, p.topZ, GrainKind::kTop, p);
  return p;
}

std::string formatPacking(const Packing& p) {
  std::ostringstream os;
  char buf[512];
  os << "liqcrit-packing 1\n";
  std::snprintf(buf, sizeof buf, "lx %a bottom_z %a top_z %a top_vz %a time %a\n", p.lx, p.bottomZ,
                p.topZ, p.topVz, p.time);
  os << buf << "grains " << p.grains.size() << "\n";
  for (const PackedGrain& g : p.grains) {
    std::snprintf(buf, sizeof buf, "%d %a %a %a %a %a %a %a\n", static_cast<int>(g.kind), g.x, g.z,
                  g.vx, g.vz, g.spin, g.angle, g.radius);
    os << buf;
  }
  return os.str();
}

Packing parsePacking(const std::string& text, const std::string& source) {
  std::istringstream is(text);
  auto fail = [&](const std::string& what) -> Packing {
    throw InputError("packing " + source + ": " + what);
  };
  std::string word;
  int version = 0;
  if (!(is >> word >> version) || word != "liqcrit-packing" || version != 1)
    return fail("not a liqcrit packing file (expected 'liqcrit-packing 1')");
  auto num = [&](const char* name) {
    std::string key, val;
    if (!(is >> key >> val) || key != name) fail(std::string("expected '") + name + "'");
    char* end = nullptr;
    const double v = std::strtod(val.c_str(), &end);
    if (*end != '\0') fail(std::string("bad number for ") + name + ": " + val);
    return v;
  };
  Packing p;
  p.lx = num("lx");
  p.bottomZ = num("bottom_z");
  p.topZ = num("top_z");
  p.topVz = num("top_vz");
  p.time = num("time");
  std::size_t n = 0;
  if (!(is >> word >> n) || word != "grains") return fail("expected 'grains N'");
  p.grains.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    int kind = -1;
    std::string v[7];
    if (!(is >> kind >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6]) || kind < 0 ||
        kind > 2)
      return fail("grain line " + std::to_string(k + 1) + " is malformed");
    double val[7];
    for (int c = 0; c < 7; ++c) {
      char* end = nullptr;
      val[c] = std::strtod(v[c].c_str(), &end);
      if (*end != '\0') return fail("grain line " + std::to_string(k + 1) + ": bad number " + v[c]);
    }
    PackedGrain& g = p.grains[k];
    g.kind = static_cast<GrainKind>(kind);
    g.x = val[0];
    g.z = val[1];
    g.vx = val[2];
    g.vz = val[3];
    g.spin = val[4];
    g.angle = val[5];
    g.radius = val[6];
    if (!(g.radius > 0.0)) return fail("grain line " + std::to_string(k + 1) + ": radius <= 0");
  }
  if (!(p.lx > 0.0)) return fail("lx must be > 0");
  return p;
}

}  // namespace liqcrit::sim
