// A scratch folder for a test: in the system's temporary folder, under a name that carries this
// process's id and the test's name (two suites, or two checkouts' suites, may run side by side),
// made empty on creation and removed with everything in it when the test process exits.
// LIQCRIT_KEEP_SCRATCH=1 keeps the folders, to look at a failing test's files.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace liqcrit::test {

namespace detail {

// The folders scratchDir made in this process; its destructor (at exit) removes them.
class ScratchRegistry {
 public:
  void add(const std::filesystem::path& d) {
    std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(d);
  }
  ~ScratchRegistry() {
    const char* keep = std::getenv("LIQCRIT_KEEP_SCRATCH");
    if (keep && std::string(keep) == "1") return;
    for (const auto& d : dirs_) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

inline ScratchRegistry& scratchRegistry() {
  static ScratchRegistry r;
  return r;
}

}  // namespace detail

inline std::filesystem::path scratchDir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() /
           ("liqcrit-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  detail::scratchRegistry().add(d);
  return d;
}

}  // namespace liqcrit::test
