#include "liqcrit/validation/run_series.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "liqcrit/criteria.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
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

// A run without in-run criterion series (from another code, or written before them): the
// scored criteria evaluated on each pore_pressure frame (at the run's criterion_slope and
// coarse-graining), each frame's best held until the next frame, so the criteria are known every
// frame interval only (RunSeries::criterionInterval). Records before the first frame: NaN.
void criteriaFromMaps(const io::RunReader& f, RunSeries& r, double tolerance) {
  if (!f.hasVariable("pore_pressure"))
    throw InputError("run " + r.path + ": no in-run criterion series (" +
                     criterionEntry(scoredCriteria().front()).runSeries +
                     "_peak) and no pore_pressure frames to compute them from");
  const std::vector<double> frameTime = required(f, "frame_time");
  for (std::size_t k = 0; k < frameTime.size(); ++k)
    if (!std::isfinite(frameTime[k]) || (k > 0 && !(frameTime[k] > frameTime[k - 1])))
      throw InputError("run " + r.path +
                       ": frame_time is not finite and strictly increasing at frame " +
                       std::to_string(k));
  if (frameTime.size() < 2)
    throw InputError("run " + r.path +
                     ": fewer than 2 pore_pressure frames to compute the criteria from (and no "
                     "in-run criterion series)");
  io::ReadOptions ro;
  ro.variable = "pore_pressure";
  std::unique_ptr<io::FrameSource> src = io::openFrames(r.path, ro);
  const Grid& g = src->grid();
  if (g.rank() != 2) throw InputError("run " + r.path + ": pore_pressure is not 2D");
  if (src->frameCount() != frameTime.size())
    throw InputError("run " + r.path + ": pore_pressure has " + std::to_string(src->frameCount()) +
                     " frames, frame_time has " + std::to_string(frameTime.size()));
  CriteriaOptions co;
  if (const std::optional<double> k = f.numberAttribute("criterion_slope")) {
    if (!(*k >= 0 && *k <= 1000 && *k == std::floor(*k)))
      throw InputError("run " + r.path +
                       ": attribute criterion_slope is not an integer in "
                       "[0, 1000]");
    co.surface.slope = static_cast<int>(*k);
  }
  std::vector<std::unique_ptr<Criterion>> criteria = makeCriteria(scoredCriteria(), g, co);
  const CriterionContext ctx{r.sigmaN, tolerance};
  std::vector<std::vector<double>> best(criteria.size(),
                                        std::vector<double>(frameTime.size(), kNaN));
  std::vector<double> scaled;
  for (std::size_t fr = 0; fr < frameTime.size(); ++fr) {
    Frame frame = src->read(fr);
    if (!r.coarseGrain.isNone()) {
      coarseGrain(r.coarseGrain, frame.view(g), scaled);
      frame.values.swap(scaled);
    }
    for (std::size_t c = 0; c < criteria.size(); ++c)
      best[c][fr] = criteria[c]->evaluate(frame.view(g), ctx).best;
  }
  for (std::size_t c = 0; c < criteria.size(); ++c) {
    std::vector<double> peak(r.t.size(), kNaN);
    std::vector<char> l(r.t.size(), 0);
    std::size_t fr = 0;  // the frames at or before t_k are [0, fr)
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      while (fr < frameTime.size() && frameTime[fr] <= r.t[k]) ++fr;
      if (fr == 0) continue;
      peak[k] = best[c][fr - 1];
      l[k] = std::isfinite(peak[k]) && verdict(peak[k], r.sigmaN, tolerance).liquefied;
    }
    r.liquefied.push_back(std::move(l));
    r.peak.push_back(std::move(peak));
  }
  double gap = 0;
  for (std::size_t k = 1; k < frameTime.size(); ++k)
    gap = std::max(gap, frameTime[k] - frameTime[k - 1]);
  r.criterionInterval = gap;
  r.criteriaFromMaps = true;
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

RunSeries readRunSeries(const std::string& path, double tolerance,
                        const std::optional<CoarseGrain>& fromMaps) {
  const io::RunReader f(path);
  if (const std::optional<std::string> schema = f.schema(); schema && *schema != "run")
    throw InputError("run " + path + ": " + kindOf(*schema) +
                     "; validate takes simulate run files (liqcrit_schema \"run\")");
  RunSeries r;
  r.path = path;
  r.t = required(f, "time");
  // The scores count records in windows and blocks of dt = (t_last - t_first) / (n - 1): a time
  // that is not finite and strictly increasing would give a negative or infinite record count.
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (!std::isfinite(r.t[k]) || (k > 0 && !(r.t[k] > r.t[k - 1])))
      throw InputError("run " + path + ": time is not finite and strictly increasing at record " +
                       std::to_string(k));
  r.mu = required(f, "mu_a");
  r.ke = optional(f, "kinetic_energy");
  r.pMean = optional(f, "p_mean");
  r.pMax = optional(f, "p_max");
  const std::optional<double> sigmaN = f.sigmaN();
  if (!sigmaN || !(*sigmaN > 0))
    throw InputError("run " + path + ": no positive sigma_n attribute");
  r.sigmaN = *sigmaN;
  // A run without a fluid (no p_mean series, no pressure maps) has P = 0: no criterion is ever met,
  // and its events count as unexplained (the dry control).
  r.dry = r.pMean.empty() && !f.hasVariable("pore_pressure");
  readTractions(f, r);
  r.coarseGrain = f.coarseGrain("criterion_coarse_grain").value_or(CoarseGrain::none());
  if (fromMaps && !r.dry) {
    fromMaps->validate("--criteria-from-maps");
    if (fromMaps->kind == CoarseGrain::Kind::kModel)
      io::checkModelDiscretisation(path, "--criteria-from-maps model");
    r.coarseGrain = *fromMaps;
  }
  // The in-run series, or, when the run has none of them, the criteria from its maps.
  const bool inRun = std::any_of(
      scoredCriteria().begin(), scoredCriteria().end(),
      [&](const std::string& c) { return f.hasVariable(criterionEntry(c).runSeries + "_peak"); });
  if (!r.dry && (!inRun || fromMaps)) criteriaFromMaps(f, r, tolerance);
  for (const std::string& c : scoredCriteria()) {
    if (r.criteriaFromMaps) break;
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
  if (!r.criteriaFromMaps) r.criterionInterval = r.dt;
  if (r.ke.size() != r.t.size()) r.ke.assign(r.t.size(), kNaN);
  r.upperMomentum = optional(f, "upper_momentum_x");
  if (r.upperMomentum.size() != r.t.size()) r.upperMomentum.assign(r.t.size(), kNaN);
  r.inertialNumber = optional(f, "inertial_number");
  if (r.inertialNumber.size() != r.t.size()) r.inertialNumber.assign(r.t.size(), kNaN);
  if (const std::optional<double> lx = f.numberAttribute("lx"); lx && *lx > 0 && std::isfinite(*lx))
    r.lx = *lx;
  return r;
}

}  // namespace liqcrit::validation
