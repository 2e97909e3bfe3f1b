// liqcrit study: many runs from one study file, on a local pool of processes (--jobs N) or over
// MPI ranks (mpirun / srun), resumable after any kill (docs/studies.md).
//
// Every variant runs as its own `liqcrit simulate` process (a crash or a refusal fails that
// variant only), writing DIR/variant_NNNN.nc with a checkpoint beside it. When a variant ends,
// its result (status, one-line error, wall time, summary metrics) is written to
// DIR/variant_NNNN.result and the index DIR/study.nc is rewritten. Longest expected variants
// start first. Under MPI, rank 0 hands variants out one at a time and runs its own share
// between requests; the results do not depend on the rank count or the order (each run is
// deterministic and independent).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "command_line.hpp"
#include "commands.hpp"
#include "liqcrit/error.hpp"
#include "study_file.hpp"
#include "study_results.hpp"

#ifdef LIQCRIT_HAVE_MPI
#include <mpi.h>
#endif

extern char** environ;

namespace liqcrit::app {

namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t gStudyStop = 0;
extern "C" void onStudySignal(int sig) {
  gStudyStop = sig;
}

struct StudyOptions {
  std::string out;
  int jobs = 1;
  bool resume = false, quiet = false;
  double checkpointInterval = 300.0;
};

// Particle-steps per second used for the cost estimate (the dry layer on one core of the
// development machine, docs/simulator.md "Speed"); the grid fluid costs about 1.5x more.
constexpr double kEstimatedRate = 3.0e7;

double estimatedSeconds(const Variant& v) {
  const double fluid = v.scene.fluid.model == sim::FluidModel::kNone ? 1.0 : 1.5;
  return fluid * v.cost.steps * v.cost.grains / kEstimatedRate;
}

// The last non-empty line of a file (a failed run's one-line error).
std::string lastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) last = line;
  }
  return last;
}

std::string selfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("study: cannot find the liqcrit executable (/proc/self/exe)");
  return p.string();
}

// One running variant: a `liqcrit simulate` child process.
struct Running {
  std::size_t variant = 0;
  pid_t pid = -1;
  Clock::time_point start;
};

class VariantRunner {
 public:
  VariantRunner(const StudyDef& study, const std::vector<Variant>& variants,
                const StudyOptions& opt)
      : study_(study), variants_(variants), opt_(opt), exe_(selfExecutable()) {}

  Running start(std::size_t v) const {
    const std::string stem = variantStem(opt_.out, v);
    const std::string run = stem + ".nc", checkpoint = run + ".checkpoint";
    std::vector<std::string> args = {exe_, "simulate"};
    if (fs::exists(checkpoint)) {  // a killed run: continue it
      args.insert(args.end(), {"--resume", run});
    } else {
      args.push_back(study_.scenePath);
      for (const std::string& s : variants_[v].overrides) args.insert(args.end(), {"--set", s});
      args.insert(args.end(), {"--out", run});
    }
    char interval[32];
    std::snprintf(interval, sizeof interval, "%g", opt_.checkpointInterval);
    args.insert(args.end(), {"--checkpoint-interval", interval, "-q"});
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string log = stem + ".log";
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawn_file_actions_addclose(&fa, 0);
    Running r;
    r.variant = v;
    r.start = Clock::now();
    const int rc = posix_spawn(&r.pid, exe_.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw InputError("study: cannot start " + exe_ + " (" + std::strerror(rc) + ")");
    return r;
  }

  // The result of a finished child with wait status `status`.
  VariantResult finish(const Running& r, int status) const {
    VariantResult res;
    res.wallSeconds = std::chrono::duration<double>(Clock::now() - r.start).count();
    const std::string stem = variantStem(opt_.out, r.variant);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      try {
        res.summary = summariseRun(stem + ".nc");
        res.status = VariantStatus::kDone;
      } catch (const std::exception& e) {
        res.status = VariantStatus::kFailed;
        res.error = std::string("summary: ") + e.what();
      }
    } else if (WIFEXITED(status) && WEXITSTATUS(status) > 128) {
      res.status = VariantStatus::kPending;  // stopped by a signal: resumable
      res.error = lastLine(stem + ".log");
    } else {
      res.status = VariantStatus::kFailed;
      res.error = lastLine(stem + ".log");
      if (WIFSIGNALED(status))
        res.error = "killed by signal " + std::to_string(WTERMSIG(status)) +
                    (res.error.empty() ? "" : ": " + res.error);
      if (res.error.empty()) res.error = "failed without a message";
    }
    return res;
  }

 private:
  const StudyDef& study_;
  const std::vector<Variant>& variants_;
  const StudyOptions& opt_;
  std::string exe_;
};

class Study {
 public:
  Study(StudyDef study, std::vector<Variant> variants, StudyOptions opt)
      : study_(std::move(study)),
        variants_(std::move(variants)),
        opt_(std::move(opt)),
        results_(variants_.size()),
        runner_(study_, variants_, opt_) {}

  // Reads the results of an earlier run of the study (--resume).
  void loadResults() {
    for (std::size_t v = 0; v < variants_.size(); ++v) {
      std::ifstream in(variantStem(opt_.out, v) + ".result");
      if (!in) continue;
      std::ostringstream os;
      os << in.rdbuf();
      VariantResult r;
      if (parseResult(os.str(), r)) results_[v] = r;
    }
  }

  // Pending variants, longest expected first (ties: lower index first).
  std::vector<std::size_t> queue() const {
    std::vector<std::size_t> q;
    for (std::size_t v = 0; v < variants_.size(); ++v)
      if (results_[v].status == VariantStatus::kPending) q.push_back(v);
    std::stable_sort(q.begin(), q.end(), [&](std::size_t a, std::size_t b) {
      return estimatedSeconds(variants_[a]) > estimatedSeconds(variants_[b]);
    });
    return q;
  }

  void record(std::size_t v, const VariantResult& r) {
    results_[v] = r;
    sessionSeconds_ += r.wallSeconds;
    writeResult(variantStem(opt_.out, v) + ".result", r);
    writeIndex();
    if (!opt_.quiet) {
      const char* what = r.status == VariantStatus::kDone     ? "done"
                         : r.status == VariantStatus::kFailed ? "FAILED"
                                                              : "stopped";
      std::fprintf(stderr, "study: variant %zu (%s) %s in %.1f s%s%s [%zu/%zu finished]\n", v,
                   variants_[v].label().c_str(), what, r.wallSeconds, r.error.empty() ? "" : ": ",
                   r.error.c_str(), finished(), variants_.size());
    }
  }

  void writeIndex() const { writeStudyIndex(opt_.out, study_, variants_, results_); }

  std::size_t finished() const {
    std::size_t n = 0;
    for (const VariantResult& r : results_) n += r.status != VariantStatus::kPending;
    return n;
  }
  std::size_t failed() const {
    std::size_t n = 0;
    for (const VariantResult& r : results_) n += r.status == VariantStatus::kFailed;
    return n;
  }

  // The local pool: up to `jobs` children at once.
  void runLocal() {
    std::vector<std::size_t> q = queue();
    std::reverse(q.begin(), q.end());  // pop from the back
    std::map<pid_t, Running> running;
    bool forwarded = false;
    while (!q.empty() || !running.empty()) {
      while (!gStudyStop && !q.empty() && running.size() < static_cast<std::size_t>(opt_.jobs)) {
        const Running r = runner_.start(q.back());
        q.pop_back();
        running[r.pid] = r;
      }
      if (gStudyStop && !forwarded) {
        for (auto& [pid, r] : running) kill(pid, SIGTERM);
        forwarded = true;
      }
      if (running.empty()) break;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;
        throw InputError(std::string("study: waitpid failed (") + std::strerror(errno) + ")");
      }
      auto it = running.find(pid);
      if (it == running.end()) continue;
      const Running r = it->second;
      running.erase(it);
      record(r.variant, runner_.finish(r, status));
    }
  }

#ifdef LIQCRIT_HAVE_MPI
  // Rank 0: hands out variants on request and runs its own between requests.
  void runMpiRoot(int ranks) {
    std::vector<std::size_t> q = queue();
    std::reverse(q.begin(), q.end());
    int workers = ranks - 1;
    std::optional<Running> own;
    bool forwarded = false;
    auto next = [&]() -> long {
      if (gStudyStop || q.empty()) return -1;
      const long v = static_cast<long>(q.back());
      q.pop_back();
      return v;
    };
    while (workers > 0 || own) {
      // A worker reports (its last result, or none) and asks for more.
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        int len = 0;
        MPI_Get_count(&st, MPI_CHAR, &len);
        std::string msg(static_cast<std::size_t>(len), '\0');
        MPI_Recv(msg.data(), len, MPI_CHAR, st.MPI_SOURCE, kTagReport, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        const auto nl = msg.find('\n');
        const long done = std::strtol(msg.substr(0, nl).c_str(), nullptr, 10);
        VariantResult r;
        if (done >= 0 && nl != std::string::npos && parseResult(msg.substr(nl + 1), r))
          record(static_cast<std::size_t>(done), r);
        long v = next();
        MPI_Send(&v, 1, MPI_LONG, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
        if (v < 0) --workers;
        continue;
      }
      if (gStudyStop && own && !forwarded) {
        kill(own->pid, SIGTERM);
        forwarded = true;
      }
      if (own) {
        int status = 0;
        const pid_t pid = waitpid(own->pid, &status, WNOHANG);
        if (pid == own->pid) {
          record(own->variant, runner_.finish(*own, status));
          own.reset();
        }
      }
      if (!own) {
        const long v = next();
        if (v >= 0) {
          own = runner_.start(static_cast<std::size_t>(v));
          continue;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  // Other ranks: ask, run, report, until told to stop. A SIGTERM reaches the child through
  // the process group (mpirun and srun signal every rank).
  void runMpiWorker() {
    std::string report = "-1\n";
    for (;;) {
      MPI_Send(report.data(), static_cast<int>(report.size()), MPI_CHAR, 0, kTagReport,
               MPI_COMM_WORLD);
      long v = -1;
      MPI_Recv(&v, 1, MPI_LONG, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (v < 0) return;
      const Running r = runner_.start(static_cast<std::size_t>(v));
      int status = 0;
      bool forwarded = false;
      for (;;) {
        const pid_t pid = waitpid(r.pid, &status, WNOHANG);
        if (pid == r.pid) break;
        if (gStudyStop && !forwarded) {
          kill(r.pid, SIGTERM);
          forwarded = true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      const VariantResult res = runner_.finish(r, status);
      report = std::to_string(v) + "\n" + formatResult(res);
    }
  }
  static constexpr int kTagReport = 1, kTagAssign = 2;
#endif

  const std::vector<Variant>& variants() const {
    return variants_;
  }
  const std::vector<VariantResult>& results() const {
    return results_;
  }
  // Sum of the wall times of the variants that ran in this session.
  double sessionSeconds() const {
    return sessionSeconds_;
  }

 private:
  StudyDef study_;
  std::vector<Variant> variants_;
  StudyOptions opt_;
  std::vector<VariantResult> results_;
  VariantRunner runner_;
  double sessionSeconds_ = 0.0;
};

void printDryRun(const std::vector<Variant>& variants, const std::string& out) {
  double total = 0.0;
  std::printf("%zu variants -> %s\n", variants.size(), out.c_str());
  std::printf("%7s  %-40s %12s %8s %10s %12s\n", "variant", "parameters", "steps", "grains",
              "memory MB", "est. seconds");
  for (const Variant& v : variants) {
    const double s = estimatedSeconds(v);
    total += s;
    std::printf("%7zu  %-40s %12.4g %8.0f %10.1f %12.1f\n", v.index, v.label().c_str(),
                v.cost.steps, v.cost.grains, v.cost.memoryBytes / 1e6, s);
  }
  std::printf("total estimated: %.0f s on one core (%.2f h); at N ranks or jobs about total / N\n",
              total, total / 3600.0);
}

// Under mpirun or srun (with more than one rank) the study runs over MPI.
bool launchedUnderMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace

int runStudy(int argc, char** argv) {
  po::options_description opts(
      "usage: liqcrit study STUDY.ini [--jobs N] [--out DIR] [--resume] [--dry-run]\n"
      "       mpirun -n N liqcrit study STUDY.ini [...]\n\n"
      "Runs every variant of a study (a base scene, fixed [set] keys and [vary] lists or\n"
      "ranges over scene keys, as a product or zipped; docs/studies.md). Every variant is\n"
      "validated first. Each writes DIR/variant_NNNN.nc; DIR/study.nc indexes them (parameters,\n"
      "status, errors, wall time, summary metrics) and is rewritten as variants finish. Options");
  StudyOptions opt;
  std::string path;
  opts.add_options()("help,h", "this help")("jobs,j", po::value(&opt.jobs)->default_value(1),
                                            "variants run at once on this machine (without MPI)")(
      "out,o", po::value(&opt.out), "output folder (default: [study] output)")(
      "resume", "skip finished variants and continue the others from their checkpoints")(
      "dry-run", "list the variants and their estimated cost, run nothing")(
      "checkpoint-interval", po::value(&opt.checkpointInterval)->default_value(300.0),
      "wall seconds between checkpoints of each run")("quiet,q", "no progress lines");
  const po::variables_map vm = parseCommandLine(argc, argv, opts, "study", path, "study");
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  if (path.empty()) throw InputError("study: no study file given (see --help)");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (opt.jobs < 1 || static_cast<unsigned>(opt.jobs) > 4 * cores)
    throw InputError("--jobs " + std::to_string(opt.jobs) + ": expected 1 to " +
                     std::to_string(4 * cores));
  if (!(opt.checkpointInterval > 0.0))
    throw InputError("--checkpoint-interval: must be > 0 seconds");
  opt.resume = vm.count("resume") > 0;
  opt.quiet = vm.count("quiet") > 0;
  StudyDef study = parseStudy(path);
  if (opt.out.empty()) opt.out = study.output;
  std::vector<Variant> variants = expandStudy(study);
  if (vm.count("dry-run")) {
    printDryRun(variants, opt.out);
    return 0;
  }

  int rank = 0, ranks = 1;
#ifdef LIQCRIT_HAVE_MPI
  const bool mpi = launchedUnderMpi();
  if (mpi) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  }
#else
  if (launchedUnderMpi())
    std::fprintf(stderr,
                 "study: warning: launched under MPI but built without it; every rank "
                 "would run the whole study, so only this process runs\n");
#endif
  // Rank 0 prepares the folder; the others wait for it.
  if (rank == 0) {
    std::error_code ec;
    fs::create_directories(opt.out, ec);
    if (ec || !fs::is_directory(opt.out))
      throw InputError("--out " + opt.out + ": cannot create the folder");
    if (!opt.resume && fs::exists(fs::path(opt.out) / "study.nc"))
      throw InputError("--out " + opt.out +
                       ": already holds a study (study.nc); use --resume, or another --out");
  }
  // Without SA_RESTART, so that a signal interrupts waitpid() and is forwarded to the running
  // variants at once (a signal to the study alone, not to its process group, must stop them too).
  struct sigaction stop {};
  stop.sa_handler = onStudySignal;
  sigemptyset(&stop.sa_mask);
  stop.sa_flags = 0;
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  Study s(std::move(study), std::move(variants), opt);
  const Clock::time_point start = Clock::now();
  if (rank == 0) {
    if (opt.resume) s.loadResults();
    s.writeIndex();
    if (!opt.quiet)
      std::fprintf(stderr, "study: %zu variants, %zu to run, on %d %s\n", s.variants().size(),
                   s.variants().size() - s.finished(), ranks > 1 ? ranks : opt.jobs,
                   ranks > 1 ? "MPI ranks" : "local jobs");
  }
#ifdef LIQCRIT_HAVE_MPI
  if (mpi) {
    MPI_Barrier(MPI_COMM_WORLD);
    if (ranks > 1) {
      if (rank == 0) {
        s.runMpiRoot(ranks);
      } else {
        s.runMpiWorker();
      }
    } else {
      s.runLocal();
    }
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
  } else {
    s.runLocal();
  }
#else
  s.runLocal();
#endif
  if (rank != 0) return gStudyStop ? 128 + gStudyStop : 0;
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const int workers = ranks > 1 ? ranks : opt.jobs;
  const std::size_t pending = s.variants().size() - s.finished();
  if (!opt.quiet || pending || s.failed())
    std::fprintf(stderr, "study: %zu done, %zu failed, %zu pending in %.1f s; index %s/study.nc\n",
                 s.finished() - s.failed(), s.failed(), pending, wall, opt.out.c_str());
  // Parallel efficiency: the variants' run time over what the workers had.
  if (!opt.quiet && wall > 0.0)
    std::fprintf(stderr, "study: efficiency %.3f (variant seconds %.1f / (%d x %.1f s))\n",
                 s.sessionSeconds() / (workers * wall), s.sessionSeconds(), workers, wall);
  if (gStudyStop) {
    std::fprintf(stderr, "study: stopped by signal %d; continue with --resume\n",
                 static_cast<int>(gStudyStop));
    return 128 + gStudyStop;
  }
  return 0;
}

}  // namespace liqcrit::app
