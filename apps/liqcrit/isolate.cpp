#include "isolate.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "liqcrit/error.hpp"

namespace liqcrit::app {

int forkIsolated(const IsolateLimits& limits, const std::string& what) {
  // Below this, the child cannot even map its libraries, and a valid file read as damaged.
  constexpr double kMinBytes = 64.0 * 1024 * 1024;
  if (limits.bytes > 0.0 && limits.bytes < kMinBytes)
    throw InputError("--isolate-memory " + std::to_string(static_cast<long long>(limits.bytes)) +
                     ": below the floor of 64 MiB (67108864 bytes; 0: half the memory)");
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0)
    throw InputError(std::string("--isolate: cannot fork (") + std::strerror(errno) + ")");
  if (pid == 0) {
    double bytes = limits.bytes;
    if (!(bytes > 0.0)) {
      const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
      bytes = 0.5 * static_cast<double>(pages) * static_cast<double>(size);
    }
#if !defined(__SANITIZE_ADDRESS__)
    // (An AddressSanitizer build reserves terabytes of address space: no limit applies there.)
    rlimit r{};
    r.rlim_cur = r.rlim_max = static_cast<rlim_t>(bytes);
    setrlimit(RLIMIT_AS, &r);
#endif
    ::alarm(static_cast<unsigned>(std::ceil(limits.seconds)));  // SIGALRM ends the child
    return -1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw InputError(std::string("--isolate: waitpid failed"));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  if (sig == SIGALRM)
    throw InputError(what + ": the isolated analysis took longer than " +
                     std::to_string(static_cast<long long>(limits.seconds)) +
                     " s and was stopped (a damaged file can make libhdf5 loop)");
  throw InputError(what + ": the isolated analysis was stopped by signal " + std::to_string(sig) +
                   " (" + strsignal(sig) + "): the file is damaged or not what it claims");
}

}  // namespace liqcrit::app
