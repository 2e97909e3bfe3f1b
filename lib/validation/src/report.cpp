#include "liqcrit/validation/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/io/json_writer.hpp"
#include "liqcrit/io/results_writer.hpp"
#include "liqcrit/io/run_writer.hpp"

namespace liqcrit::validation {

namespace {

std::string fmt(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string band(const Band& b) {
  return fmt(b.value) + " [" + fmt(b.lo) + ", " + fmt(b.hi) + "]";
}

void bandJson(io::JsonWriter& js, const char* k, const Band& b) {
  js.key(k).beginObject();
  js.key("value").value(b.value);
  js.key("lo").value(b.lo);
  js.key("hi").value(b.hi);
  js.endObject();
}

void quartilesJson(io::JsonWriter& js, const char* k, const Quartiles& qs) {
  js.key(k).beginObject();
  js.key("n").value(qs.n);
  js.key("q25").value(qs.q25);
  js.key("median").value(qs.median);
  js.key("q75").value(qs.q75);
  js.endObject();
}

void criterionJson(io::JsonWriter& js, const CriterionResult& r, bool leads, bool runs) {
  js.beginObject();
  js.key("name").value(r.name);
  js.key("episodes").value(r.episodes);
  bandJson(js, "recall", r.recall);
  bandJson(js, "precision", r.precision);
  bandJson(js, "false_alarms_per_second", r.falseAlarms);
  bandJson(js, "lift", r.lift);
  js.key("base_rate").value(r.baseRate);
  js.key("median_lead").value(r.medianLead);
  bandJson(js, "null_recall", r.nullRecall);
  bandJson(js, "null_lift", r.nullLift);
  js.key("skill").value(r.skill);
  js.key("recall_inertial").value(r.recallInertial);
  js.key("recall_quasi_static").value(r.recallQuasiStatic);
  if (runs) {
    js.key("run_bootstrap").beginObject();
    bandJson(js, "recall", r.runRecall);
    bandJson(js, "precision", r.runPrecision);
    bandJson(js, "lift", r.runLift);
    js.endObject();
  }
  if (leads) {
    bandJson(js, "recall_lead_at_least_one_record", r.recallWithLead);
    quartilesJson(js, "lead_quartiles", r.lead);
  }
  js.endObject();
}

void tractionsJson(io::JsonWriter& js, const ValidationResult& r) {
  js.key("tractions").beginObject();
  for (std::size_t q = 0; q < tractionNames().size(); ++q) {
    js.key(tractionNames()[q]).beginObject();
    quartilesJson(js, "at_events", r.tractionAtEvents[q]);
    quartilesJson(js, "all_frames", r.tractionAllFrames[q]);
    js.endObject();
  }
  js.endObject();
}

void eventJson(io::JsonWriter& js, const EventInfo& e, bool leads,
               const std::vector<std::string>& names) {
  js.beginObject();
  js.key("run").value(static_cast<long long>(e.run));
  js.key("onset").value(e.onset);
  js.key("duration").value(e.duration);
  js.key("kinetic_energy_ratio").value(e.keRatio);
  js.key("block_inertia").value(e.blockInertia);
  js.key("inertial_number").value(e.inertialNumber);
  if (e.inertialKnown())
    js.key("inertial").value(e.inertial);
  else
    js.key("inertial").value(kNaN);  // null: no kinetic energy
  if (std::isfinite(e.tractionTime)) {
    js.key("tractions").beginObject();
    js.key("frame_time").value(e.tractionTime);
    for (std::size_t q = 0; q < tractionNames().size(); ++q)
      js.key(tractionNames()[q]).value(e.tractions[q]);
    js.endObject();
  }
  js.key("explained_by").beginArray();
  for (std::size_t c = 0; c < names.size(); ++c)
    if (e.explained[c]) js.value(names[c]);
  js.endArray();
  if (leads) {  // s; null: not explained
    js.key("lead").beginObject();
    for (std::size_t c = 0; c < names.size(); ++c) js.key(names[c]).value(e.lead[c]);
    js.endObject();
  }
  js.endObject();
}

// A map null with p-values (phase, iaaft): one line, when computed.
void surrogateTable(std::FILE* out, const char* name, const SurrogateNullResult& ph) {
  if (ph.frames == 0) return;
  std::fprintf(out,
               "frames: %.0f; %s null (%d surrogates a frame): best surface over the best "
               "plane (mean, / sigma_n): real %.4g, surrogates %.4g; frames with p <= 0.05 "
               "%.4g (0.05 expected without structure), mean p %.4g; frames liquefied: plane "
               "%.4g, surface %.4g, surrogate surface %.4g",
               ph.frames, name, ph.shufflesPerFrame, ph.realExcess, ph.nullExcess, ph.shareP05,
               ph.meanP, ph.planeLiquefied, ph.realLiquefied, ph.nullLiquefied);
  if (std::string(name) == "iaaft")
    std::fprintf(out, "; surrogates collapsed into a shift of their map: %.0f", ph.collapsed);
  std::fprintf(out, "\n");
}

void surrogateJson(io::JsonWriter& js, const char* name, const SurrogateNullResult& ph) {
  if (ph.frames == 0) return;
  js.key(name).beginObject();
  js.key("frames").value(ph.frames);
  js.key("surrogates_per_frame").value(ph.shufflesPerFrame);
  js.key("surface_excess_real").value(ph.realExcess);
  js.key("surface_excess_surrogates").value(ph.nullExcess);
  js.key("plane_liquefied_share").value(ph.planeLiquefied);
  js.key("surface_liquefied_share").value(ph.realLiquefied);
  js.key("surrogate_surface_liquefied_share").value(ph.nullLiquefied);
  js.key("share_p_at_most_0_05").value(ph.shareP05);
  js.key("mean_p").value(ph.meanP);
  if (std::string(name) == "iaaft") js.key("collapsed_surrogates").value(ph.collapsed);
  js.endObject();
}

void leadTable(std::FILE* out, const ValidationResult& r) {
  std::fprintf(out, "%-8s %-24s %6s %9s %9s %9s   (lead times of the explained events, s)\n",
               "criterion", "recall, lead >= 1 record", "n", "lead 25%", "median", "75%");
  for (const CriterionResult& c : r.criteria)
    std::fprintf(out, "%-8s %-24s %6.0f %9s %9s %s\n", c.name.c_str(),
                 band(c.recallWithLead).c_str(), c.lead.n, fmt(c.lead.q25).c_str(),
                 fmt(c.lead.median).c_str(), fmt(c.lead.q75).c_str());
}

void runBootstrapTable(std::FILE* out, const ValidationResult& r) {
  std::fprintf(out, "%-8s %-24s %-24s %-24s   (95%% intervals resampling the %zu runs)\n",
               "criterion", "recall", "precision", "lift", r.runs.size());
  for (const CriterionResult& c : r.criteria)
    std::fprintf(out, "%-8s %-24s %-24s %s\n", c.name.c_str(), band(c.runRecall).c_str(),
                 band(c.runPrecision).c_str(), band(c.runLift).c_str());
}

void sensitivityTable(std::FILE* out, const ValidationResult& r) {
  std::fprintf(out,
               "sensitivity (one option changed at a time, the others as given; point values):\n"
               "%-12s %8s %6s | %-8s %9s %7s | %-8s %9s %s\n",
               "option", "value", "events", "plane", "base rate", "lift", "surface", "base rate",
               "lift");
  for (const SensitivityRow& s : r.sensitivity)
    std::fprintf(out, "%-12s %8g %6.0f | %-8s %9s %7s | %-8s %9s %s\n", s.parameter.c_str(),
                 s.value, s.events, fmt(s.plane.recall).c_str(), fmt(s.plane.baseRate).c_str(),
                 fmt(s.plane.lift).c_str(), fmt(s.surface.recall).c_str(),
                 fmt(s.surface.baseRate).c_str(), fmt(s.surface.lift).c_str());
}

void sensitivityJson(io::JsonWriter& js, const ValidationResult& r) {
  js.key("sensitivity").beginArray();
  for (const SensitivityRow& s : r.sensitivity) {
    js.beginObject();
    js.key("option").value(s.parameter);
    js.key("value").value(s.value);
    js.key("events").value(s.events);
    for (const auto& [k, h] :
         {std::make_pair("planar", s.plane), std::make_pair("surface", s.surface)}) {
      js.key(k).beginObject();
      js.key("recall").value(h.recall);
      js.key("base_rate").value(h.baseRate);
      js.key("lift").value(h.lift);
      js.endObject();
    }
    js.endObject();
  }
  js.endArray();
}

void rocTable(std::FILE* out, const RocResult& roc, const ValidationOptions& o) {
  std::fprintf(out,
               "ROC: threshold swept %g to %g sigma_n (step %g); partial area under recall "
               "against base rate, base rate 0 to %g:",
               roc.levels.front(), roc.levels.back(), o.rocOptions.levelStep,
               o.rocOptions.maxBaseRate);
  for (const RocCurve& c : roc.curves)
    std::fprintf(out, " %s %s", c.name.c_str(), fmt(c.partialArea).c_str());
  std::fprintf(out,
               "\nequal alarm rate: surface recall %s at base rate %s; plane recall at that base "
               "rate %s; surface - plane %s\n",
               fmt(roc.surfaceRecall).c_str(), fmt(roc.surfaceBaseRate).c_str(),
               fmt(roc.planeRecallAtSurfaceBaseRate).c_str(), band(roc.difference).c_str());
}

void rocJson(io::JsonWriter& js, const RocResult& roc, const ValidationOptions& o) {
  js.key("roc").beginObject();
  js.key("levels").beginArray();
  for (double l : roc.levels) js.value(l);
  js.endArray();
  js.key("max_base_rate").value(o.rocOptions.maxBaseRate);
  js.key("curves").beginArray();
  for (const RocCurve& c : roc.curves) {
    js.beginObject();
    js.key("name").value(c.name);
    js.key("recall").beginArray();
    for (double v : c.recall) js.value(v);
    js.endArray();
    js.key("base_rate").beginArray();
    for (double v : c.baseRate) js.value(v);
    js.endArray();
    js.key("partial_area").value(c.partialArea);
    js.endObject();
  }
  js.endArray();
  js.key("surface_recall").value(roc.surfaceRecall);
  js.key("surface_base_rate").value(roc.surfaceBaseRate);
  js.key("plane_recall_at_surface_base_rate").value(roc.planeRecallAtSurfaceBaseRate);
  bandJson(js, "surface_minus_plane", roc.difference);
  js.endObject();
}

// How an event is called inertial: by the upper block's momentum where the runs carry it,
// else by the kinetic-energy ratio (runs written before upper_momentum_x).
std::string inertiaRule(const ValidationResult& r, const ValidationOptions& o) {
  char b[200];
  if (r.eventsWithMomentum == r.eventsWithKe)
    std::snprintf(b, sizeof b, "|dP/dt| / (sigma_n L) >= %g across the onset", o.inertiaThreshold);
  else if (r.eventsWithMomentum == 0)
    std::snprintf(b, sizeof b, "KE > %g x median; no upper_momentum_x", o.inertialRatio);
  else
    std::snprintf(b, sizeof b,
                  "|dP/dt| / (sigma_n L) >= %g; KE > %g x median for %zu events "
                  "without upper_momentum_x",
                  o.inertiaThreshold, o.inertialRatio, r.eventsWithKe - r.eventsWithMomentum);
  return b;
}

// The inertia's distributions and the recall split by the inertial flag (when some event's
// inertia is known).
void inertiaTable(std::FILE* out, const ValidationResult& r) {
  const auto q = [](const Quartiles& a) {
    char b[96];
    std::snprintf(b, sizeof b, "%.3g [%.3g, %.3g] (n = %.0f)", a.median, a.q25, a.q75, a.n);
    return std::string(b);
  };
  if (r.blockInertiaAllRecords.n > 0)
    std::fprintf(out,
                 "inertia |dP/dt| / (sigma_n L), median [25%%, 75%%]: at the events %s; over "
                 "every record %s\n",
                 q(r.blockInertiaAtEvents).c_str(), q(r.blockInertiaAllRecords).c_str());
  if (r.inertialNumberAllRecords.n > 0)
    std::fprintf(out,
                 "inertial number, median [25%%, 75%%]: at the events %s; over every record %s\n",
                 q(r.inertialNumberAtEvents).c_str(), q(r.inertialNumberAllRecords).c_str());
  if (r.eventsWithKe == 0) return;
  std::fprintf(out, "recall by inertia (%zu inertial, %zu quasi-static events):", r.inertialEvents,
               r.eventsWithKe - r.inertialEvents);
  for (const CriterionResult& c : r.criteria)
    std::fprintf(out, " %s %s | %s;", c.name.c_str(), fmt(c.recallInertial).c_str(),
                 fmt(c.recallQuasiStatic).c_str());
  std::fprintf(out, "\n");
}

// The inertial count: "-" when no event has kinetic energy, "n (of m events with KE)" when
// only some have.
std::string inertialCount(const ValidationResult& r) {
  if (r.eventsWithKe == r.events.size()) return std::to_string(r.inertialEvents);
  if (r.eventsWithKe == 0) return "-";
  return std::to_string(r.inertialEvents) + " (of " + std::to_string(r.eventsWithKe) +
         " events with KE)";
}

}  // namespace

// The names of the criteria `r` scored, in its order (scoredNames of its runs).
std::vector<std::string> criterionNames(const ValidationResult& r) {
  std::vector<std::string> names;
  for (const CriterionResult& c : r.criteria) names.push_back(c.name);
  return names;
}

void writeTable(std::FILE* out, const ValidationResult& r, const ValidationOptions& o) {
  const std::string dryNote = r.dryRuns == 0 ? ""
                              : r.dryRuns == r.runs.size()
                                  ? " (all without fluid: P = 0, the dry control)"
                                  : " (" + std::to_string(r.dryRuns) + " without fluid)";
  std::fprintf(out,
               "%zu runs%s, %.4g s of shear, %zu events (mu_a < %g), %s inertial (%s); window "
               "%g s; tolerance %g; 95%% intervals from %d block-bootstrap "
               "replicates (blocks of %g s); null: %s (%d draws); coarse-graining: %s\n",
               r.runs.size(), dryNote.c_str(), r.seconds, r.events.size(), o.muThreshold,
               inertialCount(r).c_str(), inertiaRule(r, o).c_str(), o.window, o.tolerance, o.boot,
               o.block, o.null.c_str(), o.nullDraws, r.coarseGrain.describe().c_str());
  if (r.criterionInterval > 0)
    std::fprintf(out, "criteria known every %.4g s (%s)\n", r.criterionInterval,
                 r.runsCriteriaFromMaps == 0
                     ? "in-run series, every record"
                     : (std::to_string(r.runsCriteriaFromMaps) + " of " +
                        std::to_string(r.runs.size() - r.dryRuns) +
                        " runs from their pressure frames, held until the next frame")
                           .c_str());
  if (o.decluster > 0)
    std::fprintf(out, "events declustered: onsets fewer than %g s after the previous merged\n",
                 o.decluster);
  std::fprintf(out,
               "layer: events per second %s; share of time with max P >= sigma_n %s; largest "
               "<P> / sigma_n %s, share of time with <P> >= sigma_n %s\n",
               band(r.eventsPerSecond).c_str(), band(r.maxAboveShare).c_str(),
               fmt(r.largestMeanOverSigmaN, 4).c_str(), fmt(r.shareMeanAbove).c_str());
  inertiaTable(out, r);
  std::fprintf(out, "%-15s %8s %-24s %-24s %-24s %9s %9s %-24s %-24s %7s\n", "criterion",
               "episodes", "recall", "precision", "false alarms / s", "base rate", "lead (s)",
               "lift", "null recall", "skill");
  for (const CriterionResult& c : r.criteria)
    std::fprintf(out, "%-15s %8.0f %-24s %-24s %-24s %9s %9s %-24s %-24s %7s\n", c.name.c_str(),
                 c.episodes, band(c.recall).c_str(), band(c.precision).c_str(),
                 band(c.falseAlarms).c_str(), fmt(c.baseRate).c_str(), fmt(c.medianLead).c_str(),
                 band(c.lift).c_str(), band(c.nullRecall).c_str(), fmt(c.skill).c_str());
  if (r.runBootstrap) runBootstrapTable(out, r);
  if (r.leads) leadTable(out, r);
  const RowShuffleResult& fn = r.rowShuffle;
  if (fn.frames > 0)
    std::fprintf(out,
                 "frames: %.0f; best surface over the best plane (mean, / sigma_n): real %.4g, "
                 "row-shuffled %.4g (%d shuffles a frame); frames liquefied: plane %.4g, "
                 "surface %.4g, row-shuffled surface %.4g\n",
                 fn.frames, fn.realExcess, fn.nullExcess, fn.shufflesPerFrame, fn.planeLiquefied,
                 fn.realLiquefied, fn.nullLiquefied);
  surrogateTable(out, "phase", r.phaseNull);
  surrogateTable(out, "iaaft", r.iaaftNull);
  if (r.roc.computed()) rocTable(out, r.roc, o);
  if (!r.sensitivity.empty()) sensitivityTable(out, r);
  if (!r.haveTractions()) return;
  std::fprintf(out,
               "tractions over sigma_n across the frame's best plane and surface, median [25%%, "
               "75%%]: at the last frame before each event (%.0f events) | over every frame "
               "(%.0f frames)\n",
               r.tractionAtEvents[0].n, r.tractionAllFrames[0].n);
  for (std::size_t q = 0; q < tractionNames().size(); ++q) {
    const Quartiles &a = r.tractionAtEvents[q], &b = r.tractionAllFrames[q];
    std::fprintf(out, "  %-24s %s [%s, %s] | %s [%s, %s]\n", tractionNames()[q].c_str(),
                 fmt(a.median).c_str(), fmt(a.q25).c_str(), fmt(a.q75).c_str(),
                 fmt(b.median).c_str(), fmt(b.q25).c_str(), fmt(b.q75).c_str());
  }
}

void writeControlsTable(std::FILE* out, const ValidationResult& controls,
                        const ValidationOptions& o) {
  std::fprintf(out,
               "controls: the runs without fluid (P = 0), scored apart so that every score above "
               "has one denominator\n");
  writeTable(out, controls, o);
}

void writeJson(std::ostream& os, const ValidationResult& r, const ValidationOptions& o,
               const ValidationResult* controls) {
  io::JsonWriter js(os);
  js.beginObject();
  js.key("liqcrit_schema").value("validation");
  js.key("liqcrit_schema_version").value(1);
  js.key("runs").beginArray();
  for (const std::string& p : r.runs) js.value(p);
  js.endArray();
  js.key("mu_threshold").value(o.muThreshold);
  js.key("window").value(o.window);
  js.key("tolerance").value(o.tolerance);
  js.key("coarse_grain").beginObject();  // as analyze --json states it
  js.key("method").value(r.coarseGrain.method());
  js.key("length");
  if (r.coarseGrain.kind == CoarseGrain::Kind::kLength)
    js.value(r.coarseGrain.length);
  else
    js.null();
  js.key("description").value(r.coarseGrain.describe());
  js.endObject();
  js.key("criterion_interval").value(r.criterionInterval);
  js.key("inertia_threshold").value(o.inertiaThreshold);
  quartilesJson(js, "block_inertia_at_events", r.blockInertiaAtEvents);
  quartilesJson(js, "block_inertia_all_records", r.blockInertiaAllRecords);
  quartilesJson(js, "inertial_number_at_events", r.inertialNumberAtEvents);
  quartilesJson(js, "inertial_number_all_records", r.inertialNumberAllRecords);
  js.key("runs_criteria_from_maps").value(static_cast<long long>(r.runsCriteriaFromMaps));
  js.key("null").value(o.null);
  if (o.decluster > 0) js.key("decluster").value(o.decluster);
  js.key("seconds").value(r.seconds);
  bandJson(js, "events_per_second", r.eventsPerSecond);
  bandJson(js, "share_max_p_above_sigma_n", r.maxAboveShare);
  js.key("largest_mean_p_over_sigma_n").value(r.largestMeanOverSigmaN);
  js.key("share_mean_p_above_sigma_n").value(r.shareMeanAbove);
  if (r.eventsWithKe == 0 && !r.events.empty())
    js.key("inertial_events").value(kNaN);  // null: no kinetic_energy
  else
    js.key("inertial_events").value(static_cast<long long>(r.inertialEvents));
  if (r.eventsWithKe != r.events.size())
    js.key("events_with_kinetic_energy").value(static_cast<long long>(r.eventsWithKe));
  js.key("criteria").beginArray();
  for (const CriterionResult& c : r.criteria) criterionJson(js, c, r.leads, r.runBootstrap);
  js.endArray();
  const RowShuffleResult& fn = r.rowShuffle;
  if (fn.frames > 0) {
    js.key("shuffle_rows").beginObject();
    js.key("frames").value(fn.frames);
    js.key("shuffles_per_frame").value(fn.shufflesPerFrame);
    js.key("surface_excess_real").value(fn.realExcess);
    js.key("surface_excess_shuffled").value(fn.nullExcess);
    js.key("plane_liquefied_share").value(fn.planeLiquefied);
    js.key("surface_liquefied_share").value(fn.realLiquefied);
    js.key("shuffled_surface_liquefied_share").value(fn.nullLiquefied);
    js.endObject();
  }
  surrogateJson(js, "phase", r.phaseNull);
  surrogateJson(js, "iaaft", r.iaaftNull);
  if (r.roc.computed()) rocJson(js, r.roc, o);
  if (!r.sensitivity.empty()) sensitivityJson(js, r);
  if (r.haveTractions()) tractionsJson(js, r);
  js.key("events").beginArray();
  for (const EventInfo& e : r.events) eventJson(js, e, r.leads, criterionNames(r));
  js.endArray();
  if (controls) {
    js.key("controls").beginObject();
    js.key("runs").beginArray();
    for (const std::string& p : controls->runs) js.value(p);
    js.endArray();
    js.key("seconds").value(controls->seconds);
    bandJson(js, "events_per_second", controls->eventsPerSecond);
    js.key("criteria").beginArray();
    for (const CriterionResult& c : controls->criteria)
      criterionJson(js, c, controls->leads, controls->runBootstrap);
    js.endArray();
    js.key("events").beginArray();
    for (const EventInfo& e : controls->events)
      eventJson(js, e, controls->leads, criterionNames(*controls));
    js.endArray();
    js.endObject();
  }
  js.endObject();
  os << "\n";
}

namespace {

io::VariableSpec spec(const std::string& name, const std::string& dim, io::VarType type,
                      const std::string& units, const std::string& longName) {
  io::VariableSpec v;
  v.name = name;
  v.dims = {dim};
  v.type = type;
  v.units = units;
  v.longName = longName;
  return v;
}

// The per-criterion variables: name, long name and the value of one criterion's result.
struct CriterionGetter {
  const char* name;
  const char* longName;
  double (*get)(const CriterionResult&);
};
const std::vector<CriterionGetter>& criterionGetters() {
  // clang-format off
  static const std::vector<CriterionGetter> cols = {
    {"episodes", "episodes", [](const CriterionResult& r) { return r.episodes; }},
    {"recall", "recall", [](const CriterionResult& r) { return r.recall.value; }},
    {"recall_lo", "recall, 2.5%", [](const CriterionResult& r) { return r.recall.lo; }},
    {"recall_hi", "recall, 97.5%", [](const CriterionResult& r) { return r.recall.hi; }},
    {"precision", "precision", [](const CriterionResult& r) { return r.precision.value; }},
    {"precision_lo", "precision, 2.5%", [](const CriterionResult& r) { return r.precision.lo; }},
    {"precision_hi", "precision, 97.5%", [](const CriterionResult& r) { return r.precision.hi; }},
    {"false_alarms_per_second", "false alarms / s",
     [](const CriterionResult& r) { return r.falseAlarms.value; }},
    {"lift", "recall / base rate", [](const CriterionResult& r) { return r.lift.value; }},
    {"lift_lo", "lift, 2.5%", [](const CriterionResult& r) { return r.lift.lo; }},
    {"lift_hi", "lift, 97.5%", [](const CriterionResult& r) { return r.lift.hi; }},
    {"base_rate", "share of time in an alarm window",
     [](const CriterionResult& r) { return r.baseRate; }},
    {"median_lead", "median lead time (s)", [](const CriterionResult& r) { return r.medianLead; }},
    {"null_recall", "mean recall of the null model",
     [](const CriterionResult& r) { return r.nullRecall.value; }},
    {"null_recall_lo", "null recall, 2.5%", [](const CriterionResult& r) { return r.nullRecall.lo; }},
    {"null_recall_hi", "null recall, 97.5%",
     [](const CriterionResult& r) { return r.nullRecall.hi; }},
    {"skill", "recall - null recall", [](const CriterionResult& r) { return r.skill; }},
    {"recall_inertial", "recall over the inertial events",
     [](const CriterionResult& r) { return r.recallInertial; }},
    {"recall_quasi_static", "recall over the quasi-static events",
     [](const CriterionResult& r) { return r.recallQuasiStatic; }},
  };
  // clang-format on
  return cols;
}

template <class Get>
Column eventColumn(const ValidationResult& r, std::string name, std::string units,
                   std::string longName, Column::Type type, Get get) {
  Column c{std::move(name), std::move(longName), std::move(units), type, {}};
  for (const EventInfo& e : r.events) c.values.push_back(get(e));
  return c;
}

// The ROC over a `level` dimension (roc.hpp): the levels, each criterion's curve and partial
// area; the matched comparison as global attributes.
void defineRoc(io::RunWriter& w, const RocResult& roc) {
  w.addDimension("level", roc.levels.size());
  w.addVariable(spec("roc_level", "level", io::VarType::kDouble, "1",
                     "alarm level: peak >= level sigma_n (within round-off)"));
  io::VariableSpec v = spec("roc_recall", "criterion", io::VarType::kDouble, "1", "recall");
  v.dims = {"criterion", "level"};
  w.addVariable(v);
  v.name = "roc_base_rate", v.longName = "share of time in an alarm window";
  w.addVariable(v);
  w.addVariable(spec("roc_partial_area", "criterion", io::VarType::kDouble, "1",
                     "area under recall against base rate, base rate 0 to max_base_rate"));
  w.setAttribute("roc_surface_recall", roc.surfaceRecall);
  w.setAttribute("roc_surface_base_rate", roc.surfaceBaseRate);
  w.setAttribute("roc_plane_recall_at_surface_base_rate", roc.planeRecallAtSurfaceBaseRate);
  w.setAttribute("roc_surface_minus_plane", roc.difference.value);
  w.setAttribute("roc_surface_minus_plane_lo", roc.difference.lo);
  w.setAttribute("roc_surface_minus_plane_hi", roc.difference.hi);
}

// A map null's means over frames as global attributes NAME_* (JSON NAME), when computed.
void surrogateAttributes(io::RunWriter& w, const std::string& name, const SurrogateNullResult& ph) {
  if (ph.frames == 0) return;
  w.setAttribute(name + "_frames", ph.frames);
  w.setAttribute(name + "_surrogates_per_frame", static_cast<double>(ph.shufflesPerFrame));
  w.setAttribute(name + "_surface_excess_real", ph.realExcess);
  w.setAttribute(name + "_surface_excess_surrogates", ph.nullExcess);
  w.setAttribute(name + "_surface_liquefied_share", ph.realLiquefied);
  w.setAttribute(name + "_surrogate_surface_liquefied_share", ph.nullLiquefied);
  w.setAttribute(name + "_share_p_at_most_0_05", ph.shareP05);
  w.setAttribute(name + "_mean_p", ph.meanP);
  if (name == "iaaft") w.setAttribute("iaaft_collapsed_surrogates", ph.collapsed);
}

void writeRoc(io::RunWriter& w, const RocResult& roc) {
  w.write("roc_level", roc.levels);
  std::vector<double> recall, base, area;
  for (const RocCurve& c : roc.curves) {
    recall.insert(recall.end(), c.recall.begin(), c.recall.end());
    base.insert(base.end(), c.baseRate.begin(), c.baseRate.end());
    area.push_back(c.partialArea);
  }
  w.write("roc_recall", recall);
  w.write("roc_base_rate", base);
  w.write("roc_partial_area", area);
}

constexpr long long kFlagFill = -127;  // NC_FILL_BYTE
bool hasNaN(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); });
}
std::vector<double> filled(std::vector<double> v) {
  for (double& x : v)
    if (std::isnan(x)) x = static_cast<double>(kFlagFill);
  return v;
}

io::VarType varType(Column::Type t) {
  if (t == Column::Type::kInt) return io::VarType::kInt;
  if (t == Column::Type::kFlag) return io::VarType::kByte;
  return io::VarType::kDouble;
}

}  // namespace

std::vector<Column> criterionColumns(const ValidationResult& r) {
  std::vector<Column> out;
  for (const CriterionGetter& g : criterionGetters()) {
    Column c{g.name, g.longName, "1", Column::Type::kDouble, {}};
    for (const CriterionResult& cr : r.criteria) c.values.push_back(g.get(cr));
    out.push_back(std::move(c));
  }
  if (!r.leads) return out;
  // clang-format off
  static const std::vector<CriterionGetter> leadCols = {
    {"recall_lead", "recall with a lead of at least one record",
     [](const CriterionResult& c) { return c.recallWithLead.value; }},
    {"recall_lead_lo", "recall with a lead, 2.5%",
     [](const CriterionResult& c) { return c.recallWithLead.lo; }},
    {"recall_lead_hi", "recall with a lead, 97.5%",
     [](const CriterionResult& c) { return c.recallWithLead.hi; }},
    {"lead_q25", "lead time, 25% (s)", [](const CriterionResult& c) { return c.lead.q25; }},
    {"lead_q75", "lead time, 75% (s)", [](const CriterionResult& c) { return c.lead.q75; }},
  };
  // clang-format on
  for (const CriterionGetter& g : leadCols) {
    Column c{g.name, g.longName, "1", Column::Type::kDouble, {}};
    for (const CriterionResult& cr : r.criteria) c.values.push_back(g.get(cr));
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Column> eventColumns(const ValidationResult& r) {
  using T = Column::Type;
  std::vector<Column> out;
  out.push_back(eventColumn(r, "event_run", "", "index of the run", T::kInt,
                            [](const EventInfo& e) { return static_cast<double>(e.run); }));
  out.push_back(eventColumn(r, "event_onset", "s", "onset (shear time)", T::kDouble,
                            [](const EventInfo& e) { return e.onset; }));
  out.push_back(eventColumn(r, "event_duration", "s", "duration", T::kDouble,
                            [](const EventInfo& e) { return e.duration; }));
  out.push_back(eventColumn(r, "event_kinetic_energy_ratio", "1",
                            "kinetic energy at onset / the run's median", T::kDouble,
                            [](const EventInfo& e) { return e.keRatio; }));
  out.push_back(eventColumn(r, "event_block_inertia", "1",
                            "upper block's momentum rate across the onset / (sigma_n L)",
                            T::kDouble, [](const EventInfo& e) { return e.blockInertia; }));
  out.push_back(eventColumn(r, "event_inertial_number", "1", "bulk inertial number at the onset",
                            T::kDouble, [](const EventInfo& e) { return e.inertialNumber; }));
  out.push_back(
      eventColumn(r, "event_inertial", "", "1: inertial", T::kFlag, [](const EventInfo& e) {
        return !e.inertialKnown() ? kNaN : e.inertial ? 1.0 : 0.0;
      }));
  const std::vector<std::string> names = criterionNames(r);
  for (std::size_t c = 0; c < names.size(); ++c)
    out.push_back(eventColumn(r, "event_explained_" + names[c], "", "1: explained by " + names[c],
                              T::kFlag,
                              [c](const EventInfo& e) { return e.explained[c] ? 1.0 : 0.0; }));
  for (std::size_t c = 0; r.leads && c < names.size(); ++c)
    out.push_back(eventColumn(r, "event_lead_" + names[c], "s",
                              "lead time of " + names[c] + " (NaN: not explained)", T::kDouble,
                              [c](const EventInfo& e) { return e.lead[c]; }));
  out.push_back(eventColumn(r, "event_traction_time", "s",
                            "time of the last frame before the onset (tractions)", T::kDouble,
                            [](const EventInfo& e) { return e.tractionTime; }));
  for (std::size_t q = 0; q < tractionNames().size(); ++q)
    out.push_back(
        eventColumn(r, "event_" + tractionNames()[q], "1",
                    tractionNames()[q] + " over sigma_n at the last frame before the onset",
                    T::kDouble, [q](const EventInfo& e) { return e.tractions[q]; }));
  return out;
}

void writeNetcdf(const std::string& path, const ValidationResult& r, const ValidationOptions& o) {
  const std::string tmp = path + ".partial";
  {
    io::RunWriter w(tmp, "validation");
    w.addDimension("criterion", r.criteria.size());
    w.addDimension("event", std::max<std::size_t>(1, r.events.size()));
    if (r.roc.computed()) defineRoc(w, r.roc);
    w.addVariable(spec("criterion", "criterion", io::VarType::kString, "", "criterion name"));
    const std::vector<Column> perCriterion = criterionColumns(r), perEvent = eventColumns(r);
    for (const Column& c : perCriterion)
      w.addVariable(spec(c.name, "criterion", varType(c.type), c.units, c.longName));
    for (const Column& c : perEvent) {
      io::VariableSpec v = spec(c.name, "event", varType(c.type), c.units, c.longName);
      // A flag that is missing for some event (event_inertial without kinetic energy): NaN
      // is written as the byte fill value -127, declared as _FillValue.
      if (c.type == Column::Type::kFlag && !r.events.empty() && hasNaN(c.values))
        v.integerFill = kFlagFill;
      w.addVariable(v);
    }
    std::string runs;
    for (const std::string& p : r.runs) runs += (runs.empty() ? "" : " ") + p;
    w.setAttribute("runs", runs);
    w.setAttribute("mu_threshold", o.muThreshold);
    w.setAttribute("window", o.window);
    w.setAttribute("null", o.null);
    io::setCoarseGrainAttributes(w, "coarse_grain", r.coarseGrain);
    w.setAttribute("criterion_interval", r.criterionInterval);
    w.setAttribute("inertia_threshold", o.inertiaThreshold);
    w.setAttribute("runs_criteria_from_maps", static_cast<long long>(r.runsCriteriaFromMaps));
    if (o.decluster > 0) w.setAttribute("decluster", o.decluster);
    surrogateAttributes(w, "phase", r.phaseNull);
    surrogateAttributes(w, "iaaft", r.iaaftNull);
    for (std::size_t c = 0; c < r.criteria.size(); ++c)
      w.writeText("criterion", c, r.criteria[c].name);
    for (const Column& c : perCriterion) w.write(c.name, c.values);
    if (r.roc.computed()) writeRoc(w, r.roc);
    // A run without events still has an event dimension of length 1 (netCDF-4 needs no empty
    // fixed dimension): one missing value.
    for (const Column& c : perEvent)
      w.write(c.name, c.values.empty() ? std::vector<double>{kNaN}
                      : c.type == Column::Type::kFlag && hasNaN(c.values) ? filled(c.values)
                                                                          : c.values);
    w.close();
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError("--out " + path + ": cannot replace (" + ec.message() + ")");
}

}  // namespace liqcrit::validation
