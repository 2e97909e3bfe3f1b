// The study's entry point (run_study.hpp): options, the dry run, MPI start and end, the output
// folder, signals and the closing summary.
#include "liqcrit/study/run_study.hpp"

#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <thread>

#include "liqcrit/error.hpp"
#include "liqcrit/io/text_file.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "scheduler.hpp"

#ifdef LIQCRIT_HAVE_MPI
#include "mpi_calls.hpp"
#endif

namespace liqcrit::study {

namespace {

namespace fs = std::filesystem;
using detail::Clock;
using detail::formatLine;
using detail::gStudyStop;
using detail::report;

// Particle-steps per second used for the cost estimate, and the factor a fluid adds: drained.ini's
// layer from a prepared packing on one core of the development machine, with its run file, at
// 5.8e7 without its fluid and 3.1e7 with it (docs/simulator.md "Issue 25's starting point against
// now"). The quasi-static test bed's 16 runs took 0.67-1.03x the estimate (2 jobs on 2 cores).
constexpr double kEstimatedRate = 5.8e7;
constexpr double kFluidFactor = 1.85;

extern "C" void onStudySignal(int sig) {
  gStudyStop = sig;
}

// Without SA_RESTART, so that a signal interrupts waitpid() and is forwarded to the running
// variants at once (a signal to the study alone, not to its process group, must stop them too).
void installSignalHandlers() {
  struct sigaction stop {};
  stop.sa_handler = onStudySignal;
  sigemptyset(&stop.sa_mask);
  stop.sa_flags = 0;
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  sigaction(SIGHUP, &stop, nullptr);  // a closed terminal or ssh session: as SIGTERM
}

// Under mpirun or srun (with more than one rank) the study runs over MPI.
bool launchedUnderMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

// The study's fingerprint: a hash of the study file and its base scene, kept in the folder so
// that --resume cannot continue a study under a changed file (its variants would be mislabelled).
std::string fingerprint(const StudyDef& study) {
  const std::string text = io::readTextFile(study.path, "study") + '\n' + study.sceneText;
  return std::to_string(sim::checkpointChecksum(text.data(), text.size())) + "\n";
}

// Rank 0 prepares the folder (locked for this process); the others wait for it.
void prepareFolder(const StudyOptions& opt, const StudyDef& study) {
  std::error_code ec;
  fs::create_directories(opt.out, ec);
  if (ec || !fs::is_directory(opt.out))
    throw InputError("--out " + opt.out + ": cannot create the folder");
  sim::lockForThisProcess((fs::path(opt.out) / "study.lock").string(), "--out " + opt.out);
  if (!opt.resume && fs::exists(fs::path(opt.out) / "study.nc"))
    throw InputError("--out " + opt.out +
                     ": already holds a study (study.nc); use --resume, or another --out");
  const fs::path stamp = fs::path(opt.out) / "study.fingerprint";
  const std::string now = fingerprint(study);
  if (opt.resume && fs::exists(stamp)) {
    std::ifstream in(stamp);
    std::string before;
    std::getline(in, before);
    if (before + "\n" != now)
      throw InputError("--resume: " + study.path + " or its scene changed since " + opt.out +
                       " was started (" + stamp.string() + "); run it into another --out");
    return;
  }
  std::ofstream(stamp) << now;
}

// The closing lines of rank 0 and the exit code.
int finish(const detail::Scheduler& s, const StudyOptions& opt, int workers, double wall,
           std::ostream* progress) {
  const std::size_t pending = s.variantCount() - s.finished();
  if (!opt.quiet || pending || s.failed())
    report(progress,
           formatLine("study: %zu done, %zu failed, %zu pending in %.1f s; index %s/study.nc\n",
                      s.finished() - s.failed(), s.failed(), pending, wall, opt.out.c_str()));
  // Parallel efficiency: the variants' run time over what the workers had (not for a stopped
  // study: its variants were cut short, so the ratio would mean nothing).
  if (!opt.quiet && wall > 0.0 && !gStudyStop)
    report(progress,
           formatLine("study: efficiency %.3f (variant seconds %.1f / (%d x %.1f s))\n",
                      s.sessionSeconds() / (workers * wall), s.sessionSeconds(), workers, wall));
  if (gStudyStop) {
    report(progress, formatLine("study: stopped by signal %d; continue with --resume\n",
                                static_cast<int>(gStudyStop)));
    return 128 + gStudyStop;
  }
  return 0;
}

// Runs the variants on this rank: the local pool, or this rank's part of the MPI hand-out.
void runVariants(detail::Scheduler& s, [[maybe_unused]] bool mpi, [[maybe_unused]] int rank,
                 [[maybe_unused]] int ranks) {
#ifdef LIQCRIT_HAVE_MPI
  if (mpi) {
    const LiqcritMpiCalls& calls = detail::mpiCalls();
    calls.barrier();
    if (ranks > 1) {
      if (rank == 0) {
        s.runMpiRoot(ranks);
      } else {
        s.runMpiWorker();
      }
    } else {
      s.runLocal();
    }
    calls.barrier();
    calls.finalize();
    return;
  }
#endif
  s.runLocal();
}

}  // namespace

void StudyOptions::validate() const {
  std::vector<std::string> problems;
  if (studyPath.empty()) problems.push_back("study: no study file given");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (jobs < 1 || static_cast<unsigned>(jobs) > 4 * cores)
    problems.push_back("--jobs " + std::to_string(jobs) + ": expected 1 to " +
                       std::to_string(4 * cores));
  if (!(checkpointInterval > 0.0)) problems.push_back("--checkpoint-interval: must be > 0 seconds");
  if (problems.empty()) return;
  std::string msg = problems.front();
  for (std::size_t i = 1; i < problems.size(); ++i) msg += "; " + problems[i];
  throw InputError(msg);
}

double estimatedSeconds(const Variant& v) {
  const double fluid = v.scene.fluid.model == sim::FluidModel::kNone ? 1.0 : kFluidFactor;
  return fluid * v.cost.steps * v.cost.grains / kEstimatedRate;
}

void printDryRun(const std::vector<Variant>& variants, const std::string& out, std::ostream& os) {
  double total = 0.0;
  os << formatLine("%zu variants -> %s\n", variants.size(), out.c_str());
  os << formatLine("%7s  %-40s %12s %8s %10s %12s\n", "variant", "parameters", "steps", "grains",
                   "memory MB", "est. seconds");
  for (const Variant& v : variants) {
    const double s = estimatedSeconds(v);
    total += s;
    os << formatLine("%7zu  %-40s %12.4g %8.0f %10.1f %12.1f\n", v.index, v.label().c_str(),
                     v.cost.steps, v.cost.grains, v.cost.memoryBytes / 1e6, s);
  }
  os << formatLine(
      "total estimated: %.0f s on one core (%.2f h); at N ranks or jobs about total / N\n", total,
      total / 3600.0);
  os.flush();
}

int runStudy(const StudyOptions& options, const StudyHooks& hooks) {
  options.validate();
  StudyOptions opt = options;
  StudyDef study = parseStudy(opt.studyPath);
  if (opt.out.empty()) opt.out = study.output;
  std::vector<Variant> variants = expandStudy(study);
  if (opt.dryRun) {
    if (hooks.listing) printDryRun(variants, opt.out, *hooks.listing);
    return 0;
  }
  int rank = 0, ranks = 1;
  const bool mpi = launchedUnderMpi();
#ifdef LIQCRIT_HAVE_MPI
  if (mpi) detail::mpiCalls().init(&rank, &ranks);
#else
  if (mpi)
    report(hooks.progress,
           "study: warning: launched under MPI but built without it; every rank "
           "would run the whole study, so only this process runs\n");
#endif
  if (rank == 0) prepareFolder(opt, study);
  installSignalHandlers();
  detail::Scheduler s(std::move(study), std::move(variants), opt, hooks.progress);
  const Clock::time_point start = Clock::now();
  if (rank == 0) {
    if (opt.resume) s.loadResults();
    s.writeIndex();
    if (!opt.quiet)
      report(hooks.progress,
             formatLine("study: %zu variants, %zu to run, on %d %s\n", s.variantCount(),
                        s.variantCount() - s.finished(), ranks > 1 ? ranks : opt.jobs,
                        ranks > 1 ? "MPI ranks" : "local jobs"));
  }
  runVariants(s, mpi, rank, ranks);
  if (rank != 0) return gStudyStop ? 128 + gStudyStop : 0;
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  return finish(s, opt, ranks > 1 ? ranks : opt.jobs, wall, hooks.progress);
}

}  // namespace liqcrit::study
