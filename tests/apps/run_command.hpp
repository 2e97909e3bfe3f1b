// Runs the liqcrit executable (or any shell command) and captures its exit code and output.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scratch_dir.hpp"

namespace liqcrit::test {

struct CommandResult {
  int exitCode = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `command` from inside `dir` (the test's scratch directory), so that whatever it writes
// with a relative name stays there.
inline CommandResult runShell(const std::string& command, const std::filesystem::path& dir) {
  const auto out = dir / "cmd.out", err = dir / "cmd.err";
  const std::string full = "cd '" + dir.string() + "' && " + command + " >" + out.string() + " 2>" +
                           err.string() + " </dev/null";
  const int status = std::system(full.c_str());
  CommandResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline std::string sourceDir() {
  const char* s = std::getenv("LIQCRIT_SOURCE_DIR");
  return s ? s : ".";
}

inline bool havePython(const std::string& modules) {
  return std::system(("/usr/bin/python3 -c 'import " + modules + "' >/dev/null 2>&1").c_str()) == 0;
}

// The error contract for bad input: exit code 2, exactly one line on stderr, naming `needle`,
// and no uncaught exception.
inline void expectOneLineError(const CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "message lacks '" << needle << "': " << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
}

}  // namespace liqcrit::test
