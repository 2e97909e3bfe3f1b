// Scene keys (parse, override, validate every problem at once), packing text, the run file
// (incremental netCDF-4 that survives an interrupted run), and determinism.
#include <gtest/gtest.h>
#include <netcdf.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/run_file.hpp"
#include "liqcrit/sim/world.hpp"
#include "scratch_file.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim {
namespace {

std::string errorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    loadScene(text, sets, "t.ini");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, ShippedDrySceneIsValidAndIsThePapersLayer) {
  const std::string text = test::readFile(test::sourcePath("datasets/scenes/dry.ini"));
  ASSERT_FALSE(text.empty());
  const SceneDef s = loadScene(text, {}, "dry.ini");
  EXPECT_EQ(s.grains.columns * s.grains.rows, 1680);
  EXPECT_EQ(s.shear.normal_stress, 2.4e6);
  EXPECT_EQ(s.shear.velocity, 0.76);
  EXPECT_EQ(s.fluid.model, FluidModel::kNone);
  EXPECT_EQ(s.grains.gravity, 0.0);
}

TEST(Scene, FormatThenParseIsIdentity) {
  SceneDef s;
  s.seed = 123456789012345ull;
  s.contact.friction = 0.123456789;
  s.fluid.model = FluidModel::kGrid;
  s.fluid.permeability_carman_kozeny = false;
  s.fluid.permeability = 1e-14;
  s.output.packing = "a b.txt";
  const std::string text = formatScene(s);
  const SceneDef back = loadScene(text, {}, "x");
  EXPECT_EQ(formatScene(back), text);
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.contact.friction, s.contact.friction);
  EXPECT_EQ(back.fluid.permeability, 1e-14);
  EXPECT_EQ(back.output.packing, "a b.txt");
  for (const std::string& key : sceneKeys()) {  // every key is written, under its section
    const std::string name = key.substr(key.find('.') + 1);
    EXPECT_NE(("\n" + text).find("\n" + name + " = "), std::string::npos) << key;
  }
}

TEST(Scene, SetOverridesEveryKindOfKey) {
  const SceneDef s = loadScene("seed = 3\n[shear]\nduration = 1\n",
                               {"seed=9", "shear.duration=0.25", "fluid.model=grid",
                                "fluid.boundary=drained", "fluid.permeability=1e-9"},
                               "x");
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.shear.duration, 0.25);
  EXPECT_EQ(s.fluid.model, FluidModel::kGrid);
  EXPECT_EQ(s.fluid.boundary, FluidBoundary::kDrained);
  EXPECT_FALSE(s.fluid.permeability_carman_kozeny);
}

TEST(Scene, EveryProblemIsReportedAtOnce) {
  const std::string msg = errorOf(
      "[grains]\ncolour = red\ndensity = heavy\n[contact]\nfriction = -1\n[fluid]\nmodel = magic\n",
      {"shear.velocity=fast", "nonsense"});
  EXPECT_NE(msg.find("t.ini"), std::string::npos);
  EXPECT_NE(msg.find("6 problems"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'grains.colour'"), std::string::npos);
  EXPECT_NE(msg.find("grains.density = 'heavy': not a number"), std::string::npos);
  EXPECT_NE(msg.find("contact.friction = -1"), std::string::npos);
  EXPECT_NE(msg.find("fluid.model = 'magic': expected none|lumped|grid|auto"), std::string::npos);
  EXPECT_NE(msg.find("--set shear.velocity"), std::string::npos);
  EXPECT_NE(msg.find("--set 'nonsense'"), std::string::npos);
  EXPECT_EQ(msg.find('\n'), std::string::npos);  // one line
}

// A line holding a Boost.Program_options placeholder is reported by its number, not echoed (its
// error's own message would substitute the line into itself forever).
TEST(Scene, ALineHoldingABoostPlaceholderIsASyntaxErrorByItsNumber) {
  const std::string msg = errorOf("[grains]\n%invalid_line%\n", {});
  EXPECT_NE(msg.find("syntax: line 2 is not 'key = value' or '[section]'"), std::string::npos)
      << msg;
  EXPECT_EQ(msg.find("%invalid_line%"), std::string::npos) << msg;
}

// Times and pressures take units as the command line's do; a typo gets the nearest keys.
TEST(Scene, TimesAndPressuresTakeUnitsAndTyposGetASuggestion) {
  const SceneDef s =
      loadScene("[shear]\nduration = 20 ms\nnormal_stress = 2.4 MPa\n",
                {"output.series_interval=0.1 ms", "contact.time_step=2e-7"}, "t.ini");
  EXPECT_DOUBLE_EQ(s.shear.duration, 0.02);
  EXPECT_DOUBLE_EQ(s.shear.normal_stress, 2.4e6);
  EXPECT_DOUBLE_EQ(s.output.series_interval, 1e-4);
  EXPECT_DOUBLE_EQ(s.contact.time_step, 2e-7);
  const std::string msg = errorOf("[shear]\nduration = fast\n", {"grains.colums=3"});
  EXPECT_NE(msg.find("shear.duration = 'fast': not a time (seconds, or a number with a unit: "
                     "'0.02 s', '20 ms')"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("unknown key 'grains.colums'; did you mean grains.columns?"),
            std::string::npos)
      << msg;
}

TEST(Scene, TimeStepAboveTheStabilityLimitIsRefusedNamingTheLimit) {
  const ContactScales sc = deriveScales(SceneDef{});
  EXPECT_LT(sc.timeStep, sc.stabilityLimit);
  const std::string tooBig = std::to_string(2.0 * sc.stabilityLimit);
  const std::string msg = errorOf("", {"contact.time_step=" + tooBig});
  EXPECT_NE(msg.find("stability limit"), std::string::npos) << msg;
  char limit[64];
  std::snprintf(limit, sizeof limit, "%.6g", sc.stabilityLimit);
  EXPECT_NE(msg.find(std::string(limit).substr(0, 5)), std::string::npos) << msg << " " << limit;
  EXPECT_NE(errorOf("", {"contact.steps_per_contact=1"}).find("stability limit"),
            std::string::npos);
  EXPECT_EQ(errorOf("", {"contact.time_step=" + std::to_string(0.5 * sc.stabilityLimit)}), "");
}

TEST(Packing, TextRoundTripIsExact) {
  const SceneDef scene = test::smallLayerScene();
  Packing p = generateLoosePacking(scene);
  p.topVz = -0.123;
  const Packing q = parsePacking(formatPacking(p), "mem");
  ASSERT_EQ(q.grains.size(), p.grains.size());
  EXPECT_EQ(q.topZ, p.topZ);
  EXPECT_EQ(q.topVz, p.topVz);
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    EXPECT_EQ(q.grains[k].x, p.grains[k].x);
    EXPECT_EQ(q.grains[k].vz, p.grains[k].vz);
    EXPECT_EQ(q.grains[k].radius, p.grains[k].radius);
    EXPECT_EQ(q.grains[k].kind, p.grains[k].kind);
  }
  EXPECT_THROW(parsePacking("liqcrit-packing 1\nlx 1\n", "bad"), InputError);
}

TEST(Packing, DiametersFollowTheClippedGaussian) {
  GrainsDef g;
  const std::vector<double> d = drawDiameters(g, 1, 1, 20000);
  double mean = 0.0;
  for (double v : d) {
    EXPECT_GE(v, g.diameter_min);
    EXPECT_LE(v, g.diameter_max);
    mean += v / static_cast<double>(d.size());
  }
  // sd = mean = 1 mm truncated to [0.8, 1.2] mm is nearly uniform: mean ~ 1 mm.
  EXPECT_NEAR(mean, 1e-3, 5e-6);
  g.size_clip = SizeClip::kClamp;
  const std::vector<double> c = drawDiameters(g, 1, 1, 20000);
  std::size_t atBounds = 0;
  for (double v : c) atBounds += (v == g.diameter_min || v == g.diameter_max);
  EXPECT_NEAR(static_cast<double>(atBounds) / 20000.0, 0.84, 0.01);  // P(|N(0,1)| > 0.2)
}

// Reads one double variable of a netCDF file.
std::vector<double> readVar(int nc, const char* name) {
  int id, ndims;
  EXPECT_EQ(nc_inq_varid(nc, name, &id), NC_NOERR) << name;
  nc_inq_varndims(nc, id, &ndims);
  std::vector<int> dims(ndims);
  nc_inq_vardimid(nc, id, dims.data());
  std::size_t total = 1;
  for (int d : dims) {
    std::size_t len;
    nc_inq_dimlen(nc, d, &len);
    total *= len;
  }
  std::vector<double> v(total);
  if (total) nc_get_var_double(nc, id, v.data());
  return v;
}

TEST(RunWriter, InterruptedWriterLeavesEveryRecordSoFar) {
  const liqcrit::test::ScratchFile scratch("interrupted.nc");
  const std::string& path = scratch.path();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    io::RunWriter w(path, "run");
    w.addDimension("time", 0);
    io::VariableSpec v;
    v.name = "mu_a";
    v.dims = {"time"};
    v.units = "1";
    w.addVariable(v);
    w.setAttribute("seed", 7LL);
    for (int k = 0; k < 5; ++k) {
      w.writeRecord("mu_a", static_cast<std::size_t>(k), {{0.1 * k}});
      w.sync();
    }
    _exit(0);  // killed: no close, no destructors
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  int nc;
  ASSERT_EQ(nc_open(path.c_str(), NC_NOWRITE, &nc), NC_NOERR);
  const std::vector<double> mu = readVar(nc, "mu_a");
  ASSERT_EQ(mu.size(), 5u);
  EXPECT_DOUBLE_EQ(mu[4], 0.4);
  long long seed = 0;
  EXPECT_EQ(nc_get_att_longlong(nc, NC_GLOBAL, "seed", &seed), NC_NOERR);
  EXPECT_EQ(seed, 7);
  nc_close(nc);
}

// The small named scene: compaction (one thread) then 2 ms of shear from that packing with
// `threads` threads; returns the state hash; optionally writes the run file.
std::uint64_t runSmallScene(int threads, const std::string& out = "", double duration = 2e-3,
                            bool grainSnapshots = true) {
  SceneDef scene = test::smallLayerScene();
  scene.output.grain_snapshots = grainSnapshots;
  static const Packing prepared = [&] {
    World w(scene, generateLoosePacking(scene));
    compact(w);
    return w.packing();
  }();
  WorldOptions o;
  o.threads = threads;
  o.parallelMinItems = 0;  // exercise the threaded loops even on this small layer
  scene.shear.duration = duration;
  World w(scene, prepared, o);
  std::unique_ptr<RunFile> file;
  ShearObserver none;
  if (!out.empty()) file = std::make_unique<RunFile>(out, w, formatScene(scene));
  shear(w, file ? static_cast<ShearObserver&>(*file) : none);
  return w.stateHash();
}

// Golden hash of the small layer scene after compaction and 2 ms of shear (x86-64, gcc,
// -ffp-contract=off). A change means results changed: check why before updating it.
constexpr std::uint64_t kSmallSceneGoldenHash = 12984447926506659651ull;

TEST(Determinism, SameSeedGivesBitIdenticalStateForAnyThreadCount) {
  const std::uint64_t a = runSmallScene(1), b = runSmallScene(1);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, kSmallSceneGoldenHash) << "hash " << a;
  // Threads: a shorter shear (a parallel region per loop is slow when the cores are shared).
  EXPECT_EQ(runSmallScene(1, "", 4e-4), runSmallScene(2, "", 4e-4));
  // A different seed gives a different state (the hash is not blind).
  SceneDef other = test::smallLayerScene();
  other.seed = 43;
  World w(other, generateLoosePacking(other));
  EXPECT_NE(
      w.stateHash(),
      World(test::smallLayerScene(), generateLoosePacking(test::smallLayerScene())).stateHash());
}

// upper_momentum_x: the sum of m v_x over the free grains above the walls' mid-height, recomputed
// from a snapshot of a sheared layer (masses rho pi r^2 per unit depth; wall grains sit on the
// wall lines).
TEST(LayerDiagnostics, UpperMomentumIsTheUpperFreeGrainsMomentum) {
  SceneDef scene = test::smallLayerScene();
  World w(scene, generateLoosePacking(scene));
  compact(w);
  scene.shear.duration = 5e-4;
  World sheared(scene, w.packing());
  ShearObserver none;
  shear(sheared, none);
  const GrainSnapshot g = sheared.snapshot();
  double bottom = 0, top = 0;
  for (std::size_t k = 0; k < g.kind.size(); ++k) {
    if (g.kind[k] == 1) bottom = g.z[k];
    if (g.kind[k] == 2) top = g.z[k];
  }
  const double mid = 0.5 * (bottom + top);
  double px = 0, scale = 0, below = 0;
  for (std::size_t k = 0; k < g.kind.size(); ++k) {
    if (g.kind[k] != 0) continue;
    const double m = scene.grains.density * std::numbers::pi * g.radius[k] * g.radius[k];
    scale += std::abs(m * g.vx[k]);
    if (g.z[k] > mid)
      px += m * g.vx[k];
    else
      below += m * g.vx[k];
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_NEAR(sheared.diagnostics().upperMomentumX, px, liqcrit::test::kExactRel * scale);
  // The shear drives the upper half along +x faster than the lower half.
  EXPECT_GT(px, below);
}

TEST(RunFile, HoldsTheContractVariablesAndAttributes) {
  const liqcrit::test::ScratchFile scratch("small_run.nc");
  const std::string& path = scratch.path();
  runSmallScene(1, path);
  int nc;
  ASSERT_EQ(nc_open(path.c_str(), NC_NOWRITE, &nc), NC_NOERR);
  for (const char* v :
       {"time", "mu_a", "shear_stress", "normal_stress", "wall_height", "porosity",
        "volumetric_strain", "kinetic_energy", "coordination_number", "upper_momentum_x"})
    EXPECT_EQ(readVar(nc, v).size(), 20u) << v;
  EXPECT_EQ(readVar(nc, "frame_time").size(), 3u);
  const std::vector<double> mu = readVar(nc, "mu_a");
  for (double m : mu) EXPECT_TRUE(std::isfinite(m));
  for (const char* a : {"time_step", "grain_count", "seed", "scene", "sigma_n"}) {
    int id;
    EXPECT_EQ(nc_inq_attid(nc, NC_GLOBAL, a, &id), NC_NOERR) << a;
  }
  double sigma = 0;
  nc_get_att_double(nc, NC_GLOBAL, "sigma_n", &sigma);
  EXPECT_EQ(sigma, 2.4e6);
  nc_close(nc);
}

// output.grain_snapshots = false: the frames keep their times (and, with a fluid, the maps) but
// no grain variables; the dynamics are the same.
TEST(RunFile, FramesWithoutGrainSnapshots) {
  const liqcrit::test::ScratchFile withFile("small_run_grains.nc"),
      withoutFile("small_run_nograins.nc");
  const std::string &with = withFile.path(), &without = withoutFile.path();
  EXPECT_EQ(runSmallScene(1, with, 2e-3, true), runSmallScene(1, without, 2e-3, false));
  int a, b, id;
  ASSERT_EQ(nc_open(with.c_str(), NC_NOWRITE, &a), NC_NOERR);
  ASSERT_EQ(nc_open(without.c_str(), NC_NOWRITE, &b), NC_NOERR);
  EXPECT_EQ(readVar(a, "frame_time"), readVar(b, "frame_time"));
  EXPECT_EQ(readVar(a, "mu_a"), readVar(b, "mu_a"));
  EXPECT_EQ(nc_inq_varid(a, "grain_x", &id), NC_NOERR);
  EXPECT_NE(nc_inq_varid(b, "grain_x", &id), NC_NOERR);
  nc_close(a);
  nc_close(b);
  EXPECT_FALSE(loadScene("", {"output.grain_snapshots=false"}, "x").output.grain_snapshots);
  EXPECT_TRUE(loadScene("", {}, "x").output.grain_snapshots);
  std::vector<std::string> problems;
  parseScene("[output]\ngrain_snapshots = maybe\n", {}, problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("output.grain_snapshots"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace liqcrit::sim
