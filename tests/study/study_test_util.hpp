// Helpers for the study library's tests: a per-test scratch folder and a small base scene.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace liqcrit::test {

// A fresh folder per test (process id and test name), removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name =
        info ? std::string(info->test_suite_name()) + "." + info->name() : "study";
    dir_ = std::filesystem::temp_directory_path() /
           ("liqcrit-study-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  // Writes `text` to `name` in the folder; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return file(name);
  }

 private:
  std::filesystem::path dir_;
};

// A small, valid base scene (20 x 6 grains, drained), as in tests/apps/test_study.cpp.
inline constexpr const char* kSmallScene =
    "seed = 3\n[grains]\ncolumns = 20\nrows = 6\n"
    "[shear]\nduration = 4e-3\ncompaction_window = 5e-4\n"
    "compaction_max_time = 0.01\ncompaction_speed = 3\n"
    "[fluid]\nmodel = grid\nboundary = drained\npermeability = 1e-14\n"
    "[output]\nseries_interval = 1e-4\nframe_interval = 1e-3\n";

}  // namespace liqcrit::test
