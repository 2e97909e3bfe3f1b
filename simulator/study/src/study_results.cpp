// Per-variant results, run summaries and the study index (study_results.hpp).
#include "liqcrit/study/study_results.hpp"

#include "liqcrit/loading.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <sstream>

#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "liqcrit/io/run_writer.hpp"

namespace liqcrit::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void replaceFile(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path + ": cannot replace (" + ec.message() + ")");
}

}  // namespace

std::string variantStem(const std::string& dir, std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "variant_%04zu", index);
  return (std::filesystem::path(dir) / buf).string();
}

RunSummary summariseRun(const std::string& runPath) {
  RunSummary s;
  std::vector<double> t, mu, pmax;
  double sigmaN = kNaN;
  bool hasMaps = false;
  {  // closed before the maps are opened
    std::optional<io::RunReader> run;
    try {
      run.emplace(runPath);
    } catch (const InputError&) {
      throw InputError("run " + runPath + ": cannot open");
    }
    t = run->series("time").value_or(std::vector<double>{});
    mu = run->series("mu_a").value_or(std::vector<double>{});
    pmax = run->series("p_max").value_or(std::vector<double>{});
    sigmaN = run->sigmaN().value_or(kNaN);
    // A fluid run with output.frame_interval = 0 declares the maps but writes no frame.
    const std::vector<double> frames = run->series("frame_time").value_or(std::vector<double>{1.0});
    hasMaps = run->hasVariable("pore_pressure") && !frames.empty();
  }
  double sum = 0.0;
  bool below = false;
  const std::size_t loaded = loadedFrom(mu);  // as validate's events: not the loading from rest
  for (std::size_t k = 0; k < mu.size(); ++k) {
    sum += mu[k];
    if (mu[k] < kEventMuA && !below && k >= loaded) s.eventCount += 1.0;
    below = mu[k] < kEventMuA;
  }
  s.meanMuA = mu.empty() ? kNaN : sum / static_cast<double>(mu.size());
  const double interval = t.size() >= 2 ? t[1] - t[0] : kNaN;
  if (pmax.empty()) {
    s.timeMaxAbove = kNaN;
  } else {
    double n = 0.0;
    for (double p : pmax) n += p >= sigmaN ? 1.0 : 0.0;
    s.timeMaxAbove = n * interval;
  }
  for (int q = 0; q < 3; ++q) s.planar[q] = s.surface[q] = kNaN;
  // The best plane and surface of every pressure frame (a dry run, or one without frames, has
  // none: NaN).
  if (!hasMaps) return s;
  io::ReadOptions ro;
  ro.variable = "pore_pressure";
  std::unique_ptr<io::FrameSource> src = io::openFrames(runPath, ro);
  std::vector<std::unique_ptr<Criterion>> criteria =
      makeCriteria(selectCriteria("planar,surface", 2), src->grid(), CriteriaOptions{});
  std::vector<double> planes, surfaces;
  for (std::size_t k = 0; k < src->frameCount(); ++k) {
    const Frame f = src->read(k);
    const std::vector<CriterionRecord> recs =
        evaluateCriteria(criteria, f.view(src->grid()), CriterionContext{sigmaN});
    for (const CriterionRecord& r : recs) {
      if (r.name == "planar") planes.push_back(r.best / sigmaN);
      if (r.name == "surface") surfaces.push_back(r.best / sigmaN);
    }
  }
  const double qs[3] = {0.5, 0.9, 1.0};
  for (int q = 0; q < 3; ++q) {
    s.planar[q] = quantile(planes, qs[q]);
    s.surface[q] = quantile(surfaces, qs[q]);
  }
  return s;
}

std::string formatResult(const VariantResult& r) {
  std::ostringstream os;
  char buf[64];
  auto num = [&](const char* key, double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    os << key << " " << buf << "\n";
  };
  os << "liqcrit-variant 1\n";
  os << "status "
     << (r.status == VariantStatus::kDone     ? "done"
         : r.status == VariantStatus::kFailed ? "failed"
                                              : "pending")
     << "\n";
  num("wall_seconds", r.wallSeconds);
  num("mean_mu_a", r.summary.meanMuA);
  num("event_count", r.summary.eventCount);
  num("time_p_max_above_sigma_n", r.summary.timeMaxAbove);
  for (int q = 0; q < 3; ++q) num("planar", r.summary.planar[q]);
  for (int q = 0; q < 3; ++q) num("surface", r.summary.surface[q]);
  std::string err = r.error;
  std::replace(err.begin(), err.end(), '\n', ' ');
  os << "error " << err << "\n";
  return os.str();
}

bool parseResult(const std::string& text, VariantResult& r) {
  std::istringstream is(text);
  std::string line;
  if (!std::getline(is, line) || line != "liqcrit-variant 1") return false;
  int planar = 0, surface = 0;
  bool status = false;
  while (std::getline(is, line)) {
    const auto sp = line.find(' ');
    const std::string key = line.substr(0, sp);
    const std::string val = sp == std::string::npos ? "" : line.substr(sp + 1);
    if (key == "error") {
      r.error = val;
      continue;
    }
    if (key == "status") {
      status = true;
      if (val == "done") {
        r.status = VariantStatus::kDone;
      } else if (val == "failed") {
        r.status = VariantStatus::kFailed;
      } else if (val == "pending") {
        r.status = VariantStatus::kPending;
      } else {
        return false;
      }
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(val.c_str(), &end);
    if (val.empty() || *end != '\0') return false;
    if (key == "wall_seconds") {
      r.wallSeconds = v;
    } else if (key == "mean_mu_a") {
      r.summary.meanMuA = v;
    } else if (key == "event_count") {
      r.summary.eventCount = v;
    } else if (key == "time_p_max_above_sigma_n") {
      r.summary.timeMaxAbove = v;
    } else if (key == "planar" && planar < 3) {
      r.summary.planar[planar++] = v;
    } else if (key == "surface" && surface < 3) {
      r.summary.surface[surface++] = v;
    } else {
      return false;
    }
  }
  // Studies before signal kills became resumable recorded them as "failed" with the error
  // "killed by signal N" (the OOM killer, a node's reaper, SIGKILL): not the variant's fault,
  // so such a variant is pending, and --resume runs it again as it would a new one.
  if (r.status == VariantStatus::kFailed && r.error.rfind("killed by signal ", 0) == 0)
    r.status = VariantStatus::kPending;
  return status && planar == 3 && surface == 3;
}

void writeResult(const std::string& path, const VariantResult& r) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    os << formatResult(r);
    os.flush();
    if (!os) throw InputError(tmp + ": cannot write");
  }
  replaceFile(tmp, path);
}

namespace {

constexpr const char* kQuantiles[3] = {"q50", "q90", "max"};

io::VariableSpec indexSpec(const std::string& name, io::VarType type, const std::string& units,
                           const std::string& longName) {
  io::VariableSpec v;
  v.name = name;
  v.dims = {"variant"};
  v.type = type;
  v.units = units;
  v.longName = longName;
  return v;
}

// Per varied key: whether every value is a number (stored as doubles; anything else as text).
std::vector<bool> numericAxes(const StudyDef& study) {
  std::vector<bool> numeric(study.axes.size(), true);
  for (std::size_t a = 0; a < study.axes.size(); ++a) {
    for (const std::string& v : study.axes[a].values) {
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      numeric[a] = numeric[a] && *end == '\0';
    }
  }
  return numeric;
}

void defineIndex(io::RunWriter& w, const StudyDef& study, const std::vector<bool>& numeric,
                 std::size_t n) {
  w.addDimension("variant", n);
  io::VariableSpec index = indexSpec("variant", io::VarType::kInt, "", "variant index");
  index.fill = false;
  w.addVariable(index);
  for (std::size_t a = 0; a < study.axes.size(); ++a)
    w.addVariable(indexSpec(study.axes[a].key,
                            numeric[a] ? io::VarType::kDouble : io::VarType::kString, "",
                            "scene key " + study.axes[a].key));
  w.addVariable(indexSpec("overrides", io::VarType::kString, "",
                          "the variant's scene overrides (section.key=value)"));
  w.addVariable(indexSpec("run_file", io::VarType::kString, "", "run file, relative to the index"));
  io::VariableSpec status = indexSpec("status", io::VarType::kByte, "", "variant status");
  status.fill = false;
  w.addVariable(status);
  w.setVariableAttribute("status", "flag_values", std::span<const int>(std::vector<int>{0, 1, 2}));
  w.setVariableAttribute("status", "flag_meanings", std::string("pending done failed"));
  w.addVariable(indexSpec("error", io::VarType::kString, "", "one-line error of a failed variant"));
  w.addVariable(indexSpec("wall_seconds", io::VarType::kDouble, "s", "wall time of the run"));
  w.addVariable(indexSpec("estimated_steps", io::VarType::kDouble, "1",
                          "time steps estimated before the run (compaction + shear)"));
  w.addVariable(indexSpec("mean_mu_a", io::VarType::kDouble, "1", "mean apparent friction"));
  w.addVariable(
      indexSpec("event_count", io::VarType::kDouble, "1", "intervals of mu_a below 0.01 (events)"));
  w.addVariable(indexSpec("time_p_max_above_sigma_n", io::VarType::kDouble, "s",
                          "time with max P >= sigma_n (series records)"));
  for (const char* c : {"planar", "surface"})
    for (int k = 0; k < 3; ++k)
      w.addVariable(
          indexSpec(std::string(c) + "_best_" + kQuantiles[k], io::VarType::kDouble, "1",
                    std::string(c == std::string("planar") ? "best plane" : "best surface") +
                        " / sigma_n over the frames, " + kQuantiles[k]));
  w.setAttribute("study_file", study.path);
  w.setAttribute("base_scene", study.scenePath);
  w.setAttribute("combine", std::string(study.zip ? "zip" : "product"));
  w.setAttribute("Conventions", std::string("CF-1.8"));
}

void writeIndexData(io::RunWriter& w, const std::string& dir, const StudyDef& study,
                    const std::vector<bool>& numeric, const std::vector<Variant>& variants,
                    const std::vector<VariantResult>& results) {
  const std::size_t n = variants.size();
  std::vector<double> col(n);
  auto column = [&](const std::string& var, auto get) {
    for (std::size_t v = 0; v < n; ++v) col[v] = get(v);
    w.write(var, col);
  };
  column("variant", [&](std::size_t v) { return static_cast<double>(v); });
  for (std::size_t a = 0; a < study.axes.size(); ++a) {
    if (numeric[a]) {
      column(study.axes[a].key, [&](std::size_t v) {
        return std::strtod(variants[v].params[a].second.c_str(), nullptr);
      });
    } else {
      for (std::size_t v = 0; v < n; ++v)
        w.writeText(study.axes[a].key, v, variants[v].params[a].second);
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    std::string o;
    for (const std::string& s : variants[v].overrides) o += (o.empty() ? "" : " ") + s;
    w.writeText("overrides", v, o);
    w.writeText("run_file", v,
                std::filesystem::path(variantStem(dir, v)).filename().string() + ".nc");
    w.writeText("error", v, results[v].error);
  }
  column("status", [&](std::size_t v) { return static_cast<double>(results[v].status); });
  column("wall_seconds", [&](std::size_t v) { return results[v].wallSeconds; });
  column("estimated_steps", [&](std::size_t v) { return variants[v].cost.steps; });
  auto metric = [&](const std::string& var, auto get) {
    column(var, [&](std::size_t v) {
      return results[v].status == VariantStatus::kDone ? get(results[v].summary) : kNaN;
    });
  };
  metric("mean_mu_a", [](const RunSummary& s) { return s.meanMuA; });
  metric("event_count", [](const RunSummary& s) { return s.eventCount; });
  metric("time_p_max_above_sigma_n", [](const RunSummary& s) { return s.timeMaxAbove; });
  for (int k = 0; k < 3; ++k) {
    metric(std::string("planar_best_") + kQuantiles[k],
           [k](const RunSummary& s) { return s.planar[k]; });
    metric(std::string("surface_best_") + kQuantiles[k],
           [k](const RunSummary& s) { return s.surface[k]; });
  }
}

}  // namespace

void writeStudyIndex(const std::string& dir, const StudyDef& study,
                     const std::vector<Variant>& variants,
                     const std::vector<VariantResult>& results) {
  const std::string path = (std::filesystem::path(dir) / "study.nc").string();
  const std::string tmp = path + ".partial";
  {
    io::RunWriter w(tmp, "study");
    const std::vector<bool> numeric = numericAxes(study);
    defineIndex(w, study, numeric, variants.size());
    writeIndexData(w, dir, study, numeric, variants, results);
    w.close();
  }
  replaceFile(tmp, path);
}

}  // namespace liqcrit::study
