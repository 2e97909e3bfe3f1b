// Validation (opt-in, label `validation`, ~2-3 minutes): the shipped undrained scene
// (datasets/scenes/undrained.ini) liquefies as in the paper's "Liquefaction under undrained
// conditions": sealed, the layer compacts during shear, the uniform pore pressure rises to the
// applied normal stress (Terzaghi's criterion P = sigma_n), the contact network unloads so that
// mu_a = tau / sigma_n falls to about zero, and the volumetric strain stops growing.
// The run goes through the same steps as `liqcrit simulate` (compaction, fluid stage, run file)
// and the checks read the run file back, so they test what a user gets. Prints the figures that
// docs/fluid.md quotes.
//   ctest --test-dir build/release -L validation -R UndrainedLiquefaction --output-on-failure -V
#include <gtest/gtest.h>
#include <netcdf.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../dem_support.hpp"
#include "liqcrit/sim/fluid/world_stage.hpp"
#include "liqcrit/sim/fluid_stage.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/run_file.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {
namespace {

// Liquefied (docs/physics.md section 3.6): P_mean >= 0.95 sigma_n and mu_a < 0.01 at the end.
constexpr double kPressureFraction = 0.95, kMuLiquefied = 0.01;
// "At the end": the mean over the last tenth of the shear (single records fluctuate).
constexpr double kEndWindowFraction = 0.1;
// Volumetric strain "stops growing": its net change over the second half of the shear (mean of
// the last tenth minus mean of the tenth after the middle) is less than this fraction of the
// compaction reached at the end. Not its range: a liquefied sealed layer can dilate for a
// moment, P dipping below sigma_n, and compact back (seed 1: 8e-5 and back around t = 0.06 s).
constexpr double kStrainDriftFraction = 0.1;

std::vector<double> readSeries(int nc, const char* name) {
  int id = 0, dim = 0;
  std::size_t n = 0;
  EXPECT_EQ(nc_inq_varid(nc, name, &id), NC_NOERR) << name;
  nc_inq_vardimid(nc, id, &dim);
  nc_inq_dimlen(nc, dim, &n);
  std::vector<double> v(n);
  if (n) nc_get_var_double(nc, id, v.data());
  return v;
}

double meanFrom(const std::vector<double>& v, std::size_t from) {
  double s = 0.0;
  for (std::size_t k = from; k < v.size(); ++k) s += v[k];
  return s / static_cast<double>(v.size() - from);
}

TEST(UndrainedLiquefaction, ShippedSceneReachesTerzaghiCriterion) {
  const SceneDef scene = loadScene(
      test::readFile(test::sourcePath("datasets/scenes/undrained.ini")), {}, "undrained.ini");
  World w(scene, generateLoosePacking(scene));
  const CompactionResult c = compact(w);
  ASSERT_TRUE(c.settled);
  std::unique_ptr<FluidCoupling> stage = makeFluidStage(scene, w);
  ASSERT_TRUE(stage);
  const std::string model = stage->describe();
  FluidCoupling* fluid = stage.get();
  w.setFluidCoupling(std::move(stage));
  const std::string path = testing::TempDir() + "liqcrit_undrained_validation_" +
                           std::to_string(static_cast<long>(getpid())) + ".nc";
  {
    RunFile file(path, w, formatScene(scene));
    fluid->addOutputs(file, w);
    shear(w, file);
    file.close();
  }
  int nc = 0;
  ASSERT_EQ(nc_open(path.c_str(), NC_NOWRITE, &nc), NC_NOERR);
  const std::vector<double> t = readSeries(nc, "time"), mu = readSeries(nc, "mu_a"),
                            p = readSeries(nc, "p_mean"), ev = readSeries(nc, "volumetric_strain");
  nc_close(nc);
  std::remove(path.c_str());
  ASSERT_GT(t.size(), 100u);
  ASSERT_EQ(p.size(), t.size());
  const double sigmaN = scene.shear.normal_stress;
  const std::size_t n = t.size();
  const std::size_t endFrom =
      n - std::max<std::size_t>(
              1, static_cast<std::size_t>(kEndWindowFraction * static_cast<double>(n)));
  const double pEnd = meanFrom(p, endFrom), muEnd = meanFrom(mu, endFrom);
  const double muMin = *std::min_element(mu.begin(), mu.end());
  double tLiquefied = -1.0;  // first record with P >= 0.95 sigma_n and mu_a < 0.01
  for (std::size_t k = 0; k < n && tLiquefied < 0.0; ++k)
    if (p[k] >= kPressureFraction * sigmaN && mu[k] < kMuLiquefied) tLiquefied = t[k];
  const auto [evLo, evHi] = std::minmax_element(ev.begin() + static_cast<long>(n / 2), ev.end());
  const double range = *evHi - *evLo;
  const std::size_t window = n - endFrom;
  double middle = 0.0;
  for (std::size_t k = n / 2; k < n / 2 + window; ++k) middle += ev[k];
  middle /= static_cast<double>(window);
  const double drift = meanFrom(ev, endFrom) - middle;
  std::printf(
      "undrained layer (%s): compaction porosity %.4f; first P >= %.2f sigma_n with mu_a < %.2f "
      "at t = %.4g s; over the last %.3g s: P_mean / sigma_n = %.4f, mu_a = %.5f; min mu_a = "
      "%.2e, max P / sigma_n = %.4f; volumetric strain at the end %.3e, over the second half: "
      "net change %.2e, range %.2e\n",
      model.c_str(), c.porosity, kPressureFraction, kMuLiquefied, tLiquefied, t.back() - t[endFrom],
      pEnd / sigmaN, muEnd, muMin, *std::max_element(p.begin(), p.end()) / sigmaN, ev.back(), drift,
      range);
  EXPECT_GE(pEnd, kPressureFraction * sigmaN);
  EXPECT_LT(muEnd, kMuLiquefied);
  EXPECT_GT(tLiquefied, 0.0);
  EXPECT_LT(ev.back(), 0.0);  // it liquefied by compacting
  EXPECT_LT(std::abs(drift), kStrainDriftFraction * std::abs(ev.back()));
}

}  // namespace
}  // namespace liqcrit::sim
