// The study's scheduler (run_study.hpp): starting and reaping `liqcrit simulate` children,
// recording their results, the local pool and the MPI hand-out. Private to liqcrit_study.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "liqcrit/study/run_study.hpp"
#include "liqcrit/study/study_file.hpp"
#include "liqcrit/study/study_results.hpp"

namespace liqcrit::study::detail {

using Clock = std::chrono::steady_clock;

// The signal (SIGINT, SIGTERM) that asked the study to stop; 0 while none has.
extern volatile std::sig_atomic_t gStudyStop;

// printf into a string: the study's lines keep the formats they had as fprintf calls.
[[gnu::format(printf, 1, 2)]] inline std::string formatLine(const char* fmt, ...) {
  va_list args, copy;
  va_start(args, fmt);
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string s(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, fmt, args);
  va_end(args);
  return s;
}

// Writes `line` to `os` (if any) at once: progress is read while the study runs.
inline void report(std::ostream* os, const std::string& line) {
  if (os) *os << line << std::flush;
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
                const StudyOptions& opt);
  Running start(std::size_t v) const;
  // The result of a finished child with wait status `status`.
  VariantResult finish(const Running& r, int status) const;

 private:
  const StudyDef& study_;
  const std::vector<Variant>& variants_;
  const StudyOptions& opt_;
  std::string exe_;
};

class Scheduler {
 public:
  Scheduler(StudyDef study, std::vector<Variant> variants, StudyOptions opt,
            std::ostream* progress);
  Scheduler(const Scheduler&) = delete;  // runner_ refers to the members
  Scheduler& operator=(const Scheduler&) = delete;

  // Reads the results of an earlier run of the study (resume).
  void loadResults();
  void writeIndex() const;
  // The local pool: up to `jobs` children at once.
  void runLocal();
#ifdef LIQCRIT_HAVE_MPI
  // Rank 0: hands out variants on request and runs its own between requests.
  void runMpiRoot(int ranks);
  // Other ranks: ask, run, report, until told to stop.
  void runMpiWorker();
#endif

  std::size_t variantCount() const {
    return variants_.size();
  }
  std::size_t finished() const;
  std::size_t failed() const;
  // Sum of the wall times of the variants that ran in this session.
  double sessionSeconds() const {
    return sessionSeconds_;
  }

 private:
  // Pending variants, longest expected first (ties: lower index first).
  std::vector<std::size_t> queue() const;
  void record(std::size_t v, const VariantResult& r);

  StudyDef study_;
  std::vector<Variant> variants_;
  StudyOptions opt_;
  std::ostream* progress_;
  std::vector<VariantResult> results_;
  VariantRunner runner_;
  double sessionSeconds_ = 0.0;
};

}  // namespace liqcrit::study::detail
