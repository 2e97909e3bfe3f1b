// Study files: parsing, range expansion, the product or zip of the axes, and validation of
// every variant before the first one runs (study_file.hpp).
#include "liqcrit/study/study_file.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/io/text_file.hpp"

namespace liqcrit::study {

namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;

constexpr std::size_t kMaxVariants = 100000;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool parseInteger(const std::string& s, long long& v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && *end == '\0';
}

// "a, b, c" or an integer range "first:last" / "first:last:step" (inclusive).
std::vector<std::string> parseValues(const std::string& key, const std::string& text,
                                     std::vector<std::string>& problems) {
  std::vector<std::string> out;
  const std::string t = trim(text);
  if (t.find(':') != std::string::npos && t.find(',') == std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(t);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(trim(p));
    long long a = 0, b = 0, step = 1;
    if (parts.size() < 2 || parts.size() > 3 || !parseInteger(parts[0], a) ||
        !parseInteger(parts[1], b) || (parts.size() == 3 && !parseInteger(parts[2], step)) ||
        step <= 0 || b < a) {
      problems.push_back("[vary] " + key + " = " + t +
                         ": a range is FIRST:LAST or FIRST:LAST:STEP with integers, FIRST <= "
                         "LAST and STEP > 0");
      return out;
    }
    // In unsigned arithmetic: b - a and a + k * step cannot overflow there (b >= a), and the
    // loop counts values rather than stepping past b (a range ending at INT64_MAX looped).
    const unsigned long long span =
        static_cast<unsigned long long>(b) - static_cast<unsigned long long>(a);
    const unsigned long long count = span / static_cast<unsigned long long>(step) + 1;
    if (count > kMaxVariants) {
      problems.push_back("[vary] " + key + " = " + shortened(t) + ": more than " +
                         std::to_string(kMaxVariants) + " values");
      return out;
    }
    for (unsigned long long k = 0; k < count; ++k)
      out.push_back(std::to_string(static_cast<long long>(
          static_cast<unsigned long long>(a) + k * static_cast<unsigned long long>(step))));
    return out;
  }
  std::stringstream ss(t);
  for (std::string p; std::getline(ss, p, ',');) {
    p = trim(p);
    if (p.empty()) {
      problems.push_back("[vary] " + key + " = " + t + ": an empty value in the list");
      return {};
    }
    out.push_back(p);
  }
  if (out.empty()) problems.push_back("[vary] " + key + ": no values");
  return out;
}

const char* const kConfined =
    "a path in a study file must be relative and without '..' (give --out on the command line "
    "to write elsewhere)";

// Whether a path named in a file for writing leaves the folder it is relative to.
bool escapesFolder(const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return true;
  for (const fs::path& part : p)
    if (part == "..") return true;
  return false;
}

// The scene keys whose values are file paths. A relative one that a study file gives ([set],
// [vary]) is relative to the study file's folder: the variants get it resolved, as --set
// overrides (which `liqcrit simulate` takes relative to the folder it runs in).
bool isPathKey(const std::string& key) {
  return key == "grains.packing" || key == "output.packing";
}

std::string resolvedFrom(const fs::path& folder, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (folder / path).lexically_normal().string();
}

std::string overrideFor(const fs::path& folder, const std::string& key, const std::string& value) {
  return key + "=" + (isPathKey(key) ? resolvedFrom(folder, value) : value);
}

}  // namespace

std::string Variant::label() const {
  std::string s;
  for (const auto& [k, v] : params) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s.empty() ? "base" : s;
}

StudyDef parseStudy(const std::string& path) {
  StudyDef st;
  st.path = path;
  const std::string text = io::readTextFile(path, "study");
  std::istringstream in(text);
  po::parsed_options parsed(nullptr);
  try {
    parsed = po::parse_config_file(in, po::options_description(), true);
  } catch (const po::invalid_config_file_syntax& e) {
    throw InputError("study " + path + ": " + sim::iniSyntaxProblem(text, e.tokens()));
  } catch (const po::error&) {  // never what(): it can loop on the file's text (scene_def.hpp)
    throw InputError("study " + path + ": " + sim::iniFormatProblem());
  }
  const std::vector<std::string> keyList = sim::sceneKeys();
  const std::set<std::string> sceneKeys(keyList.begin(), keyList.end());
  std::vector<std::string> problems;
  std::set<std::string> seen;
  std::string scene, output, combine = "product";
  std::vector<std::string> setValues;  // the [set] values as written, beside st.sets
  const fs::path folder = fs::path(path).parent_path();
  for (const po::option& o : parsed.options) {
    const std::string& k = o.string_key;
    const std::string v = o.value.empty() ? "" : trim(o.value.front());
    if (!seen.insert(k).second) {
      problems.push_back(k + ": given twice");
      continue;
    }
    const auto dot = k.find('.');
    const std::string section = dot == std::string::npos ? "" : k.substr(0, dot);
    const std::string name = dot == std::string::npos ? k : k.substr(dot + 1);
    if (section == "study") {
      if (name == "scene") {
        scene = v;
      } else if (name == "output") {
        output = v;
      } else if (name == "combine") {
        combine = v;
      } else {
        problems.push_back("[study] " + name + ": unknown key (expected scene, output, combine)");
      }
    } else if (section == "vary" || section == "set") {
      if (!sceneKeys.count(name)) {
        problems.push_back("[" + section + "] " + name +
                           ": not a scene key (liqcrit simulate "
                           "--help lists them)");
      } else if (section == "set") {
        st.sets.push_back(name + "=" + v);
        setValues.push_back(v);
      } else {
        StudyAxis a{name, parseValues(name, v, problems)};
        if (!a.values.empty()) st.axes.push_back(std::move(a));
      }
    } else {
      problems.push_back(k + ": unknown section (expected [study], [vary], [set])");
    }
  }
  for (const std::string& s : st.sets) {
    const std::string key = s.substr(0, s.find('='));
    for (const StudyAxis& a : st.axes)
      if (a.key == key) problems.push_back(key + ": both in [set] and in [vary]");
  }
  if (combine == "zip") {
    st.zip = true;
  } else if (combine != "product") {
    problems.push_back("[study] combine = " + combine + ": expected product or zip");
  }
  if (st.zip) {
    for (const StudyAxis& a : st.axes)
      if (a.values.size() != st.axes.front().values.size())
        problems.push_back("[vary] " + a.key + ": " + std::to_string(a.values.size()) +
                           " values, but combine = zip needs as many as " + st.axes.front().key +
                           " (" + std::to_string(st.axes.front().values.size()) + ")");
  }
  if (scene.empty()) {
    problems.push_back("[study] scene: missing (the base scene file)");
  } else {
    st.scenePath = (fs::path(scene).is_absolute() ? fs::path(scene) : folder / scene).string();
    try {
      st.sceneText = io::readTextFile(st.scenePath, "scene");
    } catch (const InputError& e) {
      problems.push_back(std::string("[study] scene: ") + e.what());
    }
  }
  // Paths a study file names for writing stay below the study file's folder, which they are
  // relative to; without an output the folder is the study file's stem in the current folder
  // (as --out, a name given on the command line, would be).
  if (output.empty()) {
    st.output = fs::path(path).stem().string();
  } else if (escapesFolder(output)) {
    problems.push_back("[study] output = " + shortened(output) + ": " + kConfined);
  } else {
    st.output = resolvedFrom(folder, output);
  }
  for (std::size_t i = 0; i < st.sets.size(); ++i) {
    const std::string key = st.sets[i].substr(0, st.sets[i].find('='));
    if (key == "output.packing" && escapesFolder(setValues[i]))
      problems.push_back("[set] output.packing = " + shortened(setValues[i]) + ": " + kConfined);
    st.sets[i] = overrideFor(folder, key, setValues[i]);
  }
  for (const StudyAxis& a : st.axes)
    for (const std::string& v : a.values)
      if (a.key == "output.packing" && escapesFolder(v))
        problems.push_back("[vary] output.packing = " + shortened(v) + ": " + kConfined);
  if (!problems.empty()) {
    std::string msg = "study " + path + ": " + problems.front();
    for (std::size_t i = 1; i < problems.size(); ++i) msg += "; " + problems[i];
    throw InputError(msg);
  }
  return st;
}

std::vector<Variant> expandStudy(const StudyDef& st) {
  std::size_t n = 1;
  if (st.zip) {
    n = st.axes.empty() ? 1 : st.axes.front().values.size();
  } else {
    for (const StudyAxis& a : st.axes) {
      if (n > kMaxVariants / a.values.size())
        throw InputError("study " + st.path + ": more than " + std::to_string(kMaxVariants) +
                         " variants");
      n *= a.values.size();
    }
  }
  std::vector<Variant> out(n);
  const fs::path folder = fs::path(st.path).parent_path();
  // Problems grouped by their text, so that one bad [set] value is told once, not per variant.
  std::vector<std::pair<std::string, std::vector<std::size_t>>> problems;
  std::size_t invalid = 0;
  for (std::size_t v = 0; v < n; ++v) {
    Variant& var = out[v];
    var.index = v;
    std::size_t rest = v;
    std::vector<std::size_t> pick(st.axes.size());
    for (std::size_t a = st.axes.size(); a-- > 0;) {  // the first axis outermost
      const std::size_t len = st.axes[a].values.size();
      pick[a] = st.zip ? v : rest % len;
      rest = st.zip ? rest : rest / len;
    }
    var.overrides = st.sets;
    for (std::size_t a = 0; a < st.axes.size(); ++a) {
      var.params.emplace_back(st.axes[a].key, st.axes[a].values[pick[a]]);
      var.overrides.push_back(overrideFor(folder, st.axes[a].key, st.axes[a].values[pick[a]]));
    }
    try {
      var.scene = sim::loadScene(st.sceneText, var.overrides, st.scenePath);
      var.cost = sim::estimateCost(var.scene);
    } catch (const InputError& e) {
      ++invalid;
      auto it = std::find_if(problems.begin(), problems.end(),
                             [&](const auto& p) { return p.first == e.what(); });
      if (it == problems.end()) it = problems.insert(problems.end(), {e.what(), {}});
      it->second.push_back(v);
    }
  }
  if (!problems.empty()) {
    std::string msg = "study " + st.path + ": " + std::to_string(invalid) + " of " +
                      std::to_string(n) + " variants are invalid: ";
    for (std::size_t i = 0; i < problems.size() && i < 20; ++i) {
      const auto& [text, which] = problems[i];
      std::string who;
      if (which.size() == n && n > 1) {
        who = "every variant";
      } else if (which.size() == 1) {
        who = "variant " + std::to_string(which[0]) + " (" + out[which[0]].label() + ")";
      } else {
        who = "variants";
        for (std::size_t k = 0; k < which.size() && k < 10; ++k)
          who += (k ? ", " : " ") + std::to_string(which[k]);
        if (which.size() > 10) who += ", ...";
      }
      msg += (i ? "; " : "") + who + ": " + text;
    }
    if (problems.size() > 20) msg += "; ...";
    throw InputError(msg);
  }
  return out;
}

}  // namespace liqcrit::study
