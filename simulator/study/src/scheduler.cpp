// The study's scheduler (scheduler.hpp): every variant runs as its own `liqcrit simulate`
// process (a crash or a refusal fails that variant only); its result is recorded when it ends.
#include "scheduler.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "liqcrit/error.hpp"

#ifdef LIQCRIT_HAVE_MPI
#include "mpi_calls.hpp"
#endif

extern char** environ;

namespace liqcrit::study::detail {

volatile std::sig_atomic_t gStudyStop = 0;

namespace {

namespace fs = std::filesystem;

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

#ifdef LIQCRIT_HAVE_MPI
constexpr int kTagReport = 1, kTagAssign = 2;
#endif

}  // namespace

VariantRunner::VariantRunner(const StudyDef& study, const std::vector<Variant>& variants,
                             const StudyOptions& opt)
    : study_(study),
      variants_(variants),
      opt_(opt),
      exe_(opt.executable.empty() ? selfExecutable() : opt.executable) {}

Running VariantRunner::start(std::size_t v) const {
  const std::string stem = variantStem(opt_.out, v);
  const std::string run = stem + ".nc", checkpoint = run + ".checkpoint";
  std::vector<std::string> args = {exe_, "simulate"};
  if (fs::exists(checkpoint)) {  // a killed run: continue it
    args.insert(args.end(), {"--resume", run});
  } else {
    args.push_back(study_.scenePath);
    for (const std::string& s : variants_[v].overrides) args.insert(args.end(), {"--set", s});
    // The study owns its folder: a variant run again (no checkpoint) replaces its old file.
    args.insert(args.end(), {"--out", run, "--overwrite"});
  }
  char interval[32];
  std::snprintf(interval, sizeof interval, "%g", opt_.checkpointInterval);
  args.insert(args.end(), {"--checkpoint-interval", interval, "-q"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = stem + ".log";
  Running r;
  r.variant = v;
  r.start = Clock::now();
  // fork + exec rather than posix_spawn, for PR_SET_PDEATHSIG: a variant gets SIGTERM (and
  // checkpoints) when the study dies, even by SIGKILL, so that no variant outlives it. Only
  // async-signal-safe calls between fork and exec.
  const pid_t parent = ::getpid();
  r.pid = ::fork();
  if (r.pid < 0)
    throw InputError("study: cannot start " + exe_ + " (" + std::strerror(errno) + ")");
  if (r.pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(128 + SIGTERM);  // the study died before prctl
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (fd < 0 || null < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0 || ::dup2(null, 0) < 0)
      ::_exit(127);
    ::execve(exe_.c_str(), argv.data(), environ);
    ::_exit(127);
  }
  return r;
}

VariantResult VariantRunner::finish(const Running& r, int status) const {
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
  } else if (WIFSIGNALED(status)) {
    // Killed (by the OOM killer, a node's reaper, SIGKILL): not the variant's fault, so it is
    // run again on --resume, from its checkpoint if it wrote one.
    res.status = VariantStatus::kPending;
    res.error = "killed by signal " + std::to_string(WTERMSIG(status));
  } else {
    res.status = VariantStatus::kFailed;
    res.error = lastLine(stem + ".log");
    if (res.error.empty()) res.error = "failed without a message";
  }
  return res;
}

Scheduler::Scheduler(StudyDef study, std::vector<Variant> variants, StudyOptions opt,
                     std::ostream* progress)
    : study_(std::move(study)),
      variants_(std::move(variants)),
      opt_(std::move(opt)),
      progress_(progress),
      results_(variants_.size()),
      runner_(study_, variants_, opt_) {}

void Scheduler::loadResults() {
  for (std::size_t v = 0; v < variants_.size(); ++v) {
    std::ifstream in(variantStem(opt_.out, v) + ".result");
    if (!in) continue;
    std::ostringstream os;
    os << in.rdbuf();
    VariantResult r;
    if (parseResult(os.str(), r)) results_[v] = r;
  }
}

std::vector<std::size_t> Scheduler::queue() const {
  std::vector<std::size_t> q;
  for (std::size_t v = 0; v < variants_.size(); ++v)
    if (results_[v].status == VariantStatus::kPending) q.push_back(v);
  std::stable_sort(q.begin(), q.end(), [&](std::size_t a, std::size_t b) {
    return estimatedSeconds(variants_[a]) > estimatedSeconds(variants_[b]);
  });
  return q;
}

void Scheduler::record(std::size_t v, const VariantResult& r) {
  results_[v] = r;
  sessionSeconds_ += r.wallSeconds;
  writeResult(variantStem(opt_.out, v) + ".result", r);
  writeIndex();
  if (opt_.quiet) return;
  const char* what = r.status == VariantStatus::kDone     ? "done"
                     : r.status == VariantStatus::kFailed ? "FAILED"
                                                          : "stopped";
  report(progress_,
         formatLine("study: variant %zu (%s) %s in %.1f s%s%s [%zu/%zu finished]\n", v,
                    variants_[v].label().c_str(), what, r.wallSeconds, r.error.empty() ? "" : ": ",
                    r.error.c_str(), finished(), variants_.size()));
}

void Scheduler::writeIndex() const {
  writeStudyIndex(opt_.out, study_, variants_, results_);
}

std::size_t Scheduler::finished() const {
  std::size_t n = 0;
  for (const VariantResult& r : results_) n += r.status != VariantStatus::kPending;
  return n;
}

std::size_t Scheduler::failed() const {
  std::size_t n = 0;
  for (const VariantResult& r : results_) n += r.status == VariantStatus::kFailed;
  return n;
}

void Scheduler::runLocal() {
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
void Scheduler::runMpiRoot(int ranks) {
  const LiqcritMpiCalls& mpi = mpiCalls();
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
    int source = 0, len = 0;
    if (mpi.probe(kTagReport, &source, &len)) {
      std::string msg(static_cast<std::size_t>(len), '\0');
      mpi.receiveText(msg.data(), len, source, kTagReport);
      const auto nl = msg.find('\n');
      const long done = std::strtol(msg.substr(0, nl).c_str(), nullptr, 10);
      VariantResult r;
      if (done >= 0 && nl != std::string::npos && parseResult(msg.substr(nl + 1), r))
        record(static_cast<std::size_t>(done), r);
      long v = next();
      mpi.sendLong(v, source, kTagAssign);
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

// A SIGTERM reaches the child through the process group (mpirun and srun signal every rank).
void Scheduler::runMpiWorker() {
  const LiqcritMpiCalls& mpi = mpiCalls();
  std::string message = "-1\n";
  for (;;) {
    mpi.sendText(message.data(), static_cast<int>(message.size()), 0, kTagReport);
    const long v = mpi.receiveLong(0, kTagAssign);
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
    message = std::to_string(v) + "\n" + formatResult(res);
  }
}
#endif

}  // namespace liqcrit::study::detail
