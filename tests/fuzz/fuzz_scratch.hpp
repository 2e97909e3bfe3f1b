// The scratch file a fuzz target writes each input to, one per process: the path scripts/fuzz.sh
// names (LIQCRIT_FUZZ_SCRATCH, plus ".EXTENSION"), so that a run is repeatable: messages quote
// the path, and a path that changed from run to run would change the code paths the fuzzer sees
// and so the inputs it tries. Otherwise a folder of its own in /tmp, removed at exit. The first
// call fixes the extension for the process.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace liqcrit::fuzz {

inline const std::string& scratchFile(const std::string& extension) {
  static const std::string path = [&] {
    if (const char* named = std::getenv("LIQCRIT_FUZZ_SCRATCH"); named != nullptr && *named)
      return std::string(named) + "." + extension;
    char dir[] = "/tmp/liqcrit-fuzz-XXXXXX";
    if (::mkdtemp(dir) == nullptr) return "/tmp/liqcrit-fuzz-input." + extension;
    static std::string file;
    static std::string folder;
    folder = dir;
    file = folder + "/input." + extension;
    std::atexit([] {
      std::remove(file.c_str());
      ::rmdir(folder.c_str());
    });
    return file;
  }();
  return path;
}

}  // namespace liqcrit::fuzz
