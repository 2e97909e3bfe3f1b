#include "liqcrit/validation/run_series.hpp"

#include <cmath>

#include "liqcrit/criteria.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "liqcrit/validation/statistics.hpp"

namespace liqcrit::validation {

const std::vector<std::string>& scoredCriteria() {
  static const std::vector<std::string> names = inRunCriteria();
  return names;
}

const std::string& contactTruthName() {
  static const std::string name = "contact_weakest";
  return name;
}

std::vector<std::string> scoredNames(const std::vector<RunSeries>& runs) {
  std::vector<std::string> names = scoredCriteria();
  bool all = !runs.empty();
  for (const RunSeries& r : runs) all = all && r.hasContactTruth();
  if (all) names.push_back(contactTruthName());
  return names;
}

const std::vector<std::string>& tractionNames() {
  static const std::vector<std::string> names = {"planar_contact_normal", "planar_contact_shear",
                                                 "surface_contact_normal", "surface_contact_shear",
                                                 "surface_form_drag"};
  return names;
}

namespace {

std::vector<double> required(const io::RunReader& f, const std::string& name) {
  if (std::optional<std::vector<double>> v = f.series(name)) return std::move(*v);
  const bool peak = name.size() > 5 && name.compare(name.size() - 5, 5, "_peak") == 0;
  throw InputError("run " + f.path() + ": no variable " + name +
                   (peak ? " (a run without in-run criteria: simulate it with a fluid and a "
                           "run file)"
                         : ""));
}

std::vector<double> optional(const io::RunReader& f, const std::string& name) {
  return f.series(name).value_or(std::vector<double>{});
}

// The frame tractions, all or none (a run with a lumped fluid or an older file has none).
void readTractions(const io::RunReader& f, RunSeries& r) {
  for (const std::string& n : tractionNames()) {
    std::vector<double> v = optional(f, n);
    if (v.empty()) break;
    if (r.frameTime.empty()) r.frameTime = required(f, "frame_time");
    if (v.size() != r.frameTime.size())
      throw InputError("run " + r.path + ": " + n + " has " + std::to_string(v.size()) +
                       " frames, frame_time has " + std::to_string(r.frameTime.size()));
    r.tractions.push_back(std::move(v));
  }
  if (r.tractions.size() != tractionNames().size()) r.tractions.clear(), r.frameTime.clear();
}

}  // namespace

namespace {
// What a liqcrit file of another schema is, for the refusal.
std::string kindOf(const std::string& schema) {
  if (schema == "results") return "an analyze results file";
  if (schema == "validation") return "a validate results file";
  if (schema == "study") return "a study index (validate takes its DIR/variant_NNNN.nc runs)";
  return "a file of liqcrit_schema '" + schema.substr(0, 40) + "'";
}
}  // namespace

RunSeries readRunSeries(const std::string& path, double tolerance) {
  const io::RunReader f(path);
  if (const std::optional<std::string> schema = f.schema(); schema && *schema != "run")
    throw InputError("run " + path + ": " + kindOf(*schema) +
                     "; validate takes simulate run files (liqcrit_schema \"run\")");
  RunSeries r;
  r.path = path;
  r.t = required(f, "time");
  r.mu = required(f, "mu_a");
  r.ke = optional(f, "kinetic_energy");
  r.pMean = optional(f, "p_mean");
  r.pMax = optional(f, "p_max");
  const std::optional<double> sigmaN = f.sigmaN();
  if (!sigmaN || !(*sigmaN > 0))
    throw InputError("run " + path + ": no positive sigma_n attribute");
  r.sigmaN = *sigmaN;
  // A run without a fluid (no p_mean series) has P = 0: no criterion is ever met, and its
  // events count as unexplained (the dry control).
  r.dry = r.pMean.empty();
  readTractions(f, r);
  r.coarseGrain = f.coarseGrain("criterion_coarse_grain").value_or(CoarseGrain::none());
  for (const std::string& c : scoredCriteria()) {
    if (r.dry) {
      r.liquefied.emplace_back(r.t.size(), 0);
      r.peak.emplace_back(r.t.size(), 0.0);
      continue;
    }
    const std::string series = criterionEntry(c).runSeries + "_peak";
    std::vector<double> peak = required(f, series);
    if (peak.size() != r.t.size())
      throw InputError("run " + path + ": " + series + " has " + std::to_string(peak.size()) +
                       " records, time has " + std::to_string(r.t.size()));
    std::vector<char> l(peak.size());
    for (std::size_t k = 0; k < peak.size(); ++k)
      l[k] = std::isfinite(peak[k]) && verdict(peak[k], r.sigmaN, tolerance).liquefied;
    r.liquefied.push_back(std::move(l));
    r.peak.push_back(std::move(peak));
  }
  if (std::vector<double> low = optional(f, "contact_weakest_normal_low"); !low.empty() && !r.dry) {
    if (low.size() != r.t.size())
      throw InputError("run " + path + ": contact_weakest_normal_low has " +
                       std::to_string(low.size()) + " records, time has " +
                       std::to_string(r.t.size()));
    std::vector<double> peak(low.size());
    std::vector<char> l(low.size());
    for (std::size_t k = 0; k < low.size(); ++k) {
      peak[k] = std::isfinite(low[k]) ? r.sigmaN * (1.0 - low[k]) : kNaN;
      l[k] = std::isfinite(peak[k]) && verdict(peak[k], r.sigmaN, tolerance).liquefied;
    }
    r.liquefied.push_back(std::move(l));
    r.peak.push_back(std::move(peak));
  }
  if (r.mu.size() != r.t.size())
    throw InputError("run " + path + ": mu_a and time differ in length");
  if (r.t.size() < 10) throw InputError("run " + path + ": fewer than 10 series records");
  r.dt = (r.t.back() - r.t.front()) / static_cast<double>(r.t.size() - 1);
  if (r.ke.size() != r.t.size()) r.ke.assign(r.t.size(), kNaN);
  return r;
}

}  // namespace liqcrit::validation
