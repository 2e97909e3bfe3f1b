// Scene keys: parsing (Boost.Program_options config syntax), formatting and validation.
// Validation is the description layer's: it reads only the description types and the checks the
// physics modules hand it (contact_scales.hpp, fluid/scene_fluid.hpp), never the engine.
#include "liqcrit/sim/scene_def.hpp"

#include <unistd.h>
#include <boost/program_options.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/sim/contact_scales.hpp"
#include "liqcrit/sim/fluid/scene_fluid.hpp"

namespace liqcrit::sim {

namespace {

namespace po = boost::program_options;

std::string formatReal(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

bool parseReal(const std::string& text, double& out) {
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  if (b < e && *b == '+') ++b;
  auto res = std::from_chars(b, e, out);
  return res.ec == std::errc() && res.ptr == e && std::isfinite(out);
}

template <class T>
bool parseInteger(const std::string& text, T& out) {
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  auto res = std::from_chars(b, e, out);
  return res.ec == std::errc() && res.ptr == e;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

struct Key {
  std::string name;
  std::function<std::string(SceneDef&, const std::string&)> set;  // "" or a reason
  std::function<std::string(const SceneDef&)> get;
};

template <class Ref>
Key real(const char* name, Ref ref) {
  return {name,
          [ref](SceneDef& s, const std::string& v) -> std::string {
            double d;
            if (!parseReal(v, d)) return "not a number";
            ref(s) = d;
            return "";
          },
          [ref](const SceneDef& s) { return formatReal(ref(const_cast<SceneDef&>(s))); }};
}

// A real with a unit kind: plain numbers are in SI (s, Pa); text with a unit ("20 ms",
// "2.4 MPa") is converted, as the command line's --sigma-n and times are (io::parseDuration,
// io::parsePressure).
template <class Ref>
Key withUnit(const char* name, Ref ref, double (*parse)(const std::string&, const std::string&),
             const char* what) {
  return {name,
          [ref, parse, what, name](SceneDef& s, const std::string& v) -> std::string {
            double d;
            if (parseReal(v, d)) {
              ref(s) = d;
              return "";
            }
            try {
              d = parse(trim(v), name);
            } catch (const InputError&) {
              return std::string("not ") + what;
            }
            if (!std::isfinite(d)) return std::string("not ") + what;
            ref(s) = d;
            return "";
          },
          [ref](const SceneDef& s) { return formatReal(ref(const_cast<SceneDef&>(s))); }};
}
template <class Ref>
Key duration(const char* name, Ref ref) {
  return withUnit(name, ref, &io::parseDuration,
                  "a time (seconds, or a number with a unit: '0.02 s', '20 ms')");
}
template <class Ref>
Key pressure(const char* name, Ref ref) {
  return withUnit(name, ref, &io::parsePressure,
                  "a pressure (Pa, or a number with a unit: '2.4 MPa', '2400 kPa')");
}

template <class Ref>
Key integer(const char* name, Ref ref) {
  return {name,
          [ref](SceneDef& s, const std::string& v) -> std::string {
            auto& dst = ref(s);
            std::remove_reference_t<decltype(dst)> value{};
            if (!parseInteger(v, value)) return "not an integer";
            dst = value;
            return "";
          },
          [ref](const SceneDef& s) { return std::to_string(ref(const_cast<SceneDef&>(s))); }};
}

template <class Ref>
Key text(const char* name, Ref ref) {
  return {name,
          [ref](SceneDef& s, const std::string& v) -> std::string {
            ref(s) = trim(v);
            return "";
          },
          [ref](const SceneDef& s) { return ref(const_cast<SceneDef&>(s)); }};
}

template <class E, class Ref>
Key choice(const char* name, Ref ref, std::vector<std::pair<const char*, E>> names) {
  return {name,
          [ref, names](SceneDef& s, const std::string& v) -> std::string {
            const std::string t = trim(v);
            std::string all;
            for (const auto& [n, e] : names) {
              if (t == n) {
                ref(s) = e;
                return "";
              }
              if (!all.empty()) all.push_back('|');
              all.append(n);
            }
            return "expected " + all;
          },
          [ref, names](const SceneDef& s) -> std::string {
            for (const auto& [n, e] : names)
              if (ref(const_cast<SceneDef&>(s)) == e) return n;
            return "?";
          }};
}

// contact.law: one of the registered laws' names (contact_laws.hpp).
Key contactLawKey() {
  return {"contact.law",
          [](SceneDef& s, const std::string& v) -> std::string {
            const std::string name = trim(v);
            for (const std::string& n : contactLawNames())
              if (name == n) {
                s.contact.law = name;
                return "";
              }
            return "expected " + contactLawChoices();
          },
          [](const SceneDef& s) { return s.contact.law; }};
}

// criterion.coarse_grain: none, model or a length (io::parseCoarseGrain).
Key coarseGrainKey() {
  return {"criterion.coarse_grain",
          [](SceneDef& s, const std::string& v) -> std::string {
            try {
              s.criterion.coarse_grain = io::parseCoarseGrain(v, "criterion.coarse_grain");
            } catch (const InputError&) {
              return "expected none, model or a positive length (m, or with a unit: '4 mm')";
            }
            return "";
          },
          [](const SceneDef& s) {
            const CoarseGrain& cg = s.criterion.coarse_grain;
            return cg.kind == CoarseGrain::Kind::kLength ? formatReal(cg.length) : cg.value();
          }};
}

// walls.friction: a coefficient, or contact (contact.friction, the default).
Key wallFrictionKey() {
  return {"walls.friction",
          [](SceneDef& s, const std::string& v) -> std::string {
            if (trim(v) == "contact") {
              s.walls.friction.reset();
              return "";
            }
            double d;
            if (!parseReal(v, d)) return "expected a friction coefficient or contact";
            s.walls.friction = d;
            return "";
          },
          [](const SceneDef& s) -> std::string {
            return s.walls.friction ? formatReal(*s.walls.friction) : "contact";
          }};
}

const std::vector<Key>& keys() {
  static const std::vector<Key> table = {
      integer("seed", [](SceneDef& s) -> std::uint64_t& { return s.seed; }),
      integer("grains.columns", [](SceneDef& s) -> int& { return s.grains.columns; }),
      integer("grains.rows", [](SceneDef& s) -> int& { return s.grains.rows; }),
      real("grains.diameter_mean", [](SceneDef& s) -> double& { return s.grains.diameter_mean; }),
      real("grains.diameter_sd", [](SceneDef& s) -> double& { return s.grains.diameter_sd; }),
      real("grains.diameter_min", [](SceneDef& s) -> double& { return s.grains.diameter_min; }),
      real("grains.diameter_max", [](SceneDef& s) -> double& { return s.grains.diameter_max; }),
      choice<SizeClip>("grains.size_clip",
                       [](SceneDef& s) -> SizeClip& { return s.grains.size_clip; },
                       {{"redraw", SizeClip::kRedraw}, {"clamp", SizeClip::kClamp}}),
      real("grains.density", [](SceneDef& s) -> double& { return s.grains.density; }),
      real("grains.gravity", [](SceneDef& s) -> double& { return s.grains.gravity; }),
      real("grains.initial_spacing",
           [](SceneDef& s) -> double& { return s.grains.initial_spacing; }),
      real("grains.initial_speed", [](SceneDef& s) -> double& { return s.grains.initial_speed; }),
      text("grains.packing", [](SceneDef& s) -> std::string& { return s.grains.packing; }),
      contactLawKey(),
      real("contact.stiffness_number",
           [](SceneDef& s) -> double& { return s.contact.stiffness_number; }),
      real("contact.stiffness_ratio",
           [](SceneDef& s) -> double& { return s.contact.stiffness_ratio; }),
      real("contact.friction", [](SceneDef& s) -> double& { return s.contact.friction; }),
      real("contact.rolling_friction",
           [](SceneDef& s) -> double& { return s.contact.rolling_friction; }),
      real("contact.restitution", [](SceneDef& s) -> double& { return s.contact.restitution; }),
      real("contact.tangential_damping_ratio",
           [](SceneDef& s) -> double& { return s.contact.tangential_damping_ratio; }),
      real("contact.steps_per_contact",
           [](SceneDef& s) -> double& { return s.contact.steps_per_contact; }),
      duration("contact.time_step", [](SceneDef& s) -> double& { return s.contact.time_step; }),
      real("contact.skin", [](SceneDef& s) -> double& { return s.contact.skin; }),
      real("walls.top_mass_scale", [](SceneDef& s) -> double& { return s.walls.top_mass_scale; }),
      real("walls.grain_diameter", [](SceneDef& s) -> double& { return s.walls.grain_diameter; }),
      wallFrictionKey(),
      pressure("shear.normal_stress", [](SceneDef& s) -> double& { return s.shear.normal_stress; }),
      real("shear.velocity", [](SceneDef& s) -> double& { return s.shear.velocity; }),
      duration("shear.duration", [](SceneDef& s) -> double& { return s.shear.duration; }),
      duration("shear.compaction_window",
               [](SceneDef& s) -> double& { return s.shear.compaction_window; }),
      real("shear.compaction_tolerance",
           [](SceneDef& s) -> double& { return s.shear.compaction_tolerance; }),
      duration("shear.compaction_max_time",
               [](SceneDef& s) -> double& { return s.shear.compaction_max_time; }),
      real("shear.compaction_speed",
           [](SceneDef& s) -> double& { return s.shear.compaction_speed; }),
      choice<FluidModel>("fluid.model", [](SceneDef& s) -> FluidModel& { return s.fluid.model; },
                         {{"none", FluidModel::kNone},
                          {"lumped", FluidModel::kLumped},
                          {"grid", FluidModel::kGrid},
                          {"auto", FluidModel::kAuto}}),
      choice<FluidBoundary>(
          "fluid.boundary", [](SceneDef& s) -> FluidBoundary& { return s.fluid.boundary; },
          {{"drained", FluidBoundary::kDrained}, {"undrained", FluidBoundary::kUndrained}}),
      Key{"fluid.permeability",
          [](SceneDef& s, const std::string& v) -> std::string {
            if (trim(v) == "carman-kozeny") {
              s.fluid.permeability_carman_kozeny = true;
              return "";
            }
            double d;
            if (!parseReal(v, d)) return "expected a permeability in m^2 or carman-kozeny";
            s.fluid.permeability_carman_kozeny = false;
            s.fluid.permeability = d;
            return "";
          },
          [](const SceneDef& s) -> std::string {
            return s.fluid.permeability_carman_kozeny ? "carman-kozeny"
                                                      : formatReal(s.fluid.permeability);
          }},
      real("fluid.viscosity", [](SceneDef& s) -> double& { return s.fluid.viscosity; }),
      real("fluid.compressibility", [](SceneDef& s) -> double& { return s.fluid.compressibility; }),
      real("fluid.grid_spacing", [](SceneDef& s) -> double& { return s.fluid.grid_spacing; }),
      choice<FluidStorage>("fluid.storage_porosity",
                           [](SceneDef& s) -> FluidStorage& { return s.fluid.storage_porosity; },
                           {{"2d", FluidStorage::k2D}, {"3d", FluidStorage::k3D}}),
      real("fluid.kozeny_constant", [](SceneDef& s) -> double& { return s.fluid.kozeny_constant; }),
      real("fluid.lumped_ratio_max",
           [](SceneDef& s) -> double& { return s.fluid.lumped_ratio_max; }),
      choice<FluidSolver>("fluid.solver",
                          [](SceneDef& s) -> FluidSolver& { return s.fluid.solver; },
                          {{"auto", FluidSolver::kAuto},
                           {"direct", FluidSolver::kDirect},
                           {"direct-reuse", FluidSolver::kDirectReuse},
                           {"cg", FluidSolver::kCg},
                           {"fft-pcg", FluidSolver::kFftPcg}}),
      integer("fluid.substeps", [](SceneDef& s) -> int& { return s.fluid.substeps; }),
      real("fluid.coefficient_tolerance",
           [](SceneDef& s) -> double& { return s.fluid.coefficient_tolerance; }),
      pressure("fluid.ambient_pressure",
               [](SceneDef& s) -> double& { return s.fluid.ambient_pressure; }),
      choice<bool>("fluid.cavitation", [](SceneDef& s) -> bool& { return s.fluid.cavitation; },
                   {{"off", false}, {"on", true}}),
      pressure("fluid.cavitation_pressure",
               [](SceneDef& s) -> double& { return s.fluid.cavitation_pressure; }),
      integer("criterion.interval", [](SceneDef& s) -> int& { return s.criterion.interval; }),
      integer("criterion.slope", [](SceneDef& s) -> int& { return s.criterion.slope; }),
      choice<bool>("criterion.contact_surface",
                   [](SceneDef& s) -> bool& { return s.criterion.contact_surface; },
                   {{"true", true}, {"false", false}}),
      integer("criterion.contact_interval",
              [](SceneDef& s) -> int& { return s.criterion.contact_interval; }),
      coarseGrainKey(),
      duration("output.series_interval",
               [](SceneDef& s) -> double& { return s.output.series_interval; }),
      duration("output.frame_interval",
               [](SceneDef& s) -> double& { return s.output.frame_interval; }),
      choice<bool>("output.grain_snapshots",
                   [](SceneDef& s) -> bool& { return s.output.grain_snapshots; },
                   {{"true", true}, {"false", false}}),
      text("output.packing", [](SceneDef& s) -> std::string& { return s.output.packing; }),
      real("limits.max_steps", [](SceneDef& s) -> double& { return s.limits.max_steps; }),
      real("limits.max_memory", [](SceneDef& s) -> double& { return s.limits.max_memory; }),
  };
  return table;
}

const Key* findKey(const std::string& name) {
  for (const Key& k : keys())
    if (k.name == name) return &k;
  return nullptr;
}

// Edit distance (insertions, deletions, substitutions) between two names.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// "; did you mean A or B?" for the known keys nearest to `key` (within a quarter of its length, at
// least 2 edits; at most 3), or "".
std::string nearestKeys(const std::string& key) {
  if (key.size() > 200) return "";
  const std::size_t limit = std::max<std::size_t>(2, key.size() / 4);
  std::vector<std::pair<std::size_t, std::string>> near;
  for (const Key& k : keys())
    if (const std::size_t d = editDistance(key, k.name); d <= limit) near.emplace_back(d, k.name);
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::string out;
  for (std::size_t n = 0; n < near.size() && n < 3; ++n)
    out += (n ? " or " : "; did you mean ") + near[n].second;
  return out.empty() ? out : out + "?";
}

void apply(SceneDef& s, const std::string& key, const std::string& value, const std::string& where,
           std::vector<std::string>& problems) {
  const Key* k = findKey(key);
  if (!k) {
    problems.push_back(where + "unknown key '" + shortened(key) + "'" + nearestKeys(key));
    return;
  }
  const std::string why = k->set(s, value);
  if (!why.empty()) problems.push_back(where + key + " = '" + shortened(trim(value)) + "': " + why);
}

}  // namespace

std::vector<std::string> sceneKeys() {
  std::vector<std::string> out;
  for (const Key& k : keys()) out.push_back(k.name);
  return out;
}

namespace {
// The number (from 1) of the first line of `text` that reads `line` once trimmed ("?" if none).
std::string lineNumberOf(const std::string& text, const std::string& line) {
  std::istringstream in(text);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (trim(l) == trim(line)) return std::to_string(n);
  return "?";
}
}  // namespace

std::string iniSyntaxProblem(const std::string& text, const std::string& invalidLine) {
  return "syntax: line " + lineNumberOf(text, invalidLine) + " is not 'key = value' or '[section]'";
}

std::string iniFormatProblem() {
  return "syntax: not a file of 'key = value' lines under '[section]' headers";
}

SceneDef parseScene(const std::string& textIn, const std::vector<std::string>& overrides,
                    std::vector<std::string>& problems) {
  SceneDef s;
  po::options_description desc;
  for (const Key& k : keys()) desc.add_options()(k.name.c_str(), po::value<std::string>());
  std::istringstream is(textIn);
  std::map<std::string, int> seen;
  try {
    const po::parsed_options parsed = po::parse_config_file(is, desc, true);
    for (const po::option& o : parsed.options) {
      const std::string value = o.value.empty() ? std::string() : o.value.front();
      if (++seen[o.string_key] == 2) problems.push_back("key '" + o.string_key + "' given twice");
      apply(s, o.string_key, value, "", problems);
    }
  } catch (const po::invalid_config_file_syntax& e) {
    // A study's scene path may point at another file: never its text (iniSyntaxProblem).
    problems.push_back(iniSyntaxProblem(textIn, e.tokens()));
  } catch (const po::error&) {
    problems.push_back(iniFormatProblem());
  }
  for (const std::string& ov : overrides) {
    const auto eq = ov.find('=');
    if (eq == std::string::npos) {
      problems.push_back("--set '" + shortened(ov) + "': expected section.key=value");
      continue;
    }
    apply(s, trim(ov.substr(0, eq)), ov.substr(eq + 1), "--set ", problems);
  }
  return s;
}

std::string formatScene(const SceneDef& scene) {
  std::ostringstream os;
  std::string section;
  for (const Key& k : keys()) {
    const auto dot = k.name.find('.');
    const std::string sec = dot == std::string::npos ? "" : k.name.substr(0, dot);
    const std::string name = dot == std::string::npos ? k.name : k.name.substr(dot + 1);
    if (sec != section) {
      os << "\n[" << sec << "]\n";
      section = sec;
    }
    os << name << " = " << k.get(scene) << "\n";
  }
  return os.str();
}

namespace {

// The problems found so far, and the one way to add one: "key = value: why".
struct SceneProblems {
  std::vector<std::string> bad;
  void need(bool ok, const std::string& key, const std::string& value, const char* why) {
    if (!ok) bad.push_back(key + " = " + value + ": " + why);
  }
};

// Messages show values to 6 significant digits (formatScene keeps every digit).
std::string sig6(double v) {
  return shownValue(v);
}

void checkGrains(const GrainsDef& g, SceneProblems& p) {
  p.need(g.columns >= 3, "grains.columns", std::to_string(g.columns), "must be >= 3");
  p.need(g.rows >= 1, "grains.rows", std::to_string(g.rows), "must be >= 1");
  p.need(g.diameter_min > 0.0, "grains.diameter_min", sig6(g.diameter_min), "must be > 0");
  p.need(g.diameter_max >= g.diameter_min, "grains.diameter_max", sig6(g.diameter_max),
         "must be >= grains.diameter_min");
  p.need(g.diameter_mean >= g.diameter_min && g.diameter_mean <= g.diameter_max,
         "grains.diameter_mean", sig6(g.diameter_mean),
         "must lie in [grains.diameter_min, grains.diameter_max]");
  p.need(g.diameter_sd >= 0.0, "grains.diameter_sd", sig6(g.diameter_sd), "must be >= 0");
  p.need(g.density > 0.0, "grains.density", sig6(g.density), "must be > 0");
  p.need(g.gravity >= 0.0, "grains.gravity", sig6(g.gravity), "must be >= 0 (it acts towards -z)");
  p.need(g.initial_spacing >= 1.0, "grains.initial_spacing", sig6(g.initial_spacing),
         "must be >= 1");
  p.need(g.initial_speed >= 0.0, "grains.initial_speed", sig6(g.initial_speed), "must be >= 0");
}

void checkContact(const ContactDef& c, SceneProblems& p) {
  p.need(c.stiffness_number > 0.0, "contact.stiffness_number", sig6(c.stiffness_number),
         "must be > 0");
  p.need(c.stiffness_ratio > 0.0, "contact.stiffness_ratio", sig6(c.stiffness_ratio),
         "must be > 0");
  p.need(c.friction >= 0.0, "contact.friction", sig6(c.friction), "must be >= 0");
  p.need(c.rolling_friction >= 0.0 && c.rolling_friction <= 0.4, "contact.rolling_friction",
         sig6(c.rolling_friction),
         "must be in [0, 0.4] (the rolling spring's stiffness grows as mu_r^2)");
  checkContactLaw(c, p.bad);  // the law's own values (contact.restitution, ...)
  p.need(c.tangential_damping_ratio >= 0.0, "contact.tangential_damping_ratio",
         sig6(c.tangential_damping_ratio), "must be >= 0");
  p.need(c.steps_per_contact > 0.0, "contact.steps_per_contact", sig6(c.steps_per_contact),
         "must be > 0");
  p.need(c.time_step >= 0.0, "contact.time_step", sig6(c.time_step), "must be >= 0 (0: automatic)");
  p.need(c.skin > 0.0, "contact.skin", sig6(c.skin), "must be > 0");
}

void checkShearAndOutput(const SceneDef& s, SceneProblems& p) {
  p.need(s.walls.top_mass_scale > 0.0, "walls.top_mass_scale", sig6(s.walls.top_mass_scale),
         "must be > 0");
  const ShearDef& sh = s.shear;
  p.need(sh.normal_stress > 0.0, "shear.normal_stress", sig6(sh.normal_stress), "must be > 0");
  p.need(sh.duration >= 0.0, "shear.duration", sig6(sh.duration), "must be >= 0");
  p.need(sh.compaction_window > 0.0, "shear.compaction_window", sig6(sh.compaction_window),
         "must be > 0");
  p.need(sh.compaction_tolerance > 0.0, "shear.compaction_tolerance", sig6(sh.compaction_tolerance),
         "must be > 0");
  p.need(sh.compaction_max_time >= 2.0 * sh.compaction_window, "shear.compaction_max_time",
         sig6(sh.compaction_max_time), "must be >= 2 * shear.compaction_window");
  p.need(sh.compaction_speed > 0.0, "shear.compaction_speed", sig6(sh.compaction_speed),
         "must be > 0");
  // The fluid's keys are checked by the fluid itself (sceneFluidProblems, scene_fluid.hpp),
  // only when the scene has a fluid.
  p.need(s.output.series_interval > 0.0, "output.series_interval", sig6(s.output.series_interval),
         "must be > 0");
  p.need(s.output.frame_interval >= 0.0, "output.frame_interval", sig6(s.output.frame_interval),
         "must be >= 0 (0: no frames)");
}

// Values that are finite but would overflow the dynamics or never finish.
void checkMagnitudes(const SceneDef& s, SceneProblems& p) {
  const GrainsDef& g = s.grains;
  const ContactDef& c = s.contact;
  const ShearDef& sh = s.shear;
  p.need(std::abs(sh.velocity) <= 1e3, "shear.velocity", sig6(sh.velocity),
         "must lie in [-1000, 1000] m/s (faster shear overflows the contact forces)");
  p.need(c.tangential_damping_ratio <= 100.0, "contact.tangential_damping_ratio",
         sig6(c.tangential_damping_ratio), "must be <= 100");
  p.need(c.stiffness_number <= 1e9, "contact.stiffness_number", sig6(c.stiffness_number),
         "must be <= 1e9");
  p.need(sh.normal_stress <= 1e12, "shear.normal_stress", sig6(sh.normal_stress),
         "must be <= 1e12 Pa");
  p.need(g.gravity <= 1e6, "grains.gravity", sig6(g.gravity), "must be <= 1e6 m/s^2");
  p.need(g.diameter_max <= 1.0, "grains.diameter_max", sig6(g.diameter_max), "must be <= 1 m");
  p.need(g.initial_spacing <= 10.0, "grains.initial_spacing", sig6(g.initial_spacing),
         "must be <= 10 (a looser start only lengthens the compaction)");
  p.need(s.walls.top_mass_scale >= 1e-3 && s.walls.top_mass_scale <= 1e6, "walls.top_mass_scale",
         sig6(s.walls.top_mass_scale), "must lie in [1e-3, 1e6]");
  const double wd = s.walls.grain_diameter;
  const double period = g.columns * g.diameter_mean;
  p.need(wd == 0.0 || (wd >= g.diameter_min && wd <= 10.0 * g.diameter_max && wd <= period / 3.0),
         "walls.grain_diameter", sig6(wd),
         "must be 0 (drawn like the free grains) or in [grains.diameter_min, 10 "
         "grains.diameter_max] and at most a third of grains.columns * grains.diameter_mean");
  if (s.walls.friction)
    p.need(*s.walls.friction >= 0.0 && *s.walls.friction <= 10.0, "walls.friction",
           sig6(*s.walls.friction), "must be contact (contact.friction) or in [0, 10]");
}

void checkCriterionAndLimits(const SceneDef& s, SceneProblems& p) {
  p.need(s.criterion.interval >= 0 && s.criterion.interval <= 1000000, "criterion.interval",
         std::to_string(s.criterion.interval), "must be in [0, 1000000] (0: only at the records)");
  p.need(s.criterion.slope >= 0 && s.criterion.slope <= 1000, "criterion.slope",
         std::to_string(s.criterion.slope), "must be in [0, 1000]");
  p.need(s.criterion.contact_interval >= 0 && s.criterion.contact_interval <= 1000000,
         "criterion.contact_interval", std::to_string(s.criterion.contact_interval),
         "must be in [0, 1000000] (0: only at the records)");
  p.need(s.limits.max_steps > 0.0, "limits.max_steps", sig6(s.limits.max_steps), "must be > 0");
  p.need(s.limits.max_memory >= 0.0, "limits.max_memory", sig6(s.limits.max_memory),
         "must be >= 0 (0: half of the physical memory)");
  const GrainsDef& g = s.grains;
  if (g.size_clip == SizeClip::kRedraw && g.diameter_sd > 0.0 && g.diameter_max >= g.diameter_min) {
    // Redrawing loops until a draw of N(mean, sd) falls inside [min, max].
    const auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    const double inside = phi((g.diameter_max - g.diameter_mean) / g.diameter_sd) -
                          phi((g.diameter_min - g.diameter_mean) / g.diameter_sd);
    if (!(inside >= 1e-3))
      p.bad.push_back("grains.diameter_sd = " + sig6(g.diameter_sd) + ": only a fraction " +
                      sig6(inside) + " of the draws falls in [grains.diameter_min, " +
                      "grains.diameter_max], so size_clip = redraw would never finish (use "
                      "size_clip = clamp, a smaller sd or a wider window)");
  }
}

// What needs valid individual values: the time step against the stability limit, the period
// against the neighbour cut-off, the fluid's coupling, and the estimated cost against limits.*.
void checkDerived(const SceneDef& s, SceneProblems& p) {
  const GrainsDef& g = s.grains;
  const ContactDef& c = s.contact;
  const ContactScales sc = deriveScales(s);
  if (!(sc.timeStep <= sc.stabilityLimit)) {
    const std::string limit =
        "the stability limit sqrt(2 m_min/(6 k_max)) = " + sig6(sc.stabilityLimit) + " s";
    if (c.time_step > 0.0)
      p.bad.push_back("contact.time_step = " + sig6(c.time_step) + " s: above " + limit);
    else
      p.bad.push_back("contact.steps_per_contact = " + sig6(c.steps_per_contact) +
                      " gives a time step " + sig6(sc.timeStep) + " s above " + limit);
  }
  if (s.output.series_interval < sc.timeStep)
    p.bad.push_back("output.series_interval = " + sig6(s.output.series_interval) +
                    ": shorter than the time step " + sig6(sc.timeStep) + " s");
  const double cut = g.diameter_max + c.skin * g.diameter_mean;
  if (g.columns * g.diameter_mean < 2.0 * cut)
    p.bad.push_back("grains.columns = " + std::to_string(g.columns) +
                    ": the layer is shorter than twice the neighbour cut-off");
  const std::vector<std::string> fluid = fluid::sceneFluidProblems(s, &sc);
  p.bad.insert(p.bad.end(), fluid.begin(), fluid.end());
  const SceneCost cost = estimateCost(s);
  if (!(cost.steps <= s.limits.max_steps))
    p.bad.push_back("the scene needs about " + sig6(cost.steps) + " time steps of " +
                    sig6(cost.timeStep) +
                    " s (shear.compaction_max_time + shear.duration), above "
                    "limits.max_steps = " +
                    sig6(s.limits.max_steps) + " (raise it to run anyway)");
  const double memory = s.limits.max_memory > 0.0 ? s.limits.max_memory : 0.5 * physicalMemory();
  if (!(cost.memoryBytes <= memory))
    p.bad.push_back("the scene needs about " + sig6(cost.memoryBytes / 1e9) + " GB (" +
                    sig6(cost.grains) +
                    " grains, neighbour cells, fluid grid), above limits."
                    "max_memory = " +
                    sig6(memory / 1e9) + " GB (" +
                    (s.limits.max_memory > 0.0 ? "as set" : "half of this machine's memory") + ")");
}

}  // namespace

std::vector<std::string> validate(const SceneDef& s) {
  SceneProblems p;
  checkGrains(s.grains, p);
  checkContact(s.contact, p);
  checkShearAndOutput(s, p);
  checkMagnitudes(s, p);
  checkCriterionAndLimits(s, p);
  if (!p.bad.empty()) {
    // The fluid's own values, reported with the rest (its coupling's stability needs valid
    // contact scales, so it is left out).
    const std::vector<std::string> fluid = fluid::sceneFluidProblems(s, nullptr);
    p.bad.insert(p.bad.end(), fluid.begin(), fluid.end());
    return p.bad;
  }
  checkDerived(s, p);
  return p.bad;
}

double physicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 8e9;
}

SceneCost estimateCost(const SceneDef& s) {
  SceneCost c;
  const GrainsDef& g = s.grains;
  c.timeStep = deriveScales(s).timeStep;
  const double compaction = s.grains.packing.empty() ? s.shear.compaction_max_time : 0.0;
  c.steps = (compaction + s.shear.duration) / c.timeStep;
  // The loose start (generateLoosePacking): lx = columns * diameter_mean, rows of lattice cells
  // of pitch initial_spacing * diameter_max.
  const double pitch = g.initial_spacing * g.diameter_max;
  const double lx = static_cast<double>(g.columns) * g.diameter_mean;
  const double free = static_cast<double>(g.columns) * static_cast<double>(g.rows);
  const double perRow = std::max(1.0, std::floor(lx / pitch));
  const double lz = (std::ceil(free / perRow) + 2.0) * pitch;
  const double walls = 2.0 * lx / g.diameter_min;
  c.grains = free + walls;
  const double cut = g.diameter_max + s.contact.skin * g.diameter_mean;
  const double cells = std::max(1.0, lx / cut) * std::max(1.0, lz / cut);
  // Per grain: state, forces, contact history and neighbour pairs (about 1 KB); per neighbour
  // cell a head index; per fluid cell about 60 doubles of fields and solver storage.
  double bytes = 1024.0 * c.grains + 16.0 * cells;
  if (s.fluid.model != FluidModel::kNone)
    bytes +=
        480.0 * std::max(1.0, lx / s.fluid.grid_spacing) * std::max(1.0, lz / s.fluid.grid_spacing);
  c.memoryBytes = bytes;
  return c;
}

namespace {

// One InputError naming the source and every problem.
[[noreturn]] void throwSceneProblems(const std::string& source,
                                     const std::vector<std::string>& bad) {
  std::string msg = "scene " + source + ": " + std::to_string(bad.size()) +
                    (bad.size() == 1 ? " problem: " : " problems: ");
  for (std::size_t k = 0; k < bad.size(); ++k) msg += (k ? "; " : "") + bad[k];
  throw InputError(msg);
}

}  // namespace

void requireValid(const SceneDef& scene, const std::string& source) {
  const std::vector<std::string> bad = validate(scene);
  if (!bad.empty()) throwSceneProblems(source, bad);
}

SceneDef loadScene(const std::string& text, const std::vector<std::string>& overrides,
                   const std::string& source) {
  std::vector<std::string> bad;
  SceneDef s = parseScene(text, overrides, bad);
  const std::vector<std::string> more = validate(s);
  bad.insert(bad.end(), more.begin(), more.end());
  if (!bad.empty()) throwSceneProblems(source, bad);
  return s;
}

}  // namespace liqcrit::sim
