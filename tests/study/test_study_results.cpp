// Per-variant result texts (exact round trip, malformed texts refused), the summary of a small
// run file written with io::RunWriter (hand-counted events and mean mu_a), and the index.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/study/study_results.hpp"
#include "study_test_util.hpp"

namespace liqcrit::test {
namespace {

using study::RunSummary;
using study::VariantResult;
using study::VariantStatus;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Equal, or both NaN.
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

VariantResult sampleResult() {
  VariantResult r;
  r.status = VariantStatus::kFailed;
  r.error = "scene: contact.friction = -1: must be >= 0\nsecond line";
  r.wallSeconds = 1.0 / 3.0;
  r.summary.meanMuA = 0.1;
  r.summary.eventCount = 2.0;
  r.summary.timeMaxAbove = kNaN;
  r.summary.planar[0] = 0.25;
  r.summary.planar[1] = 1e-300;
  r.summary.planar[2] = -0.0;
  r.summary.surface[0] = 0.7;
  r.summary.surface[1] = std::nextafter(0.7, 1.0);
  r.summary.surface[2] = kNaN;
  return r;
}

TEST(StudyResults, ResultTextRoundTripIsExact) {
  const VariantResult in = sampleResult();
  const std::string text = study::formatResult(in);
  EXPECT_EQ(text.rfind("liqcrit-variant 1\nstatus failed\n", 0), 0u) << text;
  VariantResult out;
  ASSERT_TRUE(study::parseResult(text, out)) << text;
  EXPECT_EQ(out.status, VariantStatus::kFailed);
  // The error stays one line.
  EXPECT_EQ(out.error, "scene: contact.friction = -1: must be >= 0 second line");
  EXPECT_EQ(out.wallSeconds, in.wallSeconds);
  EXPECT_EQ(out.summary.meanMuA, in.summary.meanMuA);
  EXPECT_EQ(out.summary.eventCount, in.summary.eventCount);
  EXPECT_TRUE(same(out.summary.timeMaxAbove, in.summary.timeMaxAbove));
  for (int q = 0; q < 3; ++q) {
    EXPECT_TRUE(same(out.summary.planar[q], in.summary.planar[q])) << q;
    EXPECT_TRUE(same(out.summary.surface[q], in.summary.surface[q])) << q;
  }
  EXPECT_TRUE(std::signbit(out.summary.planar[2]));
  // Formatting what was parsed gives the same text back.
  VariantResult done = in;
  done.status = VariantStatus::kDone;
  done.error.clear();
  VariantResult back;
  ASSERT_TRUE(study::parseResult(study::formatResult(done), back));
  EXPECT_EQ(study::formatResult(back), study::formatResult(done));
  EXPECT_EQ(back.status, VariantStatus::kDone);
}

TEST(StudyResults, MalformedResultTextIsRefused) {
  const std::string good = study::formatResult(sampleResult());
  VariantResult r;
  EXPECT_FALSE(study::parseResult("", r));
  EXPECT_FALSE(study::parseResult("liqcrit-variant 2\n" + good.substr(good.find('\n') + 1), r));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_FALSE(study::parseResult(replaced("status failed", "status maybe"), r));
  EXPECT_FALSE(study::parseResult(replaced("wall_seconds ", "wall_seconds x"), r));
  EXPECT_FALSE(study::parseResult(replaced("mean_mu_a", "mean_mu_b"), r));
  // A truncated text (a surface value missing) is refused.
  EXPECT_FALSE(study::parseResult(good.substr(0, good.rfind("surface")), r));
  EXPECT_TRUE(study::parseResult(good, r));
}

// Studies before kills were retried wrote a variant killed by a signal as failed; --resume
// never ran it again.
TEST(StudyResults, AnOldResultKilledBySignalReadsAsPending) {
  VariantResult killed = sampleResult();
  killed.error = "killed by signal 9";
  VariantResult r;
  ASSERT_TRUE(study::parseResult(study::formatResult(killed), r));
  EXPECT_EQ(r.status, VariantStatus::kPending);
  EXPECT_EQ(r.error, "killed by signal 9");
  // A variant that failed on its own stays failed, whatever its message mentions.
  killed.error = "scene: a line that says killed by signal 9";
  ASSERT_TRUE(study::parseResult(study::formatResult(killed), r));
  EXPECT_EQ(r.status, VariantStatus::kFailed);
}

// A run file with series only (no pressure maps): time, mu_a and, unless dry, p_max.
void writeRun(const std::string& path, const std::vector<double>& mu,
              const std::vector<double>& pmax, double sigmaN, const std::string& sigmaNUnits) {
  io::RunWriter w(path, "run");
  w.addDimension("time", 0);
  for (const char* name : {"time", "mu_a", "p_max"}) {
    if (std::string(name) == "p_max" && pmax.empty()) continue;
    io::VariableSpec v;
    v.name = name;
    v.dims = {"time"};
    w.addVariable(v);
  }
  w.setAttribute("sigma_n", sigmaN);
  if (!sigmaNUnits.empty()) w.setAttribute("sigma_n_units", sigmaNUnits);
  for (std::size_t k = 0; k < mu.size(); ++k) {
    w.writeRecord("time", k, std::vector<double>{1e-4 * static_cast<double>(k)});
    w.writeRecord("mu_a", k, std::vector<double>{mu[k]});
    if (!pmax.empty()) w.writeRecord("p_max", k, std::vector<double>{pmax[k]});
  }
  w.close();
}

TEST(StudyResults, SummaryOfASmallRun) {
  ScratchDir dir;
  // Two events: records 1-2 and record 4 are below mu_a = 0.01 (record 3 ends the first).
  const std::vector<double> mu = {0.3, 0.005, 0.002, 0.2, 0.008, 0.4};
  // p_max >= sigma_n = 1e5 Pa at records 1, 2 and 4 (equality counts).
  const std::vector<double> pmax = {5e4, 1e5, 2e5, 9e4, 1.5e5, 0.0};
  writeRun(dir.file("run.nc"), mu, pmax, 1e5, "");
  const RunSummary s = study::summariseRun(dir.file("run.nc"));
  EXPECT_EQ(s.eventCount, 2.0);
  EXPECT_NEAR(s.meanMuA, 0.915 / 6.0, 1e-15);
  EXPECT_NEAR(s.timeMaxAbove, 3e-4, 1e-15);  // 3 records x the series interval 1e-4 s
  for (int q = 0; q < 3; ++q) {              // no pressure maps: no planes, no surfaces
    EXPECT_TRUE(std::isnan(s.planar[q])) << q;
    EXPECT_TRUE(std::isnan(s.surface[q])) << q;
  }
}

TEST(StudyResults, SummaryResolvesSigmaNUnits) {
  ScratchDir dir;
  // sigma_n = 0.1 MPa: only p_max = 2e5 Pa reaches it.
  writeRun(dir.file("run.nc"), {0.3, 0.3}, {9e4, 2e5}, 0.1, "MPa");
  EXPECT_NEAR(study::summariseRun(dir.file("run.nc")).timeMaxAbove, 1e-4, 1e-15);
}

TEST(StudyResults, SummaryOfADryRunHasNoPressureMetrics) {
  ScratchDir dir;
  writeRun(dir.file("dry.nc"), {0.009, 0.3, 0.009}, {}, 1e5, "");
  const RunSummary s = study::summariseRun(dir.file("dry.nc"));
  EXPECT_EQ(s.eventCount, 2.0);
  EXPECT_NEAR(s.meanMuA, 0.318 / 3.0, 1e-15);
  EXPECT_TRUE(std::isnan(s.timeMaxAbove));
}

TEST(StudyResults, SummaryOfAMissingRunNamesIt) {
  ScratchDir dir;
  try {
    study::summariseRun(dir.file("none.nc"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "run " + dir.file("none.nc") + ": cannot open");
  }
}

TEST(StudyResults, VariantStemNumbersFromZero) {
  EXPECT_EQ(study::variantStem("out", 7), "out/variant_0007");
  EXPECT_EQ(study::variantStem("out", 12345), "out/variant_12345");
}

TEST(StudyResults, IndexHoldsEveryVariant) {
  ScratchDir dir;
  study::StudyDef st;
  st.path = "s.ini";
  st.scenePath = "small.ini";
  st.axes = {{"seed", {"1", "2"}}, {"fluid.model", {"grid", "none"}}};
  std::vector<study::Variant> variants(2);
  std::vector<VariantResult> results(2);
  for (std::size_t v = 0; v < 2; ++v) {
    variants[v].index = v;
    variants[v].params = {{"seed", st.axes[0].values[v]}, {"fluid.model", st.axes[1].values[v]}};
    variants[v].overrides = {"seed=" + st.axes[0].values[v]};
    variants[v].cost.steps = 100.0 * static_cast<double>(v + 1);
  }
  results[0].status = VariantStatus::kDone;
  results[0].summary.meanMuA = 0.25;
  results[1].status = VariantStatus::kFailed;
  results[1].summary.meanMuA = 0.5;  // not reported: the variant failed
  study::writeStudyIndex(dir.path().string(), st, variants, results);
  EXPECT_FALSE(std::filesystem::exists(dir.file("study.nc.partial")));
  const io::RunReader index(dir.file("study.nc"));
  EXPECT_EQ(index.schema(), "study");
  EXPECT_EQ(index.textAttribute("combine"), "product");
  EXPECT_EQ(index.textAttribute("base_scene"), "small.ini");
  EXPECT_EQ(index.series("seed"), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(index.series("status"), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(index.series("estimated_steps"), (std::vector<double>{100.0, 200.0}));
  const std::vector<double> mu = index.series("mean_mu_a").value();
  ASSERT_EQ(mu.size(), 2u);
  EXPECT_EQ(mu[0], 0.25);
  EXPECT_TRUE(std::isnan(mu[1]));
  EXPECT_TRUE(index.hasVariable("fluid.model"));
  EXPECT_TRUE(index.hasVariable("surface_best_q90"));
}

}  // namespace
}  // namespace liqcrit::test
