// A scratch file for a test: in the test's temporary folder, under a name that carries this
// process's id (two suites, or two checkouts' suites, may run side by side), and removed, with
// a resumable run's `.partial` and checkpoint beside it, when the object goes out of scope.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace liqcrit::test {

class ScratchFile {
 public:
  // stem "run.nc" -> TEMPDIR/liqcrit_<pid>_run.nc
  explicit ScratchFile(const std::string& stem)
      : path_(testing::TempDir() + "liqcrit_" + std::to_string(::getpid()) + "_" + stem) {}
  ~ScratchFile() {
    for (const char* suffix : {"", ".partial", ".checkpoint"})
      std::remove((path_ + suffix).c_str());
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace liqcrit::test
