#include "liqcrit/validation/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "liqcrit/error.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/validation/events.hpp"
#include "liqcrit/validation/scores.hpp"

namespace liqcrit::validation {

namespace {

std::vector<std::string> nullModels(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string m; std::getline(ss, m, ',');) out.push_back(m);
  return out;
}

// The upper block's momentum rate across record k, over sigma_n L: a central difference over
// w records each side (at least one; one-sided at the ends). NaN without the momentum (a series of
// another length: a RunSeries built by hand) or lx.
double blockInertiaAt(const RunSeries& r, std::size_t k, std::size_t w) {
  const std::size_t n = r.records();
  w = std::max<std::size_t>(1, w);
  const std::size_t a = k > w ? k - w : 0, b = std::min(n - 1, k + w);
  if (b <= a || !std::isfinite(r.lx) || r.upperMomentum.size() != n) return kNaN;
  const double rate = (r.upperMomentum[b] - r.upperMomentum[a]) / (r.t[b] - r.t[a]);
  return rate / (r.sigmaN * r.lx);
}

// Every event of every run, with its kinetic-energy ratio and the tractions of the last frame
// before its onset; the criteria fill `explained` and `lead` later.
std::vector<EventInfo> describeEvents(const std::vector<RunSeries>& rs,
                                      const std::vector<std::vector<Interval>>& events,
                                      const ValidationOptions& o) {
  std::vector<EventInfo> info;
  const std::size_t nc = scoredNames(rs).size(), nq = tractionNames().size();
  for (std::size_t r = 0; r < rs.size(); ++r) {
    const double median = quantileOf(rs[r].ke, 0.5);
    for (const Interval& e : events[r]) {
      EventInfo ev;
      ev.run = r;
      ev.onset = rs[r].t[e.begin];
      ev.duration = static_cast<double>(e.end - e.begin) * rs[r].dt;
      // The largest kinetic energy in the window before the onset (bursts precede the drops).
      const std::size_t w = recordsOf(o.window, rs[r].dt);
      double keMax = rs[r].ke[e.begin];
      for (std::size_t k = e.begin > w ? e.begin - w : 0; k <= e.begin; ++k)
        keMax = std::max(keMax, rs[r].ke[k]);
      ev.keRatio = median > 0 ? keMax / median : kNaN;
      ev.blockInertia = blockInertiaAt(rs[r], e.begin, w);
      ev.inertialNumber =
          rs[r].inertialNumber.size() == rs[r].records() ? rs[r].inertialNumber[e.begin] : kNaN;
      ev.inertial = std::isfinite(ev.blockInertia) ? std::abs(ev.blockInertia) >= o.inertiaThreshold
                                                   : ev.keRatio > o.inertialRatio;
      ev.explained.assign(nc, 0);
      ev.lead.assign(nc, kNaN);
      ev.tractions.assign(nq, kNaN);
      const std::vector<double>& ft = rs[r].frameTime;
      for (std::size_t f = 1; f < ft.size() && ft[f] <= ev.onset + 1e-12; ++f) {
        ev.tractionTime = ft[f];
        for (std::size_t q = 0; q < nq; ++q) ev.tractions[q] = rs[r].tractions[q][f];
      }
      info.push_back(std::move(ev));
    }
  }
  return info;
}

// The layer's statements with block-bootstrap intervals: events per second and the share of
// time with max P >= sigma_n; the largest <P> / sigma_n and the share of time <P> >= sigma_n.
void layerStatements(const std::vector<RunSeries>& rs,
                     const std::vector<std::vector<Interval>>& events, const ValidationOptions& o,
                     Rng& rng, ValidationResult& out) {
  struct Unit {
    double seconds = 0, events = 0, maxAbove = 0, records = 0;
  };
  std::vector<Unit> units;
  double maxMean = -std::numeric_limits<double>::infinity(), meanAbove = 0, fluidRecords = 0;
  for (std::size_t r = 0; r < rs.size(); ++r) {
    const std::size_t blockRecords = blockRecordsOf(o.block, rs[r].dt);
    const std::size_t n = rs[r].records();
    const std::size_t first = units.size();
    for (std::size_t b = 0; b * blockRecords < n; ++b) units.emplace_back();
    for (std::size_t k = 0; k < n; ++k) {
      Unit& u = units[first + k / blockRecords];
      u.seconds += rs[r].dt;
      if (rs[r].pMax.size() == n) {
        u.records += 1;
        u.maxAbove += rs[r].pMax[k] >= rs[r].sigmaN;
      }
      if (rs[r].pMean.size() == n) {
        maxMean = std::max(maxMean, rs[r].pMean[k] / rs[r].sigmaN);
        meanAbove += rs[r].pMean[k] >= rs[r].sigmaN;
        fluidRecords += 1;
      }
    }
    for (const Interval& e : events[r]) units[first + e.begin / blockRecords].events += 1;
  }
  auto scores = [&](const std::vector<std::size_t>* pick) {
    Unit sum;
    const std::size_t n = pick ? pick->size() : units.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Unit& u = units[pick ? (*pick)[k] : k];
      sum.seconds += u.seconds, sum.events += u.events, sum.maxAbove += u.maxAbove;
      sum.records += u.records;
    }
    return std::make_pair(sum.seconds > 0 ? sum.events / sum.seconds : kNaN,
                          sum.records > 0 ? sum.maxAbove / sum.records : kNaN);
  };
  const auto point = scores(nullptr);
  std::vector<double> a, b;
  std::vector<std::size_t> pick(units.size());
  for (int k = 0; k < o.boot; ++k) {
    for (std::size_t& p : pick) p = rng.below(units.size());
    const auto s = scores(&pick);
    a.push_back(s.first), b.push_back(s.second);
  }
  out.eventsPerSecond = bandOf(point.first, a);
  out.maxAboveShare = bandOf(point.second, b);
  out.largestMeanOverSigmaN = fluidRecords > 0 ? maxMean : kNaN;  // no p_mean: missing
  out.shareMeanAbove = fluidRecords > 0 ? meanAbove / fluidRecords : kNaN;
}

// The time-shift null of criterion c: each run's episode series shifted circularly by a random
// offset of at least one block against its events.
void timeShiftNull(const std::vector<RunSeries>& rs,
                   const std::vector<std::vector<Interval>>& events, std::size_t c,
                   const ValidationOptions& o, Rng& rng, CriterionResult& res) {
  std::vector<double> nr, nl;
  for (int d = 0; d < o.nullDraws; ++d) {
    Counts sum;
    for (std::size_t r = 0; r < rs.size(); ++r) {
      const std::size_t n = rs[r].records();
      const std::size_t minShift = blockRecordsOf(o.block, rs[r].dt);
      const std::size_t span = n > 2 * minShift ? n - 2 * minShift : 1;
      const std::size_t shift = (minShift + rng.below(span)) % n;
      std::vector<char> on(n);
      for (std::size_t k = 0; k < n; ++k) on[(k + shift) % n] = rs[r].liquefied[c][k];
      for (const Counts& u : scoreRun(rs[r].dt, events[r], on, recordsOf(o.window, rs[r].dt), n))
        sum.add(u);
    }
    const Scores ns = scoresOf(sum);
    nr.push_back(ns.recall), nl.push_back(ns.lift);
  }
  auto meanOf = [](const std::vector<double>& v) {
    double m = 0, count = 0;
    for (double x : v)
      if (std::isfinite(x)) m += x, count += 1;
    return count > 0 ? m / count : kNaN;
  };
  res.nullRecall = {meanOf(nr), quantileOf(nr, 0.025), quantileOf(nr, 0.975)};
  res.nullLift = {meanOf(nl), quantileOf(nl, 0.025), quantileOf(nl, 0.975)};
  res.skill = res.recall.value - res.nullRecall.value;
}

// The run (cluster) bootstrap: whole runs resampled with replacement, their summed counts
// scored. `perRun`: each run's counts.
void runBootstrap(const std::vector<Counts>& perRun, const Scores& point, int boot, Rng& rng,
                  CriterionResult& res) {
  std::vector<double> rec, pre, lift;
  for (int b = 0; b < boot; ++b) {
    Counts sum;
    for (std::size_t u = 0; u < perRun.size(); ++u) sum.add(perRun[rng.below(perRun.size())]);
    const Scores bs = scoresOf(sum);
    rec.push_back(bs.recall), pre.push_back(bs.precision), lift.push_back(bs.lift);
  }
  res.runRecall = bandOf(point.recall, rec);
  res.runPrecision = bandOf(point.precision, pre);
  res.runLift = bandOf(point.lift, lift);
}

// Criterion c's scores over every run, with block-bootstrap intervals (and run-bootstrap ones
// from `runRng` when given); fills the events' explained flags and lead times.
CriterionResult scoreCriterion(const std::vector<RunSeries>& rs,
                               const std::vector<std::vector<Interval>>& events, std::size_t c,
                               const std::string& name, const ValidationOptions& o, Rng& rng,
                               Rng* runRng, std::vector<EventInfo>& info) {
  CriterionResult res;
  res.name = name;
  std::vector<Counts> units, perRun(rs.size());
  std::vector<double> leads;
  std::size_t eventBase = 0;
  for (std::size_t r = 0; r < rs.size(); ++r) {
    std::vector<char> explained(events[r].size());
    std::vector<double> lead(events[r].size());
    const std::vector<Counts> blocks =
        scoreRun(rs[r].dt, events[r], rs[r].liquefied[c], recordsOf(o.window, rs[r].dt),
                 blockRecordsOf(o.block, rs[r].dt), &explained, &lead);
    for (std::size_t v = 0; v < events[r].size(); ++v) {
      info[eventBase + v].explained[c] = explained[v];
      info[eventBase + v].lead[c] = lead[v];
      leads.push_back(lead[v]);
    }
    eventBase += events[r].size();
    units.insert(units.end(), blocks.begin(), blocks.end());
    for (const Counts& b : blocks) perRun[r].add(b);
  }
  Counts total;
  for (const Counts& u : units) total.add(u);
  const Scores s = scoresOf(total);
  res.episodes = total.episodes;
  res.baseRate = s.baseRate;
  res.medianLead = quantileOf(leads, 0.5);
  res.lead = quartilesOf(leads);
  std::vector<double> rec, pre, fa, lift, recLead;
  for (int b = 0; b < o.boot; ++b) {
    Counts sum;
    for (std::size_t u = 0; u < units.size(); ++u) sum.add(units[rng.below(units.size())]);
    const Scores bs = scoresOf(sum);
    rec.push_back(bs.recall), pre.push_back(bs.precision);
    fa.push_back(bs.falseAlarmsPerSecond), lift.push_back(bs.lift);
    recLead.push_back(bs.recallWithLead);
  }
  res.recallWithLead = bandOf(s.recallWithLead, recLead);
  res.recall = bandOf(s.recall, rec);
  res.precision = bandOf(s.precision, pre);
  res.falseAlarms = bandOf(s.falseAlarmsPerSecond, fa);
  res.lift = bandOf(s.lift, lift);
  if (o.timeShift()) timeShiftNull(rs, events, c, o, rng, res);
  if (runRng) runBootstrap(perRun, s, o.boot, *runRng, res);
  return res;
}

}  // namespace

void ValidationOptions::validate() const {
  std::vector<std::string> problems;
  if (!(muThreshold > 0 && muThreshold < 1))
    problems.push_back("--mu-threshold: must be in (0, 1)");
  if (!(window >= 0)) problems.push_back("--window: must be >= 0 seconds");
  if (!(block > 0)) problems.push_back("--block: must be > 0 seconds");
  if (!(decluster >= 0)) problems.push_back("--decluster: must be >= 0 seconds");
  if (!(tolerance >= 0 && tolerance < 1)) problems.push_back("--tolerance: must be in [0, 1)");
  if (!(inertiaThreshold > 0 && inertiaThreshold < 1e6))
    problems.push_back("--inertia-threshold: must be in (0, 1e6)");
  if (boot < 10 || boot > 1000000) problems.push_back("--boot: expected 10 to 1000000");
  if (nullDraws < 1 || nullDraws > 100000) problems.push_back("--null-draws: expected 1 to 100000");
  for (const std::string& m : nullModels(null))
    if (m != "time-shift" && m != "shuffle-rows" && m != "phase" && m != "iaaft" && m != "none") {
      problems.push_back("--null " + null +
                         ": expected time-shift, shuffle-rows, phase, iaaft or none");
      break;
    }
  if (shuffleDraws < 1 || shuffleDraws > 10000)
    problems.push_back("--shuffle-draws: expected 1 to 10000");
  if (phaseDraws < 1 || phaseDraws > 10000)
    problems.push_back("--phase-draws: expected 1 to 10000");
  if (criteriaFromMaps && criteriaFromMaps->kind == CoarseGrain::Kind::kLength &&
      !(criteriaFromMaps->length > 0 && std::isfinite(criteriaFromMaps->length)))
    problems.push_back("--criteria-from-maps: a LENGTH must be a positive length");
  if (problems.empty()) return;
  std::string all = problems[0];
  for (std::size_t k = 1; k < problems.size(); ++k) all += "; " + problems[k];
  throw InputError(all);
}

bool ValidationOptions::timeShift() const {
  const std::vector<std::string> m = nullModels(null);
  return std::find(m.begin(), m.end(), "time-shift") != m.end();
}

bool ValidationOptions::shuffleRows() const {
  const std::vector<std::string> m = nullModels(null);
  return std::find(m.begin(), m.end(), "shuffle-rows") != m.end();
}

bool ValidationOptions::phase() const {
  const std::vector<std::string> m = nullModels(null);
  return std::find(m.begin(), m.end(), "phase") != m.end();
}

bool ValidationOptions::iaaft() const {
  const std::vector<std::string> m = nullModels(null);
  return std::find(m.begin(), m.end(), "iaaft") != m.end();
}

RunGroups splitControls(std::vector<RunSeries> runs) {
  RunGroups g;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const bool dry = runs[k].dry;
    (dry ? g.dry : g.fluid).push_back(std::move(runs[k]));
    (dry ? g.dryIndex : g.fluidIndex).push_back(k);
  }
  return g;
}

namespace {
std::string shortNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::vector<std::string> warningsOf(const std::vector<RunSeries>& rs, const ValidationResult& r,
                                    const ValidationOptions& o) {
  std::vector<std::string> w;
  if (r.events.size() < 10)
    w.push_back("only " + std::to_string(r.events.size()) +
                " events: intervals from so few are wide or collapse to a point (such as "
                "0.5 [0.5, 0.5]); score more runs or longer shears");
  for (const RunSeries& run : rs) {
    const double seconds = static_cast<double>(run.records()) * run.dt;
    if (seconds < o.block)
      w.push_back("run " + run.path + " lasts " + shortNumber(seconds) +
                  " s, less than the bootstrap block (--block " + shortNumber(o.block) +
                  " s): it is one block, and the intervals do not see its spread");
  }
  if (r.runsCriteriaFromMaps > 0)
    w.push_back(std::to_string(r.runsCriteriaFromMaps) +
                (o.criteriaFromMaps
                     ? " run(s) have their criteria recomputed (--criteria-from-maps "
                     : " run(s) have no in-run criterion series") +
                (o.criteriaFromMaps ? o.criteriaFromMaps->value() + ")" : std::string()) +
                ": their criteria come from the pressure frames, known every " +
                shortNumber(r.criterionInterval) + " s (each frame's verdict held until the next)");
  return w;
}

// The inertia's distributions (|blockInertia| and the inertial number at the events and over
// every record) and each criterion's recall split by the events' inertial flag.
void inertiaStatements(const std::vector<RunSeries>& rs, const ValidationOptions& o,
                       ValidationResult& out) {
  std::vector<double> atEvents, all, iEvents, iAll;
  for (const EventInfo& e : out.events) {
    atEvents.push_back(std::abs(e.blockInertia));
    iEvents.push_back(e.inertialNumber);
  }
  for (const RunSeries& r : rs) {
    const std::size_t w = recordsOf(o.window, r.dt);
    for (std::size_t k = 0; k < r.records(); ++k) all.push_back(std::abs(blockInertiaAt(r, k, w)));
    iAll.insert(iAll.end(), r.inertialNumber.begin(), r.inertialNumber.end());
  }
  out.blockInertiaAtEvents = quartilesOf(atEvents);
  out.blockInertiaAllRecords = quartilesOf(all);
  out.inertialNumberAtEvents = quartilesOf(iEvents);
  out.inertialNumberAllRecords = quartilesOf(iAll);
  for (std::size_t c = 0; c < out.criteria.size(); ++c) {
    double in = 0, inHit = 0, qs = 0, qsHit = 0;
    for (const EventInfo& e : out.events) {
      if (!e.inertialKnown()) continue;
      (e.inertial ? in : qs) += 1;
      (e.inertial ? inHit : qsHit) += e.explained[c] ? 1 : 0;
    }
    out.criteria[c].recallInertial = in > 0 ? inHit / in : kNaN;
    out.criteria[c].recallQuasiStatic = qs > 0 ? qsHit / qs : kNaN;
  }
}

}  // namespace

ValidationResult validateRuns(const std::vector<RunSeries>& rs, const ValidationOptions& o) {
  o.validate();
  ValidationResult out;
  for (const RunSeries& r : rs) out.dryRuns += r.dry ? 1 : 0;
  // One scale for every scored run: scores of criteria read at different scales do not pool.
  const RunSeries* scaled = nullptr;
  for (const RunSeries& r : rs) {
    if (r.dry) continue;
    if (!scaled) {
      scaled = &r;
      out.coarseGrain = r.coarseGrain;
    } else if (r.coarseGrain.describe() != scaled->coarseGrain.describe()) {
      throw InputError("run " + r.path + ": in-run criteria at coarse-graining '" +
                       r.coarseGrain.describe() + "', run " + scaled->path + " at '" +
                       scaled->coarseGrain.describe() +
                       "' (criterion_coarse_grain): validate runs of one scale together");
    }
  }
  for (const RunSeries& r : rs) {
    if (r.dry) continue;
    out.criterionInterval = std::max(out.criterionInterval, r.criterionInterval);
    out.runsCriteriaFromMaps += r.criteriaFromMaps ? 1 : 0;
  }
  out.leads = o.leads;
  std::vector<std::vector<Interval>> events(rs.size());
  for (std::size_t r = 0; r < rs.size(); ++r) {
    out.runs.push_back(rs[r].path);
    events[r] = eventsOf(rs[r].mu, o.muThreshold);
    if (o.decluster > 0)
      events[r] =
          declustered(events[r], static_cast<std::size_t>(std::llround(o.decluster / rs[r].dt)));
    out.seconds += static_cast<double>(rs[r].records()) * rs[r].dt;
  }
  out.events = describeEvents(rs, events, o);
  Rng rng(o.seed, 0x76616c);  // "val"
  layerStatements(rs, events, o, rng, out);
  Rng runRng(o.seed, 0x72756e73);  // "runs": the block bootstrap's draws stay as they were
  out.runBootstrap = o.runBootstrap;
  const std::vector<std::string> names = scoredNames(rs);
  for (std::size_t c = 0; c < names.size(); ++c)
    out.criteria.push_back(scoreCriterion(rs, events, c, names[c], o, rng,
                                          o.runBootstrap ? &runRng : nullptr, out.events));
  for (const EventInfo& e : out.events) {
    out.inertialEvents += e.inertialKnown() && e.inertial, out.eventsWithKe += e.inertialKnown();
    out.eventsWithMomentum += std::isfinite(e.blockInertia);
  }
  inertiaStatements(rs, o, out);
  // The tractions' quartiles at the events and over every frame (frame 0 excluded).
  for (std::size_t q = 0; q < tractionNames().size(); ++q) {
    std::vector<double> atEvents, everyFrame;
    for (const EventInfo& e : out.events) atEvents.push_back(e.tractions[q]);
    for (const RunSeries& r : rs)
      if (!r.tractions.empty())
        everyFrame.insert(everyFrame.end(), r.tractions[q].begin() + 1, r.tractions[q].end());
    out.tractionAtEvents.push_back(quartilesOf(atEvents));
    out.tractionAllFrames.push_back(quartilesOf(everyFrame));
  }
  if (o.shuffleRows()) out.rowShuffle = rowShuffleNull(rs, o);
  if (o.phase()) out.phaseNull = phaseNull(rs, o);
  if (o.iaaft()) out.iaaftNull = surrogateNull(rs, o, surrogates::Method::kIaaft);
  if (o.sensitivity) out.sensitivity = sensitivityOf(rs, o);
  out.warnings = warningsOf(rs, out, o);
  if (o.roc) {
    Rng rocRng(o.seed, 0x726f63);  // "roc": the other draws stay as they were
    out.roc = rocOf(rs, events, o, o.rocOptions, rocRng);
  }
  return out;
}

}  // namespace liqcrit::validation
