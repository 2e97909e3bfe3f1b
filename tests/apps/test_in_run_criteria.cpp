// The criteria inside the simulator: at every frame time the run file's in-run criterion series
// equal what `liqcrit analyze` finds on that frame, and the peaks are never below the record values
// (they are maxima over the evaluations since the previous record, the record's own included);
// each frame's best plane and surface rows are analyze's, and the tractions across them are those
// of a compressed, sheared layer.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

// A small drained layer with the grid fluid; the in-run criteria every 3 fluid steps.
const char* kSmallGridScene =
    "seed = 3\n[grains]\ncolumns = 20\nrows = 6\n"
    "[shear]\nduration = 4e-3\ncompaction_window = 5e-4\n"
    "compaction_max_time = 0.01\ncompaction_speed = 3\n"
    "[fluid]\nmodel = grid\nboundary = drained\n"
    "permeability = 1e-14\n[criterion]\ninterval = 3\n"
    "[output]\nseries_interval = 1e-4\nframe_interval = 1e-3\n";

TEST(InRunCriteria, EqualAnalyzeAtFrameTimesAndPeaksBoundThem) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("in-run-criteria");
  std::ofstream(dir / "small.ini") << kSmallGridScene;
  ASSERT_EQ(runShell(kExe + " simulate small.ini -q -o r.nc", dir).exitCode, 0);
  ASSERT_EQ(
      runShell(kExe + " analyze r.nc --criteria p_mean,p_max,planar,surface --json a.json", dir)
          .exitCode,
      0);
  std::ofstream(dir / "check.py")
      << "import json, netCDF4, numpy as np\n"
         "r = netCDF4.Dataset('r.nc'); a = json.load(open('a.json'))\n"
         "t = r['time'][:]; ft = r['frame_time'][:]\n"
         "matched = 0\n"
         "for f in a['frames']:\n"
         "    k = np.nonzero(t == ft[f['index']])[0]\n"
         "    if len(k) == 0: continue\n"
         "    k = k[0]; matched += 1\n"
         "    for c, n in [('p_mean', 'p_mean'), ('p_max', 'p_max'), ('planar', 'planar_best'),\n"
         "                 ('surface', 'surface_best')]:\n"
         "        v = float(r[n][k]); w = f[c]['best_average']\n"
         "        assert abs(v - w) <= 1e-9 * max(1.0, abs(w)), (c, k, v, w)\n"
         "for n in ['planar_best', 'surface_best']:\n"
         "    assert np.all(r[n + '_peak'][:] >= r[n][:]), n\n"
         "for n in ['p_mean', 'p_max']:\n"
         "    assert np.all(r[n + '_peak'][:] >= r[n][:] - 1e-9 * np.abs(r[n][:])), n\n"
         "assert np.any(r['planar_best_peak'][:] > r['planar_best'][:])\n"
         "assert np.all(r['surface_best'][:] >= r['planar_best'][:] - 1e-6)\n"
         "# The frame's best plane and surface are analyze's; the grains across them are in\n"
         "# compression and resist the shear (t_n + <P>_plane is the normal stress only in\n"
         "# equilibrium, which this short run is not: test_surface_traction checks the balance).\n"
         "sn = r['pore_pressure'].sigma_n; P = r['pore_pressure'][:]; ratios = []\n"
         "for f in a['frames']:\n"
         "    i = f['index']; row = int(r['planar_frame_row'][i])\n"
         "    assert row == f['planar']['best_row'], (i, row, f['planar']['best_row'])\n"
         "    assert list(r['surface_frame_rows'][i]) == f['surface']['rows'], i\n"
         "    if i == 0: continue\n"
         "    k = np.argmin(abs(t - ft[i])); ns = float(r['normal_stress'][k])\n"
         "    ratios.append((float(r['planar_contact_normal'][i]) * sn + P[i, row].mean()) / ns)\n"
         "    for n in ['planar_contact_normal', 'planar_contact_shear', "
         "'surface_contact_normal',\n"
         "              'surface_contact_shear', 'middle_contact_normal', "
         "'middle_contact_shear']:\n"
         "        assert 0 < float(r[n][i]) < 2, (n, i, float(r[n][i]))\n"
         "    assert np.isfinite(float(r['surface_form_drag'][i]))\n"
         "print('balance', np.mean(ratios))\n"
         "assert 0.5 < np.mean(ratios) < 2, ratios\n"
         "print('matched', matched)\n";
  const CommandResult py = runShell("/usr/bin/python3 check.py", dir);
  EXPECT_EQ(py.exitCode, 0) << py.out << py.err;
  EXPECT_NE(py.out.find("matched 4"), std::string::npos) << py.out << py.err;
}

// The contact network's weakest surface at every record: its low (searched every 3 fluid steps
// and at the record) is never above it, some records see a lower low between them, its rows are
// admissible surfaces of slope K, and at records that are frames it is no stronger than the
// frame's best plane, best surface and middle plane, which belong to the same family. A scene
// with criterion.contact_surface = false writes none of it.
TEST(InRunCriteria, ContactWeakestSurfaceIsTheFamilysMinimumAndItsLowBoundsIt) {
  if (!havePython("netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("in-run-contact");
  std::ofstream(dir / "small.ini") << kSmallGridScene;
  ASSERT_EQ(
      runShell(kExe + " simulate small.ini -q -o r.nc --set criterion.contact_interval=3", dir)
          .exitCode,
      0);
  ASSERT_EQ(
      runShell(kExe + " simulate small.ini -q -o off.nc --set criterion.contact_interval=3 --set "
                      "criterion.contact_surface=false",
               dir)
          .exitCode,
      0);
  std::ofstream(dir / "check.py")
      << "import netCDF4, numpy as np\n"
         "r = netCDF4.Dataset('r.nc'); t = r['time'][:]; ft = r['frame_time'][:]\n"
         "w = r['contact_weakest_normal'][:]; low = r['contact_weakest_normal_low'][:]\n"
         "rows = r['contact_weakest_rows'][:]; K = int(r.criterion_slope)\n"
         "assert int(r.criterion_contact_interval) == 3\n"
         "assert np.all(np.isfinite(w)) and np.all(low <= w), 'low above the record value'\n"
         "assert np.any(low < w), 'no search between records found a weaker surface'\n"
         "assert np.all(rows >= 0) and np.all(rows < len(r.dimensions['z']))\n"
         "assert np.all(abs(rows - np.roll(rows, -1, axis=1)) <= K), 'rows not of slope K'\n"
         "matched = 0\n"
         "for i in range(1, len(ft)):\n"
         "    k = np.nonzero(t == ft[i])[0]\n"
         "    if len(k) == 0: continue\n"
         "    k = k[0]; matched += 1\n"
         "    for n in ['planar_contact_normal', 'surface_contact_normal', "
         "'middle_contact_normal']:\n"
         "        assert w[k] <= float(r[n][i]) + 1e-9, (n, i, w[k], float(r[n][i]))\n"
         "print('matched', matched)\n"
         "off = netCDF4.Dataset('off.nc')\n"
         "assert 'contact_weakest_normal' not in off.variables\n"
         "assert np.array_equal(off['mu_a'][:], r['mu_a'][:]), 'the search changed the run'\n";
  const CommandResult py = runShell("/usr/bin/python3 check.py", dir);
  EXPECT_EQ(py.exitCode, 0) << py.out << py.err;
  EXPECT_NE(py.out.find("matched 4"), std::string::npos) << py.out << py.err;
}

}  // namespace
}  // namespace liqcrit::test
