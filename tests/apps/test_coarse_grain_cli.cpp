// `--coarse-grain` end to end: analyze states the scale in its table header, JSON and netCDF and
// its criteria read the filtered map (against numpy's own tent filter); `model` is refused in
// one line for a map without a simulator's grid discretisation; a run with the scene key
// criterion.coarse_grain = model states it, its in-run criteria equal analyze --coarse-grain
// model at the frame times, and validate states the run's scale (and refuses to pool two).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

std::string maps() {
  return sourceDir() + "/datasets/maps/";
}

TEST(CoarseGrainCli, AnalyzeStatesTheScaleAndReadsTheFilteredMap) {
  const auto d = scratchDir("coarse-grain-analyze");
  const CommandResult none = runShell(
      kExe + " analyze " + maps() + "band_series.nc --frames 30:32 --json n.json --out n.nc", d);
  ASSERT_EQ(none.exitCode, 0) << none.err;
  EXPECT_NE(none.out.find("; coarse-graining: none;"), std::string::npos) << none.out;
  const CommandResult r = runShell(kExe + " analyze " + maps() +
                                       "band_series.nc --frames 30:32 --coarse-grain '4 mm' "
                                       "--json c.json --out c.nc --figure c.svg",
                                   d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("; coarse-graining: tent in z, FWHM 4 mm;"), std::string::npos) << r.out;
  EXPECT_NE(slurp(d / "c.svg").find("coarse-grained: tent in z, FWHM 4 mm"), std::string::npos);
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  // The tent filter written again in numpy from its definition (docs/physics.md 3.7).
  std::ofstream(d / "check.py")
      << "import json, netCDF4, numpy as np\n"
         "src = netCDF4.Dataset('" +
             maps() +
             "band_series.nc')\n"
             "z = np.asarray(src['z'][:], float); P = np.asarray(src['pore_pressure'][:], float)\n"
             "w = np.maximum(0.0, 1.0 - np.abs(z[:, None] - z[None, :]) / 0.004)\n"
             "w /= w.sum(axis=1, keepdims=True)\n"
             "c = json.load(open('c.json')); n = json.load(open('n.json'))\n"
             "assert c['coarse_grain'] == {'method': 'length', 'length': 0.004,\n"
             "                             'description': 'tent in z, FWHM 4 mm'}, "
             "c['coarse_grain']\n"
             "assert n['coarse_grain']['method'] == 'none' and n['coarse_grain']['length'] is "
             "None\n"
             "nc = netCDF4.Dataset('c.nc'); nn = netCDF4.Dataset('n.nc')\n"
             "assert nc.coarse_grain == 'length' and nc.coarse_grain_length == 0.004\n"
             "assert nc.coarse_grain_description == 'tent in z, FWHM 4 mm'\n"
             "assert nn.coarse_grain == 'none' and 'coarse_grain_length' not in nn.ncattrs()\n"
             "for f in c['frames']:\n"
             "    s = w @ P[f['index']]\n"
             "    best = s.mean(axis=1).max()\n"
             "    assert abs(f['planar']['best_average'] - best) <= 1e-9 * best, (f['index'], "
             "best)\n"
             "    assert abs(f['max'] - s.max()) <= 1e-9 * s.max()\n"
             "print('ok')\n";
  const CommandResult py = runShell("/usr/bin/python3 check.py", d);
  EXPECT_EQ(py.exitCode, 0) << py.out << py.err;
}

TEST(CoarseGrainCli, ModelIsRefusedWithoutASimulatorDiscretisation) {
  const auto d = scratchDir("coarse-grain-refused");
  expectOneLineError(
      runShell(kExe + " analyze " + maps() + "band_series.nc --coarse-grain model", d),
      "band_series.nc: no global attribute 'fluid_model'");
  expectOneLineError(
      runShell(kExe + " analyze " + maps() + "small_grid.csv --sigma-n 1e6 --coarse-grain model",
               d),
      "small_grid.csv: no global attribute 'fluid_model'");
  expectOneLineError(runShell(kExe + " analyze " + sourceDir() +
                                  "/datasets/runs/undrained_seed1.nc --coarse-grain model",
                              d),
                     "fluid_model = 'lumped'");
  expectOneLineError(
      runShell(kExe + " analyze " + maps() + "band_series.nc --coarse-grain smooth", d),
      "--coarse-grain 'smooth'");
  expectOneLineError(
      runShell(kExe + " analyze " + maps() + "band_series.nc --coarse-grain '-4 mm'", d),
      "must be positive");
}

TEST(CoarseGrainCli, RunWithModelStatesItAndEqualsAnalyze) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("coarse-grain-run");
  std::ofstream(dir / "small.ini") << "seed = 3\n[grains]\ncolumns = 20\nrows = 6\n"
                                      "[shear]\nduration = 2e-3\ncompaction_window = 5e-4\n"
                                      "compaction_max_time = 0.01\ncompaction_speed = 3\n"
                                      "[fluid]\nmodel = grid\nboundary = drained\n"
                                      "permeability = 1e-14\n[criterion]\ninterval = 3\n"
                                      "coarse_grain = model\n"
                                      "[output]\nseries_interval = 1e-4\nframe_interval = 1e-3\n";
  ASSERT_EQ(runShell(kExe + " simulate small.ini -q -o r.nc", dir).exitCode, 0);
  const CommandResult a = runShell(kExe +
                                       " analyze r.nc --coarse-grain model --criteria "
                                       "p_mean,p_max,planar,surface --json a.json",
                                   dir);
  ASSERT_EQ(a.exitCode, 0) << a.err;
  EXPECT_NE(a.out.find("coarse-graining: model (1-2-1 in z, wall rows 3-1)"), std::string::npos)
      << a.out;
  std::ofstream(dir / "check.py")
      << "import json, netCDF4, numpy as np\n"
         "r = netCDF4.Dataset('r.nc'); a = json.load(open('a.json'))\n"
         "assert r.criterion_coarse_grain == 'model', r.criterion_coarse_grain\n"
         "assert r.criterion_coarse_grain_description.startswith('model (1-2-1 in z')\n"
         "assert r.fluid_model == 'grid' and r.fluid_discretisation.startswith('tent kernel')\n"
         "assert a['coarse_grain']['method'] == 'model'\n"
         "t = r['time'][:]; ft = r['frame_time'][:]; matched = 0\n"
         "for f in a['frames']:\n"
         "    k = np.nonzero(t == ft[f['index']])[0]\n"
         "    if len(k) == 0: continue\n"
         "    k = k[0]; matched += 1\n"
         "    for c, n in [('planar', 'planar_best'), ('surface', 'surface_best')]:\n"
         "        v = float(r[n][k]); w = f[c]['best_average']\n"
         "        assert abs(v - w) <= 1e-9 * max(1.0, abs(w)), (c, k, v, w)\n"
         "    assert int(r['planar_frame_row'][f['index']]) == f['planar']['best_row']\n"
         "print('matched', matched)\n";
  const CommandResult py = runShell("/usr/bin/python3 check.py", dir);
  EXPECT_EQ(py.exitCode, 0) << py.out << py.err;
  EXPECT_NE(py.out.find("matched 2"), std::string::npos) << py.out << py.err;
  // validate reads the scale from the run and states it; runs of two scales are not pooled.
  const CommandResult v = runShell(kExe + " validate r.nc --json v.json --out v.nc", dir);
  ASSERT_EQ(v.exitCode, 0) << v.err;
  EXPECT_NE(v.out.find("; coarse-graining: model (1-2-1 in z, wall rows 3-1)"), std::string::npos)
      << v.out;
  std::ofstream(dir / "check_v.py")
      << "import json, netCDF4\n"
         "v = json.load(open('v.json'))['coarse_grain']\n"
         "assert v == {'method': 'model', 'length': None,\n"
         "             'description': 'model (1-2-1 in z, wall rows 3-1)'}, v\n"
         "assert netCDF4.Dataset('v.nc').coarse_grain == 'model'\n";
  const CommandResult pv = runShell("/usr/bin/python3 check_v.py", dir);
  EXPECT_EQ(pv.exitCode, 0) << pv.out << pv.err;
  ASSERT_EQ(runShell(kExe + " simulate small.ini -q -o n.nc --set criterion.coarse_grain=none", dir)
                .exitCode,
            0);
  expectOneLineError(runShell(kExe + " validate r.nc n.nc -q", dir),
                     "validate runs of one scale together");
  expectOneLineError(
      runShell(kExe + " simulate small.ini -q -o b.nc --set criterion.coarse_grain=abc", dir),
      "criterion.coarse_grain = 'abc': expected none, model or a positive length");
}

}  // namespace
}  // namespace liqcrit::test
