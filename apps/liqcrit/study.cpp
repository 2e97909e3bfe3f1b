// liqcrit study: many runs from one study file, on a local pool of processes (--jobs N) or over
// MPI ranks (mpirun / srun), resumable after any kill (docs/studies.md). The command parses its
// arguments; the study itself is liqcrit_study's (liqcrit/study/run_study.hpp).
#include <boost/program_options.hpp>
#include <iostream>

#include "command_line.hpp"
#include "commands.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/study/run_study.hpp"

namespace liqcrit::app {

int runStudy(int argc, char** argv) {
  namespace po = boost::program_options;
  po::options_description opts(
      "usage: liqcrit study STUDY.ini [--jobs N] [--out DIR] [--resume] [--dry-run]\n"
      "       mpirun -n N liqcrit study STUDY.ini [...]\n\n"
      "Runs every variant of a study (a base scene, fixed [set] keys and [vary] lists or\n"
      "ranges over scene keys, as a product or zipped; docs/studies.md). Every variant is\n"
      "validated first. Each writes DIR/variant_NNNN.nc; DIR/study.nc indexes them (parameters,\n"
      "status, errors, wall time, summary metrics) and is rewritten as variants finish. Options");
  study::StudyOptions opt;
  Seconds checkpointEvery{opt.checkpointInterval};
  opts.add_options()("help,h", "this help")("jobs,j", po::value(&opt.jobs)->default_value(1),
                                            "variants run at once on this machine (without MPI)")(
      "out,o", po::value(&opt.out), "output folder (default: [study] output)")(
      "resume", "skip finished variants and continue the others from their checkpoints")(
      "dry-run", "list the variants and their estimated cost, run nothing")(
      "checkpoint-interval", po::value(&checkpointEvery)->default_value(Seconds{300.0}, "300 s"),
      "wall time between checkpoints of each run (seconds, or with a unit: '5 min')")(
      "quiet,q", "no progress lines");
  const po::variables_map vm = parseCommandLine(argc, argv, opts, "study", opt.studyPath, "study");
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  if (opt.studyPath.empty()) throw InputError("study: no study file given (see --help)");
  opt.checkpointInterval = checkpointEvery.value;
  opt.resume = vm.count("resume") > 0;
  opt.dryRun = vm.count("dry-run") > 0;
  opt.quiet = vm.count("quiet") > 0;
  study::StudyHooks hooks;
  hooks.listing = &std::cout;
  hooks.progress = &std::cerr;
  return study::runStudy(opt, hooks);
}

}  // namespace liqcrit::app
