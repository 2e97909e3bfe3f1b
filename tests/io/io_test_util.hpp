// Helpers for the I/O tests: a per-test temporary directory, running other tools (ncgen,
// /usr/bin/python3 with xarray/h5py) to make files, and checking InputError messages.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "liqcrit/error.hpp"

namespace liqcrit::test {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "io";
    dir_ = std::filesystem::temp_directory_path() /
           ("liqcrit-io-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs a shell command with output to `log`; returns the exit status.
inline int runLogged(const std::string& command, const std::string& log) {
  return std::system((command + " >'" + log + "' 2>&1").c_str());
}

inline bool haveTool(const std::string& tool) {
  return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0;
}

// Debian's python3 (the pyenv python on PATH lacks the modules).
inline bool havePythonModule(const std::string& module) {
  return std::system(("/usr/bin/python3 -c 'import " + module + "' >/dev/null 2>&1").c_str()) == 0;
}

// Makes a netCDF file from CDL text with ncgen; kind is "nc3" (classic), "nc6" (64-bit
// offset) or "nc4". Fails the test if ncgen fails.
inline std::string ncgen(const TempDir& dir, const std::string& name, const std::string& cdl,
                         const std::string& kind) {
  const std::string cdlPath = dir.file(name + ".cdl"), out = dir.file(name + ".nc");
  writeText(cdlPath, cdl);
  const int rc = runLogged("ncgen -k " + kind + " -o '" + out + "' '" + cdlPath + "'",
                           dir.file(name + ".log"));
  EXPECT_EQ(rc, 0) << "ncgen failed: " << readBytes(dir.file(name + ".log"));
  return out;
}

inline int runPython(const TempDir& dir, const std::string& name, const std::string& script) {
  const std::string py = dir.file(name + ".py");
  writeText(py, script);
  const int rc = runLogged("cd '" + dir.file("") + "' && /usr/bin/python3 '" + py + "'",
                           dir.file(name + ".log"));
  EXPECT_EQ(rc, 0) << "python failed: " << readBytes(dir.file(name + ".log"));
  return rc;
}

// The message of the InputError that f throws ("" and a test failure if none is thrown).
inline std::string inputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return "";
}

// A user-facing message: one line, starting with the file path, naming what is wrong.
inline void expectMessage(const std::string& message, const std::string& path,
                          std::initializer_list<std::string> mentions) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.rfind(path, 0), 0u) << "message does not start with the path: " << message;
  for (const auto& m : mentions)
    EXPECT_NE(message.find(m), std::string::npos) << "message lacks '" << m << "': " << message;
}

}  // namespace liqcrit::test
