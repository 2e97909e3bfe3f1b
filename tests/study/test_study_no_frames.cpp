// A fluid run written with output.frame_interval = 0 declares its pressure maps over a frame
// dimension of length 0. The study's summary of it must give its series statistics and NaN for
// the frame statistics, not fail (docs/work-precision.md "Frame interval"); the control, the
// same file with one frame, gets finite plane and surface values.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/study/study_results.hpp"
#include "study_test_util.hpp"

namespace liqcrit::test {
namespace {

// Series time, mu_a, p_max over 3 records; pore_pressure (frame, z, x) with `frames` frames of
// a 4 x 3 map (P = 2e5 Pa in the middle rows, 0 elsewhere; sigma_n = 1e5 Pa).
void writeFluidRun(const std::string& path, std::size_t frames) {
  io::RunWriter w(path, "run");
  w.addDimension("time", 0);
  w.addDimension("frame", 0);
  w.addDimension("z", 4);
  w.addDimension("x", 3);
  for (const char* name : {"time", "mu_a", "p_max"}) {
    io::VariableSpec v;
    v.name = name;
    v.dims = {"time"};
    w.addVariable(v);
  }
  io::VariableSpec ft;
  ft.name = "frame_time";
  ft.dims = {"frame"};
  w.addVariable(ft);
  for (const char* name : {"z", "x"}) {
    io::VariableSpec v;
    v.name = name;
    v.dims = {name};
    w.addVariable(v);
  }
  io::VariableSpec p;
  p.name = "pore_pressure";
  p.dims = {"frame", "z", "x"};
  w.addVariable(p);
  w.setAttribute("sigma_n", 1e5);
  w.write("z", std::vector<double>{0.5e-3, 1.5e-3, 2.5e-3, 3.5e-3});
  w.write("x", std::vector<double>{0.5e-3, 1.5e-3, 2.5e-3});
  const std::vector<double> mu = {0.3, 0.005, 0.3}, pmax = {5e4, 2e5, 5e4};
  for (std::size_t k = 0; k < mu.size(); ++k) {
    w.writeRecord("time", k, std::vector<double>{1e-4 * static_cast<double>(k)});
    w.writeRecord("mu_a", k, std::vector<double>{mu[k]});
    w.writeRecord("p_max", k, std::vector<double>{pmax[k]});
  }
  std::vector<double> map(12, 0.0);
  for (std::size_t c = 3; c < 9; ++c) map[c] = 2e5;
  for (std::size_t f = 0; f < frames; ++f) {
    w.writeRecord("frame_time", f, std::vector<double>{1e-4 * static_cast<double>(f)});
    w.writeRecord("pore_pressure", f, map);
  }
  w.close();
}

TEST(StudyNoFrames, AFluidRunWithoutFramesIsSummarisedWithNaNFrameStatistics) {
  ScratchDir dir;
  writeFluidRun(dir.file("noframes.nc"), 0);
  const study::RunSummary s = study::summariseRun(dir.file("noframes.nc"));
  EXPECT_EQ(s.eventCount, 1.0);
  EXPECT_NEAR(s.meanMuA, 0.605 / 3.0, 1e-15);
  EXPECT_NEAR(s.timeMaxAbove, 1e-4, 1e-15);  // one record x the series interval
  for (int q = 0; q < 3; ++q) {
    EXPECT_TRUE(std::isnan(s.planar[q])) << q;
    EXPECT_TRUE(std::isnan(s.surface[q])) << q;
  }
}

TEST(StudyNoFrames, TheSameRunWithAFrameHasFrameStatistics) {
  ScratchDir dir;
  writeFluidRun(dir.file("oneframe.nc"), 1);
  const study::RunSummary s = study::summariseRun(dir.file("oneframe.nc"));
  EXPECT_EQ(s.eventCount, 1.0);
  for (int q = 0; q < 3; ++q) {
    EXPECT_TRUE(std::isfinite(s.planar[q])) << q;
    EXPECT_TRUE(std::isfinite(s.surface[q])) << q;
  }
}

}  // namespace
}  // namespace liqcrit::test
