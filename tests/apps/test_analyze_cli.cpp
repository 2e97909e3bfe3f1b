// `liqcrit analyze` end to end: the shipped reference maps, outputs in every format, and a
// one-line error with a non-zero exit for every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

std::string maps() {
  return sourceDir() + "/datasets/maps/";
}

CommandResult analyze(const std::string& args, const std::filesystem::path& dir) {
  return runShell(kExe + " analyze " + args, dir);
}

TEST(AnalyzeCli, HelpListsTheOptions) {
  auto d = scratchDir("help");
  auto r = analyze("--help", d);
  EXPECT_EQ(r.exitCode, 0);
  for (const char* opt :
       {"--var", "--sigma-n", "--frames", "--json", "--out", "--figure", "--periodic"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST(AnalyzeCli, ReferenceSeriesShowsThePlanarEvent) {
  auto d = scratchDir("series");
  auto r = analyze(maps() + "band_series.nc --tolerance 0 --json " + (d / "r.json").string() +
                       " --out " + (d / "r.nc").string() + " --figure " + (d / "f.svg").string(),
                   d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // Table: a units line, a settings line (periodic, K, coarse-graining, masked cells), a header
  // and one line per frame; + the summary: a count line and one line per default criterion (5).
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 63 + 1 + 5);
  const std::string svg = slurp(d / "f.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  if (!havePython("json, netCDF4")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  // Check the JSON and netCDF contents against an independent computation in numpy.
  const std::string py =
      "import json, netCDF4, numpy as np\n"
      "d = json.load(open('" +
      (d / "r.json").string() +
      "'))\n"
      "src = netCDF4.Dataset('" +
      maps() +
      "band_series.nc')\n"
      "p = src['pore_pressure'][:].astype(float)\n"
      "out = netCDF4.Dataset('" +
      (d / "r.nc").string() +
      "')\n"
      "assert len(d['frames']) == p.shape[0]\n"
      "assert d['tolerance'] == 0 and d['liqcrit_schema'] == 'results'\n"
      "assert out.liqcrit_schema == 'results' and out.tolerance == 0\n"
      "for k, f in enumerate(d['frames']):\n"
      "    prof = p[k].mean(axis=1)\n"
      "    assert f['index'] == k\n"
      "    assert abs(f['mean'] - p[k].mean()) <= 1e-9 * abs(p[k].mean())\n"
      "    assert f['max'] == p[k].max()\n"
      "    assert abs(f['planar']['best_average'] - prof.max()) <= 1e-9 * prof.max()\n"
      "    assert f['planar']['liquefied'] == bool(prof.max() >= 2.4e6)\n"
      "    assert abs(out['planar_best_average'][k] - prof.max()) <= 1e-9 * prof.max()\n"
      "    assert np.allclose(out['planar_profile'][k], prof, rtol=1e-12)\n"
      "liq = [f['planar']['liquefied'] for f in d['frames']]\n"
      "assert not any(liq[:20]) and all(liq[20:40]) and not any(liq[40:]), liq\n"
      "assert abs(d['frames'][30]['time'] - 0.15) < 1e-12\n";
  std::ofstream(d / "check.py") << py;
  auto c = runShell("/usr/bin/python3 " + (d / "check.py").string(), d);
  EXPECT_EQ(c.exitCode, 0) << c.err;
}

// An HDF5 file as lab software writes it with h5py: chunked, gzip, float32, no netCDF
// conventions, dimension labels only; sigma_n as an attribute in kPa units on a dataset.
TEST(AnalyzeCli, ChunkedGzipHdf5FromH5py) {
  if (!havePython("h5py, numpy, json")) GTEST_SKIP() << "no /usr/bin/python3 with h5py";
  auto d = scratchDir("h5py");
  const std::string h5 = (d / "lab.h5").string(), js = (d / "r.json").string();
  const std::string make =
      "import h5py, numpy as np\n"
      "rng = np.random.default_rng(5)\n"
      "p = rng.uniform(0, 3.0, size=(7, 9, 13)).astype(np.float32)\n"
      "with h5py.File('" +
      h5 +
      "', 'w') as f:\n"
      "    g = f.create_group('acq')\n"
      "    ds = g.create_dataset('p', data=p, chunks=(1, 9, 13), compression='gzip')\n"
      "    ds.dims[0].label = 'time'; ds.dims[1].label = 'z'; ds.dims[2].label = 'x'\n"
      "    ds.attrs['units'] = 'MPa'\n"
      "np.save('" +
      (d / "p.npy").string() + "', p)\n";
  std::ofstream(d / "make.py") << make;
  ASSERT_EQ(runShell("/usr/bin/python3 " + (d / "make.py").string(), d).exitCode, 0);
  auto r = analyze(h5 + " --sigma-n 2e6 --json " + js, d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string check =
      "import json, numpy as np\n"
      "p = np.load('" +
      (d / "p.npy").string() +
      "').astype(float) * 1e6\n"
      "d = json.load(open('" +
      js +
      "'))\n"
      "assert len(d['frames']) == 7\n"
      "for k, f in enumerate(d['frames']):\n"
      "    prof = p[k].mean(axis=1)\n"
      "    assert abs(f['planar']['best_average'] - prof.max()) <= 1e-9 * prof.max()\n"
      "    assert f['max'] == p[k].max(), (f['max'], p[k].max())\n"
      "    assert f['surface']['best_average'] >= prof.max() * (1 - 1e-12)\n"
      "    assert f['surface']['best_average'] <= p[k].max(axis=0).mean() * (1 + 1e-12)\n";
  std::ofstream(d / "check.py") << check;
  auto c = runShell("/usr/bin/python3 " + (d / "check.py").string(), d);
  EXPECT_EQ(c.exitCode, 0) << c.err;
}

TEST(AnalyzeCli, FrameSelectionAndJsonToStdout) {
  auto d = scratchDir("frames");
  auto r = analyze(maps() + "band_series.nc --frames 25:28 --json -", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"index\": 25"), std::string::npos);
  EXPECT_NE(r.out.find("\"index\": 27"), std::string::npos);
  EXPECT_EQ(r.out.find("\"index\": 28"), std::string::npos);
  EXPECT_EQ(r.out.find("plane_best"), std::string::npos) << "no table with --json -";
}

// The 3D reference map: every criterion defined in 3D runs (arc length is 2D only), and the
// sinuous sheet is liquefied on a surface while no plane reaches sigma_n.
TEST(AnalyzeCli, ThreeDimensionalMapAllCriteria) {
  auto d = scratchDir("threed");
  auto r = analyze(maps() + "band_3d.nc --criteria all --json -", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"percolation\""), std::string::npos);
  EXPECT_EQ(r.out.find("\"arc\""), std::string::npos);
  const auto planar = r.out.find("\"planar\"");
  const auto surface = r.out.find("\"surface\"");
  ASSERT_NE(surface, std::string::npos);
  EXPECT_NE(r.out.find("\"liquefied\": false", planar), std::string::npos);
  EXPECT_NE(r.out.find("\"liquefied\": true", surface), std::string::npos);
  expectOneLineError(analyze(maps() + "band_3d.nc --criteria arc", d), "2D");
}

TEST(AnalyzeCli, CsvNeedsSigmaN) {
  auto d = scratchDir("csv");
  std::ofstream(d / "g.csv") << "# units: kPa\n1,2,3\n4,5,6\n";
  expectOneLineError(analyze((d / "g.csv").string(), d), "sigma_n");
  auto r = analyze((d / "g.csv").string() + " --sigma-n 2.4e6", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  r = analyze(maps() + "small_grid.csv", d);  // carries '# sigma_n:'
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(AnalyzeCli, BadInputGetsOneLineErrors) {
  auto d = scratchDir("bad");
  expectOneLineError(analyze("", d), "INPUT");
  expectOneLineError(analyze((d / "nope.nc").string(), d), "nope.nc");
  std::ofstream(d / "junk.nc") << "\x01\x02 this is not a pressure map \xff\n";
  expectOneLineError(analyze((d / "junk.nc").string(), d), "junk.nc");
  expectOneLineError(analyze(maps() + "band_series.nc --sigma-n -5", d), "sigma");
  expectOneLineError(analyze(maps() + "band_series.nc --sigma-n 0", d), "sigma");
  expectOneLineError(analyze(maps() + "band_series.nc --frames 70:80", d), "--frames");
  expectOneLineError(analyze(maps() + "band_series.nc --frames x", d), "--frames");
  expectOneLineError(analyze(maps() + "band_series.nc --var nosuch", d), "nosuch");
  expectOneLineError(analyze(maps() + "band_series.nc --periodic maybe", d), "--periodic");
  expectOneLineError(analyze(maps() + "band_series.nc --no-such-option", d), "no-such-option");
  expectOneLineError(analyze(maps() + "band_series.nc --figure " + (d / "f.pdf").string(), d),
                     "svg");
  expectOneLineError(analyze(maps() + "band_series.nc --json /nonexistent/dir/r.json", d),
                     "/nonexistent/dir/r.json");
}

TEST(AnalyzeCli, AllMissingFrameIsAnError) {
  if (!havePython("netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  auto d = scratchDir("allmissing");
  const std::string py =
      "import netCDF4, numpy as np\n"
      "ds = netCDF4.Dataset('" +
      (d / "m.nc").string() +
      "', 'w')\n"
      "ds.createDimension('time', 2); ds.createDimension('z', 3); ds.createDimension('x', 4)\n"
      "v = ds.createVariable('p', 'f8', ('time', 'z', 'x'), fill_value=-999.0)\n"
      "v.units = 'Pa'\n"
      "v[0] = np.ones((3, 4)); v[1] = -999.0\n"
      "ds.sigma_n = 1.0\n"
      "ds.close()\n";
  std::ofstream(d / "make.py") << py;
  ASSERT_EQ(runShell("/usr/bin/python3 " + (d / "make.py").string(), d).exitCode, 0);
  expectOneLineError(analyze((d / "m.nc").string(), d), "frame 1");
}

// The line of stderr that contains `needle` ("" when none).
std::string lineWith(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) return "";
  const auto begin = text.rfind('\n', at);
  const auto end = text.find('\n', at);
  return text.substr(begin == std::string::npos ? 0 : begin + 1,
                     end == std::string::npos ? std::string::npos
                                              : end - (begin == std::string::npos ? 0 : begin + 1));
}

// A lab user's mistakes that still give an answer: one warning line each, exit code 0.
TEST(AnalyzeCli, PlausibilityWarnings) {
  auto d = scratchDir("plausible");
  // Values in kPa, sigma_n given as a bare 100 (Pa): the mean is far above 3 sigma_n.
  std::ofstream(d / "kpa.csv") << "# units: kPa\n# sigma_n: 100\n50,60,70\n80,90,100\n";
  auto r = analyze("kpa.csv -q", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err,
            "liqcrit analyze: warning: kpa.csv: frame 0: the layer mean 7.5e+04 Pa is above 3 "
            "sigma_n (sigma_n = 100 Pa): are the pressure units and sigma_n right?\n"
            "liqcrit analyze: warning: kpa.csv: sigma_n = 100 Pa is below 1 kPa for a map given "
            "in kPa: was sigma_n meant in kPa?\n");
  r = analyze("kpa.csv -q --sigma-n '100 kPa'", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // A -999 sentinel read as a pressure, and a masked cell; the table header counts it.
  std::ofstream(d / "sentinel.csv") << "# units: Pa\n# sigma_n: 500\n100,-999,300\n400,,600\n";
  r = analyze("sentinel.csv", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err,
            "liqcrit analyze: warning: sentinel.csv: frame 0: 1 of 6 cells below -sigma_n (-500 "
            "Pa; lowest -999 Pa): suction beyond the load, or a missing-value marker such as -999 "
            "(declare it as _FillValue or missing_value)\n"
            "liqcrit analyze: warning: sentinel.csv: frame 0: 1 of 6 cells masked (missing "
            "values): the criteria use the valid cells only\n");
  EXPECT_EQ(lineWith(r.out, "# periodic"),
            "# periodic: no; surface slope K = 1 (rows per column); coarse-graining: none; "
            "masked cells: 1 of 6 (frame 0)");
}

// The verdict lists the sufficient criteria only; p_mean and p_max are diagnostics in `p>=sn`;
// the surface's mean height, range and excess over the plane have their columns.
TEST(AnalyzeCli, TableVerdictDiagnosticsAndSurfaceColumns) {
  auto d = scratchDir("verdict");
  auto r = analyze(maps() + "small_grid.csv --periodic yes --slope 2", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(lineWith(r.out, "# periodic"),
            "# periodic: yes; surface slope K = 2 (rows per column); coarse-graining: none; "
            "masked cells: 0 of 48 (frame 0)");
  const std::string header = lineWith(r.out, "frame  time_s");
  for (const char* column : {"surf_z_m", "z_range_m", "excess", "liquefied", "p>=sn"})
    EXPECT_NE(header.find(column), std::string::npos) << column;
  const std::string row = lineWith(r.out, "0      -");
  // liquefied: planar,surface,percolation (padded); p>=sn: p_max.
  EXPECT_NE(row.find(" planar,surface,percolation "), std::string::npos) << row;
  EXPECT_EQ(row.substr(row.size() - 6), " p_max") << row;
  EXPECT_NE(r.out.find("# p_max        >= sigma_n in 1 of 1 frames; highest margin 0.0943 "
                       "(frame 0) (a diagnostic, not a verdict)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("# planar       liquefied in 1 of 1 frames"), std::string::npos);
}

// An argument holding one of Boost.Program_options' placeholders made its error message substitute
// the argument into itself forever (the command hung); it is quoted with '?' for each '%'.
TEST(AnalyzeCli, AnArgumentHoldingABoostPlaceholderIsReportedNotLoopedOn) {
  auto d = scratchDir("placeholder");
  auto r = analyze(maps() + "small_grid.csv --x%canonical_option%", d);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err,
            "liqcrit: analyze: unrecognised option '--x?canonical_option?' (see liqcrit analyze "
            "--help)\n");
  r = analyze(maps() + "small_grid.csv --slope %value%", d);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("the argument ('?value?') for option '--slope' is invalid"),
            std::string::npos)
      << r.err;
  r = runShell(kExe + " validate --x%canonical_option%", d);
  EXPECT_EQ(r.err, "liqcrit: validate: unrecognised option '--x?canonical_option?'\n");
}

TEST(AnalyzeCli, UnknownOptionsGetSuggestionsAndTimesTakeUnits) {
  auto d = scratchDir("suggest");
  auto r = analyze(maps() + "small_grid.csv --sigman 2", d);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err,
            "liqcrit: analyze: unrecognised option '--sigman'; did you mean --sigma-n? (see "
            "liqcrit analyze --help)\n");
  r = analyze(maps() + "small_grid.csv --figur-frame 0", d);
  EXPECT_NE(r.err.find("did you mean --figure-frame?"), std::string::npos) << r.err;
  r = analyze(maps() + "small_grid.csv --zzzzzzzz", d);
  EXPECT_EQ(r.err,
            "liqcrit: analyze: unrecognised option '--zzzzzzzz' (see liqcrit analyze --help)\n");
  r = runShell(kExe + " simulate x.ini --chekpoint-interval 5", d);
  EXPECT_NE(r.err.find("did you mean --checkpoint-interval?"), std::string::npos) << r.err;
  r = analyze(maps() + "small_grid.csv -q --isolate --isolate-seconds '1 min'", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  r = analyze(maps() + "small_grid.csv -q --isolate --isolate-seconds '20 parsecs'", d);
  EXPECT_EQ(r.err,
            "liqcrit: analyze: '20 parsecs' for option '--isolate-seconds' is not a time: expected "
            "seconds or a number with a unit ('0.02 s', '20 ms') (see liqcrit analyze --help)\n");
}

// HDF5: `periodic` on the dataset or the root group; without it the map is bounded.
TEST(AnalyzeCli, Hdf5PeriodicFromTheRootGroup) {
  if (!havePython("h5py, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with h5py";
  auto d = scratchDir("h5periodic");
  std::ofstream(d / "make.py") << "import h5py, numpy as np\n"
                                  "for name, attr in (('yes.h5', 'yes'), ('bare.h5', None)):\n"
                                  "    with h5py.File(name, 'w') as f:\n"
                                  "        ds = f.create_dataset('p', data=np.ones((3, 4)))\n"
                                  "        ds.attrs['units'] = 'Pa'; f.attrs['sigma_n'] = 2.0\n"
                                  "        if attr: f.attrs['periodic'] = attr\n";
  ASSERT_EQ(runShell("/usr/bin/python3 make.py", d).exitCode, 0);
  auto r = analyze("yes.h5", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(lineWith(r.out, "# periodic").rfind("# periodic: yes;", 0), 0u) << r.out;
  r = analyze("bare.h5", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(lineWith(r.out, "# periodic").rfind("# periodic: no;", 0), 0u) << r.out;
}

}  // namespace
}  // namespace liqcrit::test
