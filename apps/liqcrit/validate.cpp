// liqcrit validate: scores the in-run criteria of simulator runs against the friction drops
// (docs/validation.md).
//
// Per run, from the time series (records every output.series_interval):
//   events    maximal intervals of records with mu_a < --mu-threshold; onset = first record
//   episodes  per criterion, maximal intervals where its peak series (p_mean_peak, p_max_peak,
//             planar_best_peak, surface_best_peak) >= (1 - tol) sigma_n
//             (the peak: the maximum over the in-run evaluations since the previous record)
//   explained an event whose onset t has an episode overlapping [t - window, t]; its lead time
//             is t - the start of the latest such episode
//   true alarm an episode with an event onset in [start, end + window]
// Scores per criterion: recall (explained / events), precision (true alarms / episodes), false
// alarms per second, median lead time, base rate (share of time within [start, end + window] of
// some episode) and lift = recall / base rate. 95% intervals: bootstrap over blocks of --block
// seconds of every run (resampled with replacement, --boot replicates). Null model
// --null time-shift: each run's episode series shifted circularly by a random offset (at least
// --block) against its events, --null-draws times; skill = recall - the null's mean recall.
// Per event: the largest kinetic energy in the window before the onset over the run's median,
// flagged inertial above --inertial-ratio (default 10).
// --null shuffle-rows: on every pressure frame, the best surface of the map against the best
// surface of --shuffle-draws maps with each row shifted circularly at random (the null of the
// search's freedom: row means, hence the best plane, are unchanged, while the vertical structure
// that a connected surface could follow is destroyed).
#include <netcdf.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "commands.hpp"
#include "figure_svg.hpp"
#include "frame_report.hpp"
#include "json_writer.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/criteria_core.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surface.hpp"
#include "output_file.hpp"
#include "output_paths.hpp"
#include "validation_figure.hpp"

namespace liqcrit::app {

namespace {

namespace po = boost::program_options;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::vector<std::string> kCriteria = {"p_mean", "p_max", "planar", "surface"};
// Their peak series in the run file (the maximum of the in-run evaluations since the previous
// record).
const std::vector<std::string> kPeaks = {"p_mean_peak", "p_max_peak", "planar_best_peak",
                                         "surface_best_peak"};

// Per frame, what crosses the frame's best plane and best surface (over sigma_n; simulate writes
// them with a grid fluid: simulator/src/output/surface_traction.hpp). Optional.
const std::vector<std::string> kTractions = {"planar_contact_normal", "planar_contact_shear",
                                             "surface_contact_normal", "surface_contact_shear",
                                             "surface_form_drag"};

struct Interval {
  std::size_t begin = 0, end = 0;  // records [begin, end)
};

struct Run {
  std::string path;
  std::vector<double> t, mu, ke, pMean, pMax;
  double sigmaN = 0.0, dt = 0.0;               // series interval (s)
  std::vector<std::vector<char>> liquefied;    // per criterion, per record
  bool dry = false;                            // no fluid: P = 0
  std::vector<double> frameTime;               // s (empty without tractions)
  std::vector<std::vector<double>> tractions;  // per kTractions name, per frame
};

std::vector<double> readVar(int ncid, const std::string& path, const std::string& name,
                            bool required) {
  int id = -1;
  if (nc_inq_varid(ncid, name.c_str(), &id) != NC_NOERR) {
    if (required)
      throw InputError("run " + path + ": no variable " + name +
                       (name.size() > 5 && name.compare(name.size() - 5, 5, "_peak") == 0
                            ? " (a run without in-run criteria: simulate it with a fluid and a "
                              "run file)"
                            : ""));
    return {};
  }
  int ndims = 0, dim = -1;
  nc_inq_varndims(ncid, id, &ndims);
  if (ndims != 1) throw InputError("run " + path + ": variable " + name + " is not 1D");
  nc_inq_vardimid(ncid, id, &dim);
  std::size_t n = 0;
  nc_inq_dimlen(ncid, dim, &n);
  std::vector<double> v(n);
  if (n && nc_get_var_double(ncid, id, v.data()) != NC_NOERR)
    throw InputError("run " + path + ": cannot read " + name);
  return v;
}

Run readRun(const std::string& path, double tolerance) {
  int ncid = -1;
  if (nc_open(path.c_str(), NC_NOWRITE, &ncid) != NC_NOERR)
    throw InputError("run " + path + ": cannot open (not a netCDF run file?)");
  Run r;
  r.path = path;
  try {
    r.t = readVar(ncid, path, "time", true);
    r.mu = readVar(ncid, path, "mu_a", true);
    r.ke = readVar(ncid, path, "kinetic_energy", false);
    r.pMean = readVar(ncid, path, "p_mean", false);
    r.pMax = readVar(ncid, path, "p_max", false);
    if (nc_get_att_double(ncid, NC_GLOBAL, "sigma_n", &r.sigmaN) != NC_NOERR || !(r.sigmaN > 0))
      throw InputError("run " + path + ": no positive sigma_n attribute");
    // A run without a fluid (no p_mean series) has P = 0: no criterion is ever met, and its
    // events count as unexplained (the dry control).
    r.dry = r.pMean.empty();
    for (const std::string& n : kTractions) {
      std::vector<double> v = readVar(ncid, path, n, false);
      if (v.empty()) break;
      if (r.frameTime.empty()) r.frameTime = readVar(ncid, path, "frame_time", true);
      if (v.size() != r.frameTime.size())
        throw InputError("run " + path + ": " + n + " has " + std::to_string(v.size()) +
                         " frames, frame_time has " + std::to_string(r.frameTime.size()));
      r.tractions.push_back(std::move(v));
    }
    if (r.tractions.size() != kTractions.size()) r.tractions.clear(), r.frameTime.clear();
    for (const std::string& c : kPeaks) {
      if (r.dry) {
        r.liquefied.emplace_back(r.t.size(), 0);
        continue;
      }
      const std::vector<double> peak = readVar(ncid, path, c, true);
      if (peak.size() != r.t.size())
        throw InputError("run " + path + ": " + c + " has " + std::to_string(peak.size()) +
                         " records, time has " + std::to_string(r.t.size()));
      std::vector<char> l(peak.size());
      for (std::size_t k = 0; k < peak.size(); ++k)
        l[k] = std::isfinite(peak[k]) && r.sigmaN - peak[k] <= tolerance * r.sigmaN;
      r.liquefied.push_back(std::move(l));
    }
  } catch (...) {
    nc_close(ncid);
    throw;
  }
  nc_close(ncid);
  if (r.mu.size() != r.t.size())
    throw InputError("run " + path + ": mu_a and time differ in length");
  if (r.t.size() < 10) throw InputError("run " + path + ": fewer than 10 series records");
  r.dt = (r.t.back() - r.t.front()) / static_cast<double>(r.t.size() - 1);
  if (r.ke.size() != r.t.size()) r.ke.assign(r.t.size(), kNaN);
  return r;
}

std::vector<Interval> intervalsOf(const std::vector<char>& on) {
  std::vector<Interval> out;
  for (std::size_t k = 0; k < on.size();) {
    if (!on[k]) {
      ++k;
      continue;
    }
    Interval iv{k, k};
    while (iv.end < on.size() && on[iv.end]) ++iv.end;
    out.push_back(iv);
    k = iv.end;
  }
  return out;
}

// Counts of one (run, block) unit, summed by the bootstrap.
struct Counts {
  double events = 0, explained = 0, episodes = 0, trueEpisodes = 0, seconds = 0, covered = 0;
  void add(const Counts& o) {
    events += o.events, explained += o.explained, episodes += o.episodes;
    trueEpisodes += o.trueEpisodes, seconds += o.seconds, covered += o.covered;
  }
};

struct Scores {
  double recall = kNaN, precision = kNaN, falseAlarmsPerSecond = kNaN, baseRate = kNaN, lift = kNaN;
};

Scores scoresOf(const Counts& c) {
  Scores s;
  if (c.events > 0) s.recall = c.explained / c.events;
  if (c.episodes > 0) s.precision = c.trueEpisodes / c.episodes;
  if (c.seconds > 0) {
    s.falseAlarmsPerSecond = (c.episodes - c.trueEpisodes) / c.seconds;
    s.baseRate = c.covered / c.seconds;
  }
  if (s.baseRate > 0) s.lift = s.recall / s.baseRate;
  return s;
}

struct EventInfo {
  std::size_t run = 0;
  double onset = 0, duration = 0, keRatio = kNaN;
  bool inertial = false;
  std::vector<char> explained;  // per criterion
  std::vector<double> lead;     // per criterion (NaN: not explained)
  // At the last frame at or before the onset (not the prepared packing, frame 0): its time and
  // the kTractions values (NaN: none).
  double tractionTime = kNaN;
  std::vector<double> tractions = std::vector<double>(kTractions.size(), kNaN);
};

// Scores one criterion's indicator `on` (possibly shifted) against the run's events, cut into
// blocks of `blockRecords` records. Events are assigned to the block of their onset, episodes to
// the block of their start.
void scoreRun(const Run& r, const std::vector<Interval>& events, const std::vector<char>& on,
              std::size_t windowRecords, std::size_t blockRecords, std::vector<Counts>& blocks,
              std::vector<char>* explainedOut, std::vector<double>* leadOut) {
  const std::size_t n = r.t.size();
  const std::size_t nb = (n + blockRecords - 1) / blockRecords;
  blocks.assign(nb, Counts{});
  for (std::size_t b = 0; b < nb; ++b)
    blocks[b].seconds =
        static_cast<double>(std::min(n, (b + 1) * blockRecords) - b * blockRecords) * r.dt;
  const std::vector<Interval> episodes = intervalsOf(on);
  // Covered: records within [start, end + window) of an episode.
  std::vector<char> cover(n, 0);
  for (const Interval& e : episodes)
    for (std::size_t k = e.begin; k < std::min(n, e.end + windowRecords); ++k) cover[k] = 1;
  for (std::size_t k = 0; k < n; ++k)
    if (cover[k]) blocks[k / blockRecords].covered += r.dt;
  for (const Interval& e : episodes) {
    Counts& b = blocks[e.begin / blockRecords];
    b.episodes += 1;
    const std::size_t last = e.end + windowRecords;
    const bool hit = std::any_of(events.begin(), events.end(), [&](const Interval& ev) {
      return ev.begin >= e.begin && ev.begin < last;
    });
    b.trueEpisodes += hit ? 1 : 0;
  }
  for (std::size_t v = 0; v < events.size(); ++v) {
    const std::size_t onset = events[v].begin;
    Counts& b = blocks[onset / blockRecords];
    b.events += 1;
    // The latest episode that starts at or before the onset and ends within the window before it.
    double lead = kNaN;
    for (const Interval& e : episodes)
      if (e.begin <= onset && e.end + windowRecords > onset)
        lead = static_cast<double>(onset - e.begin) * r.dt;
    const bool explained = !std::isnan(lead);
    b.explained += explained ? 1 : 0;
    if (explainedOut) (*explainedOut)[v] = explained;
    if (leadOut) (*leadOut)[v] = lead;
  }
}

double quantileOf(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Band {
  double value = kNaN, lo = kNaN, hi = kNaN;
};

struct CriterionResult {
  std::string name;
  double episodes = 0;
  Band recall, precision, falseAlarms, lift;
  double baseRate = kNaN, medianLead = kNaN;
  Band nullRecall, nullLift;  // value: the null's mean; lo, hi: its 2.5 and 97.5 percentiles
  double skill = kNaN;        // recall - null mean recall
};

std::string fmt(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string fmtPlain(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string band(const Band& b) {
  return fmt(b.value) + " [" + fmt(b.lo) + ", " + fmt(b.hi) + "]";
}

}  // namespace

int runValidate(int argc, char** argv) {
  po::options_description opts(
      "usage: liqcrit validate RUN.nc... [--mu-threshold 0.01] [--window T] [--null time-shift]\n\n"
      "Scores the criteria computed inside simulator runs (*_peak series) against the friction\n"
      "drops (intervals of mu_a below the threshold): recall, precision, false alarms per second,\n"
      "lead times, lift over the base rate, 95% block-bootstrap intervals, and the same scores\n"
      "under a null model (docs/validation.md). Options");
  double muThreshold = 0.01, window = 1e-3, block = 0.05, tolerance = kDefaultTolerance;
  double inertialRatio = 10.0;
  int boot = 1000, nullDraws = 200, shuffleDraws = 20, shuffleRows = 0;
  std::string null = "time-shift", json, out, figure;
  std::size_t figureRun = 0;
  long figureEvent = -1;
  std::uint64_t seed = 1;
  std::vector<std::string> runs;
  opts.add_options()("help,h", "this help")(
      "mu-threshold", po::value(&muThreshold)->default_value(0.01), "an event: mu_a below this")(
      "window", po::value(&window)->default_value(1e-3),
      "s: an episode explains an event when it overlaps this window "
      "before the onset")("tolerance", po::value(&tolerance)->default_value(kDefaultTolerance),
                          "liquefied: sigma_n - best <= tolerance * sigma_n (as analyze)")(
      "null", po::value(&null)->default_value("time-shift"),
      "null models, a comma list: time-shift (episodes against shifted events), shuffle-rows "
      "(every frame's best surface against row-shuffled maps), none")(
      "null-draws", po::value(&nullDraws)->default_value(200), "draws of the null model")(
      "block", po::value(&block)->default_value(0.05),
      "s: bootstrap block length (and the null's smallest shift)")(
      "boot", po::value(&boot)->default_value(1000), "bootstrap replicates")(
      "inertial-ratio", po::value(&inertialRatio)->default_value(10.0),
      "flag an event inertial when the kinetic energy at onset exceeds this x the run's median")(
      "seed", po::value(&seed)->default_value(1), "seed of the bootstrap and null draws")(
      "shuffle-draws", po::value(&shuffleDraws)->default_value(20),
      "row-shuffled maps per frame (--null shuffle-rows)")(
      "json", po::value(&json), "write the scores and events as JSON (FILE or -)")(
      "out,o", po::value(&out), "write the scores and events as CF netCDF")(
      "figure", po::value(&figure),
      "draw one run's history (mean and max P, liquefied rows, mu_a with the events) and the map "
      "at an event to FILE.svg")("figure-run", po::value(&figureRun)->default_value(0),
                                 "the run to draw (its position on the command line, from 0)")(
      "figure-event", po::value(&figureEvent)->default_value(-1),
      "the event whose map is drawn (from 0 in that run; default: the first that only a surface "
      "explains, else the first)")("quiet,q", "no table");
  po::options_description hidden;
  hidden.add_options()("runs", po::value(&runs)->composing());
  po::options_description all;
  all.add(opts).add(hidden);
  po::positional_options_description pos;
  pos.add("runs", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(std::string("validate: ") + e.what());
  }
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  if (runs.empty()) throw InputError("validate: no run files given (see --help)");
  if (!(muThreshold > 0 && muThreshold < 1)) throw InputError("--mu-threshold: must be in (0, 1)");
  if (!(window >= 0)) throw InputError("--window: must be >= 0 seconds");
  if (!(block > 0)) throw InputError("--block: must be > 0 seconds");
  if (!(tolerance >= 0 && tolerance < 1)) throw InputError("--tolerance: must be in [0, 1)");
  if (boot < 10 || boot > 1000000) throw InputError("--boot: expected 10 to 1000000");
  if (nullDraws < 1 || nullDraws > 100000) throw InputError("--null-draws: expected 1 to 100000");
  bool timeShift = false;
  {
    std::stringstream ss(null);
    for (std::string m; std::getline(ss, m, ',');) {
      if (m == "time-shift") {
        timeShift = true;
      } else if (m == "shuffle-rows") {
        shuffleRows = shuffleDraws;
      } else if (m != "none") {
        throw InputError("--null " + null + ": expected time-shift, shuffle-rows or none");
      }
    }
  }
  if (shuffleDraws < 1 || shuffleDraws > 10000)
    throw InputError("--shuffle-draws: expected 1 to 10000");
  if (!out.empty()) checkOutputPath("--out", out);
  if (!figure.empty()) checkOutputPath("--figure", figure);
  if (!figure.empty() && figureRun >= runs.size())
    throw InputError("--figure-run " + std::to_string(figureRun) + ": there are " +
                     std::to_string(runs.size()) + " runs (0 to " +
                     std::to_string(runs.size() - 1) + ")");
  if (!json.empty()) checkOutputPath("--json", json);
  const bool quiet = vm.count("quiet") > 0 || json == "-";

  std::vector<Run> rs;
  for (const std::string& p : runs) rs.push_back(readRun(p, tolerance));
  // Events and per-event information.
  std::vector<std::vector<Interval>> events(rs.size());
  std::vector<EventInfo> info;
  double totalSeconds = 0;
  for (std::size_t r = 0; r < rs.size(); ++r) {
    std::vector<char> below(rs[r].mu.size());
    for (std::size_t k = 0; k < below.size(); ++k) below[k] = rs[r].mu[k] < muThreshold;
    events[r] = intervalsOf(below);
    totalSeconds += static_cast<double>(rs[r].t.size()) * rs[r].dt;
    std::vector<double> ke = rs[r].ke;
    const double median = quantileOf(ke, 0.5);
    for (const Interval& e : events[r]) {
      EventInfo ev;
      ev.run = r;
      ev.onset = rs[r].t[e.begin];
      ev.duration = static_cast<double>(e.end - e.begin) * rs[r].dt;
      // The largest kinetic energy in the window before the onset (bursts precede the drops).
      const std::size_t w = static_cast<std::size_t>(std::llround(window / rs[r].dt));
      double keMax = rs[r].ke[e.begin];
      for (std::size_t k = e.begin > w ? e.begin - w : 0; k <= e.begin; ++k)
        keMax = std::max(keMax, rs[r].ke[k]);
      ev.keRatio = median > 0 ? keMax / median : kNaN;
      ev.inertial = ev.keRatio > inertialRatio;
      ev.explained.assign(kCriteria.size(), 0);
      ev.lead.assign(kCriteria.size(), kNaN);
      const std::vector<double>& ft = rs[r].frameTime;
      for (std::size_t f = 1; f < ft.size() && ft[f] <= ev.onset + 1e-12; ++f) {
        ev.tractionTime = ft[f];
        for (std::size_t q = 0; q < kTractions.size(); ++q) ev.tractions[q] = rs[r].tractions[q][f];
      }
      info.push_back(ev);
    }
  }

  Rng rng(seed, 0x76616c);  // "val"
  // The layer's statements (per run block: seconds, events, records with max P >= sigma_n,
  // records): events per second and the share of time with max P >= sigma_n, with intervals.
  struct LayerUnit {
    double seconds = 0, events = 0, maxAbove = 0, records = 0;
  };
  std::vector<LayerUnit> layerUnits;
  double maxMean = -std::numeric_limits<double>::infinity(), meanAbove = 0, fluidRecords = 0;
  for (std::size_t r = 0; r < rs.size(); ++r) {
    const std::size_t blockRecords =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(block / rs[r].dt)));
    const std::size_t n = rs[r].t.size();
    const std::size_t first = layerUnits.size();
    for (std::size_t b = 0; b * blockRecords < n; ++b) layerUnits.emplace_back();
    for (std::size_t k = 0; k < n; ++k) {
      LayerUnit& u = layerUnits[first + k / blockRecords];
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
    for (const Interval& e : events[r]) layerUnits[first + e.begin / blockRecords].events += 1;
  }
  auto layerScores = [](const std::vector<LayerUnit>& us, const std::vector<std::size_t>* pick) {
    LayerUnit sum;
    const std::size_t n = pick ? pick->size() : us.size();
    for (std::size_t k = 0; k < n; ++k) {
      const LayerUnit& u = us[pick ? (*pick)[k] : k];
      sum.seconds += u.seconds, sum.events += u.events, sum.maxAbove += u.maxAbove;
      sum.records += u.records;
    }
    return std::make_pair(sum.seconds > 0 ? sum.events / sum.seconds : kNaN,
                          sum.records > 0 ? sum.maxAbove / sum.records : kNaN);
  };
  Band eventsPerSecond, maxAboveShare;
  {
    const auto point = layerScores(layerUnits, nullptr);
    std::vector<double> a, b;
    std::vector<std::size_t> pick(layerUnits.size());
    for (int k = 0; k < boot; ++k) {
      for (std::size_t& p : pick) p = rng.below(layerUnits.size());
      const auto s = layerScores(layerUnits, &pick);
      a.push_back(s.first), b.push_back(s.second);
    }
    eventsPerSecond = {point.first, quantileOf(a, 0.025), quantileOf(a, 0.975)};
    maxAboveShare = {point.second, quantileOf(b, 0.025), quantileOf(b, 0.975)};
  }
  std::vector<CriterionResult> results;
  for (std::size_t c = 0; c < kCriteria.size(); ++c) {
    CriterionResult res;
    res.name = kCriteria[c];
    std::vector<Counts> units;
    std::vector<double> leads;
    std::size_t eventBase = 0;
    for (std::size_t r = 0; r < rs.size(); ++r) {
      const std::size_t windowRecords = static_cast<std::size_t>(std::llround(window / rs[r].dt));
      const std::size_t blockRecords =
          std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(block / rs[r].dt)));
      std::vector<Counts> blocks;
      std::vector<char> explained(events[r].size());
      std::vector<double> lead(events[r].size());
      scoreRun(rs[r], events[r], rs[r].liquefied[c], windowRecords, blockRecords, blocks,
               &explained, &lead);
      for (std::size_t v = 0; v < events[r].size(); ++v) {
        info[eventBase + v].explained[c] = explained[v];
        info[eventBase + v].lead[c] = lead[v];
        leads.push_back(lead[v]);
      }
      eventBase += events[r].size();
      units.insert(units.end(), blocks.begin(), blocks.end());
    }
    Counts total;
    for (const Counts& u : units) total.add(u);
    const Scores s = scoresOf(total);
    res.episodes = total.episodes;
    res.baseRate = s.baseRate;
    res.medianLead = quantileOf(leads, 0.5);
    // Block bootstrap.
    std::vector<double> rec, pre, fa, lift;
    for (int b = 0; b < boot; ++b) {
      Counts sum;
      for (std::size_t u = 0; u < units.size(); ++u) sum.add(units[rng.below(units.size())]);
      const Scores bs = scoresOf(sum);
      rec.push_back(bs.recall), pre.push_back(bs.precision);
      fa.push_back(bs.falseAlarmsPerSecond), lift.push_back(bs.lift);
    }
    auto bandOf = [](double v, const std::vector<double>& d) {
      return Band{v, quantileOf(d, 0.025), quantileOf(d, 0.975)};
    };
    res.recall = bandOf(s.recall, rec);
    res.precision = bandOf(s.precision, pre);
    res.falseAlarms = bandOf(s.falseAlarmsPerSecond, fa);
    res.lift = bandOf(s.lift, lift);
    // Null: the episode series shifted circularly against the events.
    if (timeShift) {
      std::vector<double> nr, nl;
      for (int d = 0; d < nullDraws; ++d) {
        Counts sum;
        for (std::size_t r = 0; r < rs.size(); ++r) {
          const std::size_t n = rs[r].t.size();
          const std::size_t minShift =
              std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(block / rs[r].dt)));
          const std::size_t span = n > 2 * minShift ? n - 2 * minShift : 1;
          const std::size_t shift = (minShift + rng.below(span)) % n;
          std::vector<char> on(n);
          for (std::size_t k = 0; k < n; ++k) on[(k + shift) % n] = rs[r].liquefied[c][k];
          const std::size_t windowRecords =
              static_cast<std::size_t>(std::llround(window / rs[r].dt));
          std::vector<Counts> blocks;
          scoreRun(rs[r], events[r], on, windowRecords, n, blocks, nullptr, nullptr);
          for (const Counts& u : blocks) sum.add(u);
        }
        const Scores ns = scoresOf(sum);
        nr.push_back(ns.recall), nl.push_back(ns.lift);
      }
      double mr = 0, ml = 0, cr = 0, cl = 0;
      for (double v : nr)
        if (std::isfinite(v)) mr += v, cr += 1;
      for (double v : nl)
        if (std::isfinite(v)) ml += v, cl += 1;
      res.nullRecall = {cr ? mr / cr : kNaN, quantileOf(nr, 0.025), quantileOf(nr, 0.975)};
      res.nullLift = {cl ? ml / cl : kNaN, quantileOf(nl, 0.025), quantileOf(nl, 0.975)};
      res.skill = res.recall.value - res.nullRecall.value;
    }
    results.push_back(res);
  }
  std::size_t inertial = 0;
  for (const EventInfo& e : info) inertial += e.inertial;
  // The tractions' quartiles at the events and over every frame (frame 0 excluded).
  struct Quartiles {
    double n = 0, q25 = kNaN, median = kNaN, q75 = kNaN;
  };
  auto quartiles = [](std::vector<double> v) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }),
            v.end());
    Quartiles q;
    q.n = static_cast<double>(v.size());
    if (!v.empty())
      q.q25 = quantileOf(v, 0.25), q.median = quantileOf(v, 0.5), q.q75 = quantileOf(v, 0.75);
    return q;
  };
  std::vector<Quartiles> tractionAtEvents, tractionAllFrames;
  for (std::size_t q = 0; q < kTractions.size(); ++q) {
    std::vector<double> atEvents, everyFrame;
    for (const EventInfo& e : info) atEvents.push_back(e.tractions[q]);
    for (const Run& r : rs)
      if (!r.tractions.empty())
        everyFrame.insert(everyFrame.end(), r.tractions[q].begin() + 1, r.tractions[q].end());
    tractionAtEvents.push_back(quartiles(atEvents));
    tractionAllFrames.push_back(quartiles(everyFrame));
  }
  const bool haveTractions = tractionAllFrames[0].n > 0;

  // Row-shuffle null on the frames.
  struct FrameNull {
    double frames = 0, realExcess = 0, nullExcess = 0, realLiquefied = 0, nullLiquefied = 0,
           planeLiquefied = 0;
  } fn;
  if (shuffleRows > 0) {
    Rng srng(seed, 0x73687566);  // "shuf"
    for (const Run& r : rs) {
      if (r.dry) continue;  // no maps
      io::ReadOptions ro;
      ro.variable = "pore_pressure";
      std::unique_ptr<io::FrameSource> src = io::openFrames(r.path, ro);
      const Grid& g = src->grid();
      if (g.rank() != 2) throw InputError("run " + r.path + ": pore_pressure is not 2D");
      std::unique_ptr<Criterion> planar = makePlanarCriterion();
      std::unique_ptr<Criterion> surface = makeSurfaceCriterion2D(SurfaceOptions{}, false);
      const CriterionContext ctx{r.sigmaN, tolerance};
      std::vector<double> shuffled;
      for (std::size_t f = 1; f < src->frameCount(); ++f) {  // frame 0: the prepared packing
        const Frame fr = src->read(f);
        const double p = planar->evaluate(fr.view(g), ctx).best;
        const double s = surface->evaluate(fr.view(g), ctx).best;
        double nullS = 0, nullL = 0;
        const std::size_t nz = g.nz(), nx = g.nx();
        shuffled.resize(fr.values.size());
        for (int m = 0; m < shuffleRows; ++m) {
          for (std::size_t k = 0; k < nz; ++k) {
            const std::size_t shift = srng.below(nx);
            for (std::size_t i = 0; i < nx; ++i)
              shuffled[k * nx + (i + shift) % nx] = fr.values[k * nx + i];
          }
          const double ns = surface->evaluate(FieldView{&g, shuffled.data()}, ctx).best;
          nullS += ns;
          nullL += r.sigmaN - ns <= tolerance * r.sigmaN;
        }
        fn.frames += 1;
        fn.realExcess += (s - p) / r.sigmaN;
        fn.nullExcess += (nullS / shuffleRows - p) / r.sigmaN;
        fn.realLiquefied += r.sigmaN - s <= tolerance * r.sigmaN;
        fn.nullLiquefied += nullL / shuffleRows;
        fn.planeLiquefied += r.sigmaN - p <= tolerance * r.sigmaN;
      }
    }
  }

  if (!quiet) {
    std::printf(
        "%zu runs, %.4g s of shear, %zu events (mu_a < %g), %zu inertial (KE > %g x "
        "median); window %g s; tolerance %g; 95%% intervals from %d block-bootstrap "
        "replicates (blocks of %g s); null: %s (%d draws)\n",
        rs.size(), totalSeconds, info.size(), muThreshold, inertial, inertialRatio, window,
        tolerance, boot, block, null.c_str(), nullDraws);
    std::printf(
        "layer: events per second %s; share of time with max P >= sigma_n %s; largest "
        "<P> / sigma_n %s, share of time with <P> >= sigma_n %s\n",
        band(eventsPerSecond).c_str(), band(maxAboveShare).c_str(), fmt(maxMean, 4).c_str(),
        fmt(fluidRecords > 0 ? meanAbove / fluidRecords : kNaN).c_str());
    std::printf("%-8s %8s %-24s %-24s %-24s %9s %9s %-24s %-24s %7s\n", "criterion", "episodes",
                "recall", "precision", "false alarms / s", "base rate", "lead (s)", "lift",
                "null recall", "skill");
    for (const CriterionResult& r : results)
      std::printf("%-8s %8.0f %-24s %-24s %-24s %9s %9s %-24s %-24s %7s\n", r.name.c_str(),
                  r.episodes, band(r.recall).c_str(), band(r.precision).c_str(),
                  band(r.falseAlarms).c_str(), fmt(r.baseRate).c_str(), fmt(r.medianLead).c_str(),
                  band(r.lift).c_str(), band(r.nullRecall).c_str(), fmt(r.skill).c_str());
    if (fn.frames > 0)
      std::printf(
          "frames: %.0f; best surface over the best plane (mean, / sigma_n): real %.4g, "
          "row-shuffled %.4g (%d shuffles a frame); frames liquefied: plane %.4g, "
          "surface %.4g, row-shuffled surface %.4g\n",
          fn.frames, fn.realExcess / fn.frames, fn.nullExcess / fn.frames, shuffleRows,
          fn.planeLiquefied / fn.frames, fn.realLiquefied / fn.frames,
          fn.nullLiquefied / fn.frames);
  }
  if (!quiet && haveTractions) {
    std::printf(
        "tractions over sigma_n across the frame's best plane and surface, median [25%%, "
        "75%%]: at the last frame before each event (%.0f events) | over every frame "
        "(%.0f frames)\n",
        tractionAtEvents[0].n, tractionAllFrames[0].n);
    for (std::size_t q = 0; q < kTractions.size(); ++q) {
      const Quartiles &a = tractionAtEvents[q], &b = tractionAllFrames[q];
      std::printf("  %-24s %s [%s, %s] | %s [%s, %s]\n", kTractions[q].c_str(),
                  fmt(a.median).c_str(), fmt(a.q25).c_str(), fmt(a.q75).c_str(),
                  fmt(b.median).c_str(), fmt(b.q25).c_str(), fmt(b.q75).c_str());
    }
  }
  if (!json.empty()) {
    std::optional<OutputFile> file;
    std::ostream* os = &std::cout;
    if (json != "-") {
      file.emplace("--json", json);
      os = &file->stream();
    }
    JsonWriter js(*os);
    js.beginObject();
    js.key("liqcrit_schema").value("validation");
    js.key("liqcrit_schema_version").value(1);
    js.key("runs").beginArray();
    for (const Run& r : rs) js.value(r.path);
    js.endArray();
    js.key("mu_threshold").value(muThreshold);
    js.key("window").value(window);
    js.key("tolerance").value(tolerance);
    js.key("null").value(null);
    js.key("seconds").value(totalSeconds);
    js.key("events_per_second").beginObject();
    js.key("value").value(eventsPerSecond.value);
    js.key("lo").value(eventsPerSecond.lo);
    js.key("hi").value(eventsPerSecond.hi);
    js.endObject();
    js.key("share_max_p_above_sigma_n").beginObject();
    js.key("value").value(maxAboveShare.value);
    js.key("lo").value(maxAboveShare.lo);
    js.key("hi").value(maxAboveShare.hi);
    js.endObject();
    js.key("largest_mean_p_over_sigma_n").value(maxMean);
    js.key("share_mean_p_above_sigma_n").value(fluidRecords > 0 ? meanAbove / fluidRecords : kNaN);
    js.key("inertial_events").value(static_cast<long long>(inertial));
    js.key("criteria").beginArray();
    auto bandJson = [&](const char* k, const Band& b) {
      js.key(k).beginObject();
      js.key("value").value(b.value);
      js.key("lo").value(b.lo);
      js.key("hi").value(b.hi);
      js.endObject();
    };
    for (const CriterionResult& r : results) {
      js.beginObject();
      js.key("name").value(r.name);
      js.key("episodes").value(r.episodes);
      bandJson("recall", r.recall);
      bandJson("precision", r.precision);
      bandJson("false_alarms_per_second", r.falseAlarms);
      bandJson("lift", r.lift);
      js.key("base_rate").value(r.baseRate);
      js.key("median_lead").value(r.medianLead);
      bandJson("null_recall", r.nullRecall);
      bandJson("null_lift", r.nullLift);
      js.key("skill").value(r.skill);
      js.endObject();
    }
    js.endArray();
    if (fn.frames > 0) {
      js.key("shuffle_rows").beginObject();
      js.key("frames").value(fn.frames);
      js.key("shuffles_per_frame").value(shuffleRows);
      js.key("surface_excess_real").value(fn.realExcess / fn.frames);
      js.key("surface_excess_shuffled").value(fn.nullExcess / fn.frames);
      js.key("plane_liquefied_share").value(fn.planeLiquefied / fn.frames);
      js.key("surface_liquefied_share").value(fn.realLiquefied / fn.frames);
      js.key("shuffled_surface_liquefied_share").value(fn.nullLiquefied / fn.frames);
      js.endObject();
    }
    if (haveTractions) {
      js.key("tractions").beginObject();
      for (std::size_t q = 0; q < kTractions.size(); ++q) {
        js.key(kTractions[q]).beginObject();
        for (const auto& [k, qs] : {std::make_pair("at_events", tractionAtEvents[q]),
                                    std::make_pair("all_frames", tractionAllFrames[q])}) {
          js.key(k).beginObject();
          js.key("n").value(qs.n);
          js.key("q25").value(qs.q25);
          js.key("median").value(qs.median);
          js.key("q75").value(qs.q75);
          js.endObject();
        }
        js.endObject();
      }
      js.endObject();
    }
    js.key("events").beginArray();
    for (const EventInfo& e : info) {
      js.beginObject();
      js.key("run").value(static_cast<long long>(e.run));
      js.key("onset").value(e.onset);
      js.key("duration").value(e.duration);
      js.key("kinetic_energy_ratio").value(e.keRatio);
      js.key("inertial").value(e.inertial);
      if (std::isfinite(e.tractionTime)) {
        js.key("tractions").beginObject();
        js.key("frame_time").value(e.tractionTime);
        for (std::size_t q = 0; q < kTractions.size(); ++q)
          js.key(kTractions[q]).value(e.tractions[q]);
        js.endObject();
      }
      js.key("explained_by").beginArray();
      for (std::size_t c = 0; c < kCriteria.size(); ++c)
        if (e.explained[c]) js.value(kCriteria[c]);
      js.endArray();
      js.endObject();
    }
    js.endArray();
    js.endObject();
    *os << "\n";
    if (file) file->commit();
  }
  if (!figure.empty()) {
    const Run& r = rs[figureRun];
    ValidationFigureData fd;
    fd.title = r.path + ": validation (tolerance " + fmtPlain(tolerance) + ", window " +
               fmtPlain(window) + " s)";
    fd.sigmaN = r.sigmaN;
    fd.t = r.t;
    fd.mu = r.mu;
    fd.pMean = r.pMean;
    fd.pMax = r.pMax;
    fd.surfaceLiquefied = r.liquefied[3];
    fd.muThreshold = muThreshold;
    std::vector<const EventInfo*> mine;
    for (const EventInfo& e : info)
      if (e.run == figureRun) {
        mine.push_back(&e);
        fd.events.push_back({e.onset, e.explained[2] != 0, e.explained[3] != 0});
      }
    if (figureEvent >= static_cast<long>(mine.size()))
      throw InputError("--figure-event " + std::to_string(figureEvent) + ": run " + r.path +
                       " has " + std::to_string(mine.size()) + " events");
    long pick = figureEvent;
    for (std::size_t k = 0; pick < 0 && k < mine.size(); ++k)
      if (mine[k]->explained[3] && !mine[k]->explained[2]) pick = static_cast<long>(k);
    if (pick < 0 && !mine.empty()) pick = 0;
    int probe = -1, pid = -1;
    bool maps = false;
    if (nc_open(r.path.c_str(), NC_NOWRITE, &probe) == NC_NOERR) {
      maps = nc_inq_varid(probe, "pore_pressure", &pid) == NC_NOERR;
      nc_close(probe);
    }
    if (maps) {
      io::ReadOptions ro;
      ro.variable = "pore_pressure";
      std::unique_ptr<io::FrameSource> src = io::openFrames(r.path, ro);
      const Grid& g = src->grid();
      const std::size_t nz = g.nz(), nx = g.nx();
      std::size_t eventFrame = 0;
      const double onset = pick >= 0 ? mine[static_cast<std::size_t>(pick)]->onset : -1.0;
      for (std::size_t f = 0; f < src->frameCount(); ++f) {
        const Frame fr = src->read(f);
        const double ft = fr.time.value_or(static_cast<double>(f));
        fd.frameTimes.push_back(ft);
        std::vector<char> rows(nz);
        for (std::size_t k = 0; k < nz; ++k) {
          double sum = 0, n = 0;
          for (std::size_t i = 0; i < nx; ++i)
            if (std::isfinite(fr.values[k * nx + i])) sum += fr.values[k * nx + i], n += 1;
          rows[k] = n > 0 && r.sigmaN - sum / n <= tolerance * r.sigmaN;
        }
        fd.rowsLiquefied.push_back(rows);
        if (ft <= onset + 1e-12) eventFrame = f;
      }
      if (pick >= 0) {
        CriteriaOptions co;
        std::vector<std::unique_ptr<Criterion>> owned =
            makeCriteria(selectCriteria("planar,surface", 2), g, co);
        FrameReport rep;
        const Frame fr = src->read(eventFrame);
        rep.index = eventFrame;
        rep.time = fr.time;
        rep.sigmaN = r.sigmaN;
        rep.tolerance = tolerance;
        for (const auto& c : owned) rep.criteria.push_back(c.get());
        rep.records = evaluateCriteria(owned, fr.view(g), CriterionContext{r.sigmaN, tolerance});
        std::ostringstream svgOut;
        writeFigureSvg(svgOut, FigureInput{&g, fr.view(g), &rep, r.path, "pore_pressure"});
        fd.eventMap = svgOut.str();
        const EventInfo& e = *mine[static_cast<std::size_t>(pick)];
        fd.eventMapCaption = "event " + std::to_string(pick) + " at t = " + fmtPlain(e.onset) +
                             " s (" + (e.explained[2] ? "a plane explains it" : "planes miss it") +
                             (e.explained[3] ? ", a surface explains it" : "") + "): frame " +
                             std::to_string(eventFrame) +
                             " at t = " + fmtPlain(fr.time.value_or(0.0)) + " s";
      }
    }
    OutputFile file("--figure", figure);
    writeValidationFigure(file.stream(), fd);
    file.commit();
  }
  if (!out.empty()) {
    const std::string tmp = out + ".partial";
    {
      io::RunWriter w(tmp, "validation");
      w.addDimension("criterion", kCriteria.size());
      w.addDimension("event", std::max<std::size_t>(1, info.size()));
      auto spec = [](const std::string& name, const std::string& dim, io::VarType type,
                     const std::string& units, const std::string& longName) {
        io::VariableSpec v;
        v.name = name;
        v.dims = {dim};
        v.type = type;
        v.units = units;
        v.longName = longName;
        return v;
      };
      w.addVariable(spec("criterion", "criterion", io::VarType::kString, "", "criterion name"));
      const std::vector<std::pair<std::string, std::string>> cvars = {
          {"episodes", "episodes"},
          {"recall", "recall"},
          {"recall_lo", "recall, 2.5%"},
          {"recall_hi", "recall, 97.5%"},
          {"precision", "precision"},
          {"precision_lo", "precision, 2.5%"},
          {"precision_hi", "precision, 97.5%"},
          {"false_alarms_per_second", "false alarms / s"},
          {"lift", "recall / base rate"},
          {"lift_lo", "lift, 2.5%"},
          {"lift_hi", "lift, 97.5%"},
          {"base_rate", "share of time in an alarm window"},
          {"median_lead", "median lead time (s)"},
          {"null_recall", "mean recall of the null model"},
          {"null_recall_lo", "null recall, 2.5%"},
          {"null_recall_hi", "null recall, 97.5%"},
          {"skill", "recall - null recall"}};
      for (const auto& [n, l] : cvars)
        w.addVariable(spec(n, "criterion", io::VarType::kDouble, "1", l));
      w.addVariable(spec("event_run", "event", io::VarType::kInt, "", "index of the run"));
      w.addVariable(spec("event_onset", "event", io::VarType::kDouble, "s", "onset (shear time)"));
      w.addVariable(spec("event_duration", "event", io::VarType::kDouble, "s", "duration"));
      w.addVariable(spec("event_kinetic_energy_ratio", "event", io::VarType::kDouble, "1",
                         "kinetic energy at onset / the run's median"));
      w.addVariable(spec("event_inertial", "event", io::VarType::kByte, "", "1: inertial"));
      for (const std::string& c : kCriteria)
        w.addVariable(
            spec("event_explained_" + c, "event", io::VarType::kByte, "", "1: explained by " + c));
      w.addVariable(spec("event_traction_time", "event", io::VarType::kDouble, "s",
                         "time of the last frame before the onset (tractions)"));
      for (const std::string& n : kTractions)
        w.addVariable(spec("event_" + n, "event", io::VarType::kDouble, "1",
                           n + " over sigma_n at the last frame before the onset"));
      w.setAttribute("runs", [&] {
        std::string s;
        for (const Run& r : rs) s += (s.empty() ? "" : " ") + r.path;
        return s;
      }());
      w.setAttribute("mu_threshold", muThreshold);
      w.setAttribute("window", window);
      w.setAttribute("null", null);
      for (std::size_t c = 0; c < kCriteria.size(); ++c) w.writeText("criterion", c, kCriteria[c]);
      auto col = [&](const std::string& n, auto get) {
        std::vector<double> v;
        for (const CriterionResult& r : results) v.push_back(get(r));
        w.write(n, v);
      };
      col("episodes", [](const CriterionResult& r) { return r.episodes; });
      col("recall", [](const CriterionResult& r) { return r.recall.value; });
      col("recall_lo", [](const CriterionResult& r) { return r.recall.lo; });
      col("recall_hi", [](const CriterionResult& r) { return r.recall.hi; });
      col("precision", [](const CriterionResult& r) { return r.precision.value; });
      col("precision_lo", [](const CriterionResult& r) { return r.precision.lo; });
      col("precision_hi", [](const CriterionResult& r) { return r.precision.hi; });
      col("false_alarms_per_second", [](const CriterionResult& r) { return r.falseAlarms.value; });
      col("lift", [](const CriterionResult& r) { return r.lift.value; });
      col("lift_lo", [](const CriterionResult& r) { return r.lift.lo; });
      col("lift_hi", [](const CriterionResult& r) { return r.lift.hi; });
      col("base_rate", [](const CriterionResult& r) { return r.baseRate; });
      col("median_lead", [](const CriterionResult& r) { return r.medianLead; });
      col("null_recall", [](const CriterionResult& r) { return r.nullRecall.value; });
      col("null_recall_lo", [](const CriterionResult& r) { return r.nullRecall.lo; });
      col("null_recall_hi", [](const CriterionResult& r) { return r.nullRecall.hi; });
      col("skill", [](const CriterionResult& r) { return r.skill; });
      auto ecol = [&](const std::string& n, auto get) {
        std::vector<double> v;
        for (const EventInfo& e : info) v.push_back(get(e));
        if (v.empty()) v.push_back(kNaN);
        w.write(n, v);
      };
      ecol("event_run", [](const EventInfo& e) { return static_cast<double>(e.run); });
      ecol("event_onset", [](const EventInfo& e) { return e.onset; });
      ecol("event_duration", [](const EventInfo& e) { return e.duration; });
      ecol("event_kinetic_energy_ratio", [](const EventInfo& e) { return e.keRatio; });
      ecol("event_inertial", [](const EventInfo& e) { return e.inertial ? 1.0 : 0.0; });
      for (std::size_t c = 0; c < kCriteria.size(); ++c)
        ecol("event_explained_" + kCriteria[c],
             [c](const EventInfo& e) { return e.explained[c] ? 1.0 : 0.0; });
      ecol("event_traction_time", [](const EventInfo& e) { return e.tractionTime; });
      for (std::size_t q = 0; q < kTractions.size(); ++q)
        ecol("event_" + kTractions[q], [q](const EventInfo& e) { return e.tractions[q]; });
      w.close();
    }
    std::error_code ec;
    std::filesystem::rename(tmp, out, ec);
    if (ec) throw InputError("--out " + out + ": cannot replace (" + ec.message() + ")");
  }
  return 0;
}

}  // namespace liqcrit::app
