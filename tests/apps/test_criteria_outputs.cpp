// The criteria list reaches every output; the liquefaction tolerance; units, output paths and
// schemas; the figure's elements. End to end through the `liqcrit` executable.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

std::string data(const std::string& rel) {
  return sourceDir() + "/datasets/" + rel;
}

CommandResult liqcrit(const std::string& args, const std::filesystem::path& dir) {
  return runShell(kExe + " " + args, dir);
}

CommandResult python(const std::string& code, const std::filesystem::path& dir) {
  std::ofstream(dir / "check.py") << code;
  return runShell("/usr/bin/python3 " + (dir / "check.py").string(), dir);
}

// The shipped undrained run (a lumped, uniform pressure): with the default tolerance the frames
// whose friction is below the paper's threshold mu_a < 0.01 are liquefied, the others are not;
// with --tolerance 0 (the paper's strict best >= sigma_n) none is.
TEST(AnalyzeOutputs, UndrainedRunLiquefiedWithTheDefaultTolerance) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  auto d = scratchDir("undrained-tolerance");
  const std::string run = data("runs/undrained_seed1.nc");
  ASSERT_EQ(liqcrit("analyze " + run + " --json def.json", d).exitCode, 0);
  ASSERT_EQ(liqcrit("analyze " + run + " --tolerance 0 --json strict.json", d).exitCode, 0);
  auto c = python(
      "import json, netCDF4, numpy as np\n"
      "run = netCDF4.Dataset('" +
          run +
          "')\n"
          "t, mu = run['time'][:], run['mu_a'][:]\n"
          "d, s = json.load(open('def.json')), json.load(open('strict.json'))\n"
          "assert d['tolerance'] > 0 and s['tolerance'] == 0\n"
          "steady = 0\n"
          "for f, g in zip(d['frames'], s['frames']):\n"
          "    m = mu[np.argmin(abs(t - f['time']))]\n"
          "    for name in ('planar', 'surface'):\n"
          "        assert f[name]['liquefied'] == bool(m < 0.01), (f['index'], name, m)\n"
          "        assert not g[name]['liquefied'], (g['index'], name)\n"
          "        assert f[name]['margin'] == g[name]['margin']\n"
          "    steady += m < 0.01\n"
          "assert steady >= 15, steady\n",
      d);
  EXPECT_EQ(c.exitCode, 0) << c.err;
}

// Every criterion of --criteria all appears in the table, the JSON and the netCDF, with and
// without --decide, in 2D and 3D; the netCDF carries the schema attributes.
TEST(AnalyzeOutputs, EveryCriterionInEveryOutput) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  auto d = scratchDir("all-outputs");
  struct Case {
    std::string map, extra;
    std::vector<std::string> names;
  };
  const std::vector<Case> cases{
      {"maps/band_series.nc", "", {"p_mean", "p_max", "planar", "surface", "arc", "percolation"}},
      {"maps/band_series.nc",
       "--decide",
       {"p_mean", "p_max", "planar", "surface", "arc", "percolation"}},
      {"maps/band_3d.nc", "", {"p_mean", "p_max", "planar", "surface", "percolation"}},
      {"maps/band_3d.nc", "--decide", {"p_mean", "p_max", "planar", "surface", "percolation"}}};
  int n = 0;
  for (const Case& c : cases) {
    const std::string tag = std::to_string(n++);
    auto r = liqcrit("analyze " + data(c.map) + " --criteria all " + c.extra +
                         " --frames 0:3 --json " + tag + ".json --out " + tag + ".nc",
                     d);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string header = r.out.substr(r.out.find('\n') + 1);
    std::string names = "[";
    for (const std::string& name : c.names) {
      EXPECT_NE(header.find(name), std::string::npos) << "table lacks " << name << " " << c.extra;
      names += "'" + name + "',";
    }
    names += "]";
    auto p = python(
        "import json, netCDF4, math\n"
        "names = " +
            names +
            "\n"
            "d = json.load(open('" +
            tag +
            ".json'))\n"
            "nc = netCDF4.Dataset('" +
            tag +
            ".nc')\n"
            "assert d['criteria'] == names, d['criteria']\n"
            "assert nc.liqcrit_schema == 'results' and nc.liqcrit_schema_version >= 1\n"
            "for k, f in enumerate(d['frames']):\n"
            "    for n in names:\n"
            "        rec = f[n]\n"
            "        for key in ('best_average', 'margin', 'effective_stress', 'liquefied'):\n"
            "            assert key in rec, (n, key)\n"
            "            assert n + '_' + key in nc.variables, (n, key)\n"
            "        assert bool(nc[n + '_liquefied'][k]) == rec['liquefied'], n\n"
            "        b = nc[n + '_best_average'][k]\n"
            "        if rec['best_average'] is None: assert b is netCDF4.default_fillvals or "
            "math.isnan(float(b)) or b.mask\n"
            "        else: assert float(b) == rec['best_average'], (n, b, rec['best_average'])\n"
            "    assert 'surface' in f and 'certificate' in f['surface']\n"
            "    assert isinstance(f['mean'], float) and isinstance(f['max'], float)\n",
        d);
    EXPECT_EQ(p.exitCode, 0) << c.map << " " << c.extra << ": " << p.err;
  }
}

TEST(AnalyzeOutputs, OutputPathsAreCheckedBeforeAnyWork) {
  auto d = scratchDir("paths");
  std::filesystem::create_directories(d / "adir");
  const std::string map = data("maps/band_series.nc");
  expectOneLineError(liqcrit("analyze " + map + " --json nodir/r.json", d), "does not exist");
  expectOneLineError(liqcrit("analyze " + map + " --out adir", d), "is a directory");
  expectOneLineError(liqcrit("analyze " + map + " --figure nodir/f.svg", d), "does not exist");
  auto r = liqcrit("analyze " + map + " --figure f.svg --figure-frame 500", d);
  expectOneLineError(r, "--figure-frame 500");
  EXPECT_TRUE(r.out.empty()) << "the table was printed before the error: " << r.out;
  expectOneLineError(liqcrit("simulate " + data("scenes/dry.ini") + " --out nodir/run.nc", d),
                     "does not exist");
  expectOneLineError(liqcrit("simulate " + data("scenes/dry.ini") + " --out adir", d),
                     "is a directory");
  expectOneLineError(liqcrit("simulate " + d.string() + "/adir", d), "is a directory");
}

TEST(AnalyzeOutputs, UnitsNeverGoSilentlyWrong) {
  auto d = scratchDir("units");
  // CSV: no units line -> a warning naming the file; --units overrides; an unknown key is refused.
  std::ofstream(d / "plain.csv") << "1,2,3\n4,5,6\n";
  auto r = liqcrit("analyze plain.csv --sigma-n 10 --json plain.json", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("plain.csv has no '# units:' line; values read as Pa"), std::string::npos)
      << r.err;
  r = liqcrit("analyze plain.csv --sigma-n '5 kPa' --units kPa --json kpa.json", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const std::string kpa = slurp(d / "kpa.json");
  EXPECT_NE(kpa.find("\"sigma_n\": 5000"), std::string::npos) << kpa;
  EXPECT_NE(kpa.find("\"max\": 6000"), std::string::npos) << kpa;
  std::ofstream(d / "typo.csv") << "# unit: kPa\n1,2\n3,4\n";
  expectOneLineError(liqcrit("analyze typo.csv --sigma-n 10", d), "unknown header key 'unit'");
  expectOneLineError(liqcrit("analyze plain.csv --sigma-n '2.4 furlongs'", d), "--sigma-n");
  expectOneLineError(liqcrit("analyze plain.csv --sigma-n 1 --units parsec", d), "--units");
  // --sigma-n with a unit equals the number in Pa.
  auto a = liqcrit("analyze plain.csv --sigma-n '2400 kPa' --units MPa -q --json a.json", d);
  auto b = liqcrit("analyze plain.csv --sigma-n 2.4e6 --units MPa -q --json b.json", d);
  ASSERT_EQ(a.exitCode, 0) << a.err;
  ASSERT_EQ(b.exitCode, 0) << b.err;
  EXPECT_EQ(slurp(d / "a.json"), slurp(d / "b.json"));
  if (!havePython("netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  // netCDF: a pressure without units warns, naming the variable; a depth axis without
  // `positive` is read as positive down (its largest depth is the bottom row).
  auto p = python(
      "import netCDF4, numpy as np\n"
      "ds = netCDF4.Dataset('depth.nc', 'w')\n"
      "ds.createDimension('depth', 3); ds.createDimension('x', 2)\n"
      "ds.createVariable('depth', 'f8', ('depth',))[:] = [0.5, 1.5, 2.5]\n"
      "ds.createVariable('x', 'f8', ('x',))[:] = [0.5, 1.5]\n"
      "v = ds.createVariable('pore_pressure', 'f8', ('depth', 'x'))\n"
      "v[:] = [[1, 1], [2, 2], [9, 9]]\n"
      "ds.sigma_n = 5.0\n"
      "ds.close()\n",
      d);
  ASSERT_EQ(p.exitCode, 0) << p.err;
  r = liqcrit("analyze depth.nc --json depth.json", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("'pore_pressure' has no units; read as Pa"), std::string::npos) << r.err;
  const std::string js = slurp(d / "depth.json");
  // Bottom row (index 0) is the deepest: profile [9, 2, 1].
  EXPECT_NE(js.find("\"profile\": [9, 2, 1]"), std::string::npos) << js;
}

TEST(AnalyzeOutputs, SchemasAreWrittenAndChecked) {
  auto d = scratchDir("schema");
  auto r = liqcrit("analyze " + data("maps/band_series.nc") + " -q --frames 0:2 --out res.nc", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectOneLineError(liqcrit("analyze res.nc", d), "a liqcrit results file holds no pressure maps");
  if (!havePython("netCDF4")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  auto p = python(
      "import netCDF4, shutil\n"
      "shutil.copy('" +
          data("runs/undrained_seed1.nc") +
          "', 'future.nc')\n"
          "ds = netCDF4.Dataset('" +
          data("runs/undrained_seed1.nc") +
          "')\n"
          "assert ds.liqcrit_schema == 'run' and ds.liqcrit_schema_version == 1\n"
          "ds.close()\n"
          "ds = netCDF4.Dataset('future.nc', 'a'); ds.liqcrit_schema_version = 99; ds.close()\n",
      d);
  ASSERT_EQ(p.exitCode, 0) << p.err;
  expectOneLineError(liqcrit("analyze future.nc", d), "newer than this build reads");
}

// The figure parsed as XML: the sigma_n contour (also across the periodic edge), the best plane,
// the best surface, the legend and the colour-bar label exist for a map where all cross.
TEST(AnalyzeOutputs, FigureHasContourPlaneSurfaceAndLegend) {
  if (!havePython("xml.etree.ElementTree")) GTEST_SKIP() << "no /usr/bin/python3";
  auto d = scratchDir("figure");
  auto r =
      liqcrit("analyze " + data("maps/band_series.nc") + " -q --figure f.svg --figure-frame 30", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto p = python(
      "import xml.etree.ElementTree as ET\n"
      "ns = {'s': 'http://www.w3.org/2000/svg'}\n"
      "root = ET.parse('f.svg').getroot()\n"
      "ids = {e.get('id'): e for e in root.iter() if e.get('id')}\n"
      "for k in ('sigma-n-contour', 'best-plane', 'best-surface', 'legend', 'colour-bar-label', "
      "'profile', 'map'):\n"
      "    assert k in ids, k\n"
      "paths = ids['sigma-n-contour'].findall('s:path', ns)\n"
      "assert paths and len(paths[0].get('d')) > 20\n"
      "assert ids['sigma-n-contour'].get('clip-path')\n"
      "assert len(ids['best-surface'].get('d').split('L')) > 10\n"
      "legend = ' '.join(t.text or '' for t in "
      "ids['legend'].iter('{http://www.w3.org/2000/svg}text'))\n"
      "assert 'best plane' in legend and 'best surface' in legend and 'sigma_n' in legend, legend\n"
      "assert 'P' in ids['colour-bar-label'].text and 'Pa' in ids['colour-bar-label'].text\n",
      d);
  EXPECT_EQ(p.exitCode, 0) << p.err;
}

}  // namespace
}  // namespace liqcrit::test
