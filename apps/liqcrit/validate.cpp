// liqcrit validate: scores the in-run criteria of simulator runs against the friction drops
// (docs/validation.md). Parsing here; the statistics, nulls and outputs are liqcrit::validation.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "commands.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/output_file.hpp"
#include "liqcrit/io/output_paths.hpp"
#include "liqcrit/validation/figure.hpp"
#include "liqcrit/validation/report.hpp"

static_assert(liqcrit::kDefaultTolerance == 0.04, "--help prints the default tolerance as 0.04");

namespace liqcrit::app {

namespace {

namespace po = boost::program_options;

struct ValidateCommand {
  validation::ValidationOptions o;
  Seconds window{1e-3}, block{0.05}, decluster{0.0};  // times with units, copied into o
  std::string json, out, figure, criteriaFromMaps;
  long figureRun = -1;  // -1: the first run with events
  long figureEvent = -1;
  bool quiet = false;
  std::vector<std::string> runs;
};

po::options_description visibleOptions(ValidateCommand& c) {
  validation::ValidationOptions& o = c.o;
  po::options_description opts(
      "usage: liqcrit validate RUN.nc... [--mu-threshold 0.01] [--window T] [--null time-shift]\n\n"
      "Scores the criteria computed inside simulator runs (*_peak series) against the friction\n"
      "drops (intervals of mu_a below the threshold): recall, precision, false alarms per second,\n"
      "lead times, lift over the base rate, 95% block-bootstrap intervals, and the same scores\n"
      "under a null model (docs/validation.md). Options");
  // clang-format off
  opts.add_options()
    ("help,h", "this help")
    ("mu-threshold", po::value(&o.muThreshold)->default_value(0.01), "an event: mu_a below this")
    ("window", po::value(&c.window)->default_value(Seconds{1e-3}, "1 ms"),
     "an episode explains an event when it overlaps this window before the onset (seconds, or "
     "with a unit: '1 ms')")
    ("tolerance", po::value(&o.tolerance)->default_value(kDefaultTolerance, "0.04"),
     "liquefied: sigma_n - best <= tolerance * sigma_n (as analyze)")
    ("null", po::value(&o.null)->default_value("time-shift"),
     "null models, a comma list: time-shift (episodes against shifted events), shuffle-rows "
     "(every frame's best surface against row-shuffled maps), phase (against multivariate "
     "phase-randomised maps, a p-value per frame), iaaft (the same with IAAFT maps), none")
    ("null-draws", po::value(&o.nullDraws)->default_value(200), "draws of the null model")
    ("block", po::value(&c.block)->default_value(Seconds{0.05}, "0.05 s"),
     "bootstrap block length (and the null's smallest shift)")
    ("boot", po::value(&o.boot)->default_value(1000), "bootstrap replicates")
    ("inertial-ratio", po::value(&o.inertialRatio)->default_value(10.0),
     "runs without upper_momentum_x: flag an event inertial when the kinetic energy at onset "
     "exceeds this x the run's median")
    ("inertia-threshold", po::value(&o.inertiaThreshold)->default_value(0.1, "0.1"),
     "flag an event inertial when the upper block's momentum rate across the onset, over "
     "sigma_n L, reaches this")
    ("seed", po::value(&o.seed)->default_value(1), "seed of the bootstrap and null draws")
    ("shuffle-draws", po::value(&o.shuffleDraws)->default_value(20),
     "row-shuffled maps per frame (--null shuffle-rows)")
    ("phase-draws", po::value(&o.phaseDraws)->default_value(19),
     "surrogate maps per frame (--null phase, iaaft; p = rank / (draws + 1))")
    ("decluster", po::value(&c.decluster)->default_value(Seconds{0.0}, "0 s"),
     "merge events whose onsets are closer than this (0: none; '5 ms' recommended, "
     "docs/validation.md)")
    ("run-bootstrap", po::bool_switch(&o.runBootstrap),
     "intervals from resampling whole runs too (beside the block bootstrap)")
    ("sensitivity", po::bool_switch(&o.sensitivity),
     "the headline scores with the window, mu threshold, tolerance and declustering changed one "
     "at a time (docs/validation.md)")
    ("leads", po::bool_switch(&o.leads),
     "the lead times: recall with a lead of at least one record, their quartiles, each "
     "event's lead per criterion")
    ("roc", po::bool_switch(&o.roc),
     "the equal-alarm-rate comparison: each criterion's threshold swept from 0.8 to 1 sigma_n, "
     "recall against base rate, the plane at the surface's base rate (docs/validation.md)")
    ("criteria-from-maps", po::value(&c.criteriaFromMaps),
     "none|model|LENGTH: compute the criteria from each run's pressure frames at this scale "
     "(known every frame interval), in place of its in-run series: to score two scales on the "
     "same frames, or a scale the run did not use (docs/validation.md)")
    ("json", po::value(&c.json), "write the scores and events as JSON (FILE or -)")
    ("out,o", po::value(&c.out), "write the scores and events as CF netCDF")
    ("figure", po::value(&c.figure),
     "draw one run's history (mean and max P, liquefied rows, mu_a with the events) and the map "
     "at an event to FILE.svg")
    ("figure-run", po::value(&c.figureRun)->default_value(-1),
     "the run to draw (its position on the command line, from 0; default: the first with events)")
    ("figure-event", po::value(&c.figureEvent)->default_value(-1),
     "the event whose map is drawn (from 0 in that run; default: the first that only a surface "
     "explains, else the first)")
    ("quiet,q", "no table");
  // clang-format on
  return opts;
}

// Checks the options and the output paths before any work.
void checkCommand(const ValidateCommand& c) {
  if (c.runs.empty()) throw InputError("validate: no run files given (see --help)");
  c.o.validate();
  if (!c.out.empty()) io::checkOutputPath("--out", c.out);
  if (!c.figure.empty()) io::checkOutputPath("--figure", c.figure);
  if (!c.figure.empty() && (c.figureRun < -1 || c.figureRun >= static_cast<long>(c.runs.size())))
    throw InputError("--figure-run " + std::to_string(c.figureRun) + ": there are " +
                     std::to_string(c.runs.size()) + " runs (0 to " +
                     std::to_string(c.runs.size() - 1) + ")");
  if (!c.json.empty()) io::checkOutputPath("--json", c.json);
  for (const std::string& run : c.runs) {
    io::refuseOverwritingInput("--out", c.out, run);
    io::refuseOverwritingInput("--json", c.json, run);
    io::refuseOverwritingInput("--figure", c.figure, run);
  }
}

}  // namespace

int runValidate(int argc, char** argv) {
  ValidateCommand c;
  const po::options_description opts = visibleOptions(c);
  po::options_description hidden;
  hidden.add_options()("runs", po::value(&c.runs)->composing());
  po::options_description all;
  all.add(opts).add(hidden);
  po::positional_options_description pos;
  pos.add("runs", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::unknown_option& e) {
    std::string hint;
    for (const std::string& n : nearestOptions(e.get_option_name(), opts))
      hint += (hint.empty() ? "; did you mean " : " or ") + n;
    throw InputError(std::string("validate: ") + optionsErrorMessage(e) +
                     (hint.empty() ? "" : hint + "?"));
  } catch (const po::error& e) {
    throw InputError(std::string("validate: ") + optionsErrorMessage(e));
  }
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  c.o.window = c.window.value, c.o.block = c.block.value, c.o.decluster = c.decluster.value;
  if (vm.count("criteria-from-maps"))
    c.o.criteriaFromMaps = io::parseCoarseGrain(c.criteriaFromMaps, "--criteria-from-maps");
  checkCommand(c);
  c.quiet = vm.count("quiet") > 0 || c.json == "-";

  std::vector<validation::RunSeries> runs;
  for (const std::string& p : c.runs)
    runs.push_back(validation::readRunSeries(p, c.o.tolerance, c.o.criteriaFromMaps));
  // Runs with and without fluid are scored apart (the dry runs are the controls), so that every
  // score has one denominator; runs of one kind are scored together as given.
  std::vector<std::size_t> index(runs.size());
  for (std::size_t k = 0; k < index.size(); ++k) index[k] = k;
  std::optional<validation::ValidationResult> controls;
  std::vector<validation::RunSeries> controlRuns;
  std::vector<std::size_t> controlIndex;
  // Only the group flags are looked at here: the series are split (moved, not copied) only when
  // both kinds are present.
  const bool someDry = std::any_of(runs.begin(), runs.end(), [](const auto& r) { return r.dry; });
  const bool someFluid =
      std::any_of(runs.begin(), runs.end(), [](const auto& r) { return !r.dry; });
  if (someDry && someFluid) {
    validation::RunGroups groups = validation::splitControls(std::move(runs));
    controls = validation::validateRuns(groups.dry, c.o);
    controlRuns = std::move(groups.dry), controlIndex = std::move(groups.dryIndex);
    runs = std::move(groups.fluid), index = std::move(groups.fluidIndex);
  }
  const validation::ValidationResult result = validation::validateRuns(runs, c.o);
  for (const std::string& w : result.warnings)
    std::fprintf(stderr, "liqcrit validate: warning: %s\n", w.c_str());
  if (controls)
    for (const std::string& w : controls->warnings)
      std::fprintf(stderr, "liqcrit validate: warning: controls: %s\n", w.c_str());
  if (!c.quiet) {
    validation::writeTable(stdout, result, c.o);
    if (controls) validation::writeControlsTable(stdout, *controls, c.o);
  }
  if (!c.json.empty()) {
    std::optional<io::OutputFile> file;
    if (c.json != "-") file.emplace("--json", c.json);
    validation::writeJson(file ? file->stream() : std::cout, result, c.o,
                          controls ? &*controls : nullptr);
    if (file) file->commit();
  }
  if (!c.figure.empty()) {
    if (c.figureRun < 0) {  // the first run (command-line order) with events, else the first
      c.figureRun = 0;
      std::vector<char> hasEvents(c.runs.size(), 0);
      for (const validation::EventInfo& e : result.events) hasEvents[index[e.run]] = 1;
      if (controls)
        for (const validation::EventInfo& e : controls->events) hasEvents[controlIndex[e.run]] = 1;
      const auto first = std::find(hasEvents.begin(), hasEvents.end(), 1);
      if (first != hasEvents.end()) c.figureRun = first - hasEvents.begin();
    }
    // The figure's run, found in its group.
    const auto at = [&](const std::vector<std::size_t>& ix) {
      return static_cast<std::size_t>(
          std::find(ix.begin(), ix.end(), static_cast<std::size_t>(c.figureRun)) - ix.begin());
    };
    const bool isControl = controls && at(controlIndex) < controlIndex.size();
    const std::size_t k = isControl ? at(controlIndex) : at(index);
    const figures::ValidationFigureData fd =
        isControl ? validation::figureData(controlRuns[k], k, *controls, c.figureEvent, c.o)
                  : validation::figureData(runs[k], k, result, c.figureEvent, c.o);
    io::OutputFile file("--figure", c.figure);
    figures::writeValidationFigure(file.stream(), fd);
    file.commit();
  }
  if (!c.out.empty()) validation::writeNetcdf(c.out, result, c.o);
  return 0;
}

}  // namespace liqcrit::app
