// liqcrit validate on a synthetic run with known events and episodes, against the values worked
// out by hand and against an independent implementation of the definitions in Python (netCDF4
// only); a run without a fluid is the dry control; bad input gives one line.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

// 2000 records of 1e-4 s. Events (mu_a < 0.01) at records [300, 302), [700, 701), [1500, 1505).
// planar liquefied at [295, 297) (explains the first event: it ends 3 records before it, inside
// the 10-record window) and [1000, 1003) (a false alarm); surface: the same plus [695, 700)
// (explains the second, lead 5e-4 s); p_max always; p_mean never. Frames every 0.01 s carry
// tractions coded by frame, so that each event's frame can be read off.
const char* kMakeRun =
    "import netCDF4, numpy as np\n"
    "TRACTIONS = ['planar_contact_normal', 'planar_contact_shear', 'surface_contact_normal',\n"
    "             'surface_contact_shear', 'surface_form_drag']\n"
    "n = 2000; t = np.arange(1, n + 1) * 1e-4; s = 2.4e6\n"
    "mu = np.full(n, 0.3); mu[300:302] = 0.005; mu[700] = -0.01; mu[1500:1505] = 0.002\n"
    "ke = np.full(n, 1.0); ke[1500] = 50.0\n"
    "def peak(ranges, always=False):\n"
    "    p = np.full(n, s if always else 0.5 * s)\n"
    "    for a, b in ranges: p[a:b] = 0.99 * s\n"
    "    return p\n"
    "crit = {'p_mean': peak([]), 'p_max': peak([], True),\n"
    "        'planar': peak([(295, 297), (1000, 1003)]),\n"
    "        'surface': peak([(295, 297), (1000, 1003), (695, 700)])}\n"
    "names = {'p_mean': 'p_mean', 'p_max': 'p_max', 'planar': 'planar_best',\n"
    "         'surface': 'surface_best'}\n"
    "d = netCDF4.Dataset('run.nc', 'w'); d.createDimension('time', None)\n"
    "d.setncattr('sigma_n', s); d.setncattr('liqcrit_schema', 'run')\n"
    "for name, v in [('time', t), ('mu_a', mu), ('kinetic_energy', ke),\n"
    "                ('p_mean', np.full(n, 0.2 * s)), ('p_max', np.full(n, 1.1 * s))] + \\\n"
    "        [(names[c] + '_peak', v) for c, v in crit.items()]:\n"
    "    d.createVariable(name, 'f8', ('time',))[:] = v\n"
    "# With the argument `tractions`: frames every 0.01 s with tractions coded by name q and\n"
    "# frame f: q + f / 100.\n"
    "import sys\n"
    "if sys.argv[1:] == ['tractions']:\n"
    "    d.createDimension('frame', None)\n"
    "    d.createVariable('frame_time', 'f8', ('frame',))[:] = np.arange(20) * 0.01\n"
    "    for q, name in enumerate(TRACTIONS):\n"
    "        d.createVariable(name, 'f8', ('frame',))[:] = q + np.arange(20) / 100\n"
    "d.close()\n";

// The maximal runs of a boolean series: the definition of events and episodes, written once for
// both independent checks below.
#define LIQCRIT_PY_RUNS                         \
  "def runs(on):\n"                             \
  "    out = []; k = 0\n"                       \
  "    while k < n:\n"                          \
  "        if on[k]:\n"                         \
  "            b = k\n"                         \
  "            while k < n and on[k]: k += 1\n" \
  "            out.append((b, k))\n"            \
  "        else: k += 1\n"                      \
  "    return out\n"

// The definitions of docs/validation.md, written again without looking at validate.cpp.
const char* kCheck =
    "import json, netCDF4, numpy as np\n"
    "d = netCDF4.Dataset('run.nc'); v = json.load(open('v.json'))\n"
    "mu = d['mu_a'][:]; s = d.getncattr('sigma_n'); n = len(mu); dt = 1e-4; w = "
    "10\n" LIQCRIT_PY_RUNS
    "events = runs(mu < 0.01)\n"
    "assert len(events) == 3 and len(v['events']) == 3\n"
    "got = {c['name']: c for c in v['criteria']}\n"
    "for c in ['p_mean', 'p_max', 'planar', 'surface']:\n"
    "    n_ = {'planar': 'planar_best', 'surface': 'surface_best'}.get(c, c)\n"
    "    on = s - d[n_ + '_peak'][:] <= 0.04 * s\n"
    "    eps = runs(on)\n"
    "    expl = [any(a <= e0 < b + w for a, b in eps) for e0, _ in events]\n"
    "    true = [any(a <= e0 < b + w for e0, _ in events) for a, b in eps]\n"
    "    cover = np.zeros(n, bool)\n"
    "    for a, b in eps: cover[a:min(n, b + w)] = True\n"
    "    recall = sum(expl) / 3; base = cover.mean()\n"
    "    g = got[c]\n"
    "    assert g['episodes'] == len(eps), (c, g['episodes'], len(eps))\n"
    "    assert abs(g['recall']['value'] - recall) < 1e-12, (c, g['recall'], recall)\n"
    "    if eps:\n"
    "        assert abs(g['precision']['value'] - sum(true) / len(eps)) < 1e-12, c\n"
    "        assert abs(g['false_alarms_per_second']['value'] - (len(eps) - sum(true)) / (n * dt)) "
    "< 1e-9, c\n"
    "        assert abs(g['base_rate'] - base) < 1e-12, (c, g['base_rate'], base)\n"
    "        assert abs(g['lift']['value'] - recall / base) < 1e-9, c\n"
    "        assert g['recall']['lo'] <= recall <= g['recall']['hi'], c\n"
    "# Tractions: each event's are those of the last frame at or before its onset (frame 0 is\n"
    "# the prepared packing and never used).\n"
    "names = ['planar_contact_normal', 'planar_contact_shear', 'surface_contact_normal',\n"
    "         'surface_contact_shear', 'surface_form_drag']\n"
    "ft = d['frame_time'][:]; frames = []\n"
    "for e, (e0, _) in zip(v['events'], events):\n"
    "    f = max(k for k in range(1, len(ft)) if ft[k] <= (e0 + 1) * dt + 1e-12)\n"
    "    frames.append(f)\n"
    "    assert abs(e['tractions']['frame_time'] - ft[f]) < 1e-12, e\n"
    "    for q, name in enumerate(names):\n"
    "        assert abs(e['tractions'][name] - (q + f / 100)) < 1e-12, (name, e)\n"
    "for q, name in enumerate(names):\n"
    "    a = v['tractions'][name]['all_frames']\n"
    "    assert a['n'] == 19 and abs(a['median'] - (q + 0.10)) < 1e-12, (name, a)\n"
    "print('frames:', frames)\n"
    "print('by hand:', got['planar']['recall']['value'], got['surface']['recall']['value'],\n"
    "      got['planar']['precision']['value'], got['surface']['median_lead'],\n"
    "      [e['inertial'] for e in v['events']])\n";

// --decluster, --leads and --roc written again from docs/validation.md: events whose onsets are
// fewer than round(T / dt) records after the previous one's merge (chained); an explained
// event's lead is its onset minus the start of the latest episode with start <= onset < end +
// window; at level L a record alarms when sigma_n - peak <= (1 - L) sigma_n.
const char* kCheckOptions =
    "import json, netCDF4, numpy as np\n"
    "d = netCDF4.Dataset('run.nc'); v = json.load(open('v.json')); o = netCDF4.Dataset('v.nc')\n"
    "mu = d['mu_a'][:]; s = d.getncattr('sigma_n'); n = len(mu); dt = 1e-4; w = "
    "10\n" LIQCRIT_PY_RUNS
    "raw = runs(mu < 0.01); sep = round(0.05 / dt); events = [raw[0]]\n"
    "for prev, e in zip(raw, raw[1:]):\n"
    "    if e[0] - prev[0] < sep: events[-1] = (events[-1][0], e[1])\n"
    "    else: events.append(e)\n"
    "assert [e['onset'] for e in v['events']] == [d['time'][a] for a, _ in events], v['events']\n"
    "series = {'p_mean': 'p_mean', 'p_max': 'p_max', 'planar': 'planar_best',\n"
    "          'surface': 'surface_best'}\n"
    "for ci, c in enumerate(v['criteria']):\n"
    "    peak = d[series[c['name']] + '_peak'][:]\n"
    "    eps = runs(s - peak <= 0.04 * s)\n"
    "    leads = []\n"
    "    for (e0, _), ev in zip(events, v['events']):\n"
    "        starts = [a for a, b in eps if a <= e0 < b + w]\n"
    "        lead = (e0 - max(starts)) * dt if starts else None\n"
    "        got = ev['lead'][c['name']]\n"
    "        assert (got is None) == (lead is None) and (lead is None or abs(got - lead) < 1e-12)\n"
    "        nc = float(o['event_lead_' + c['name']][len(leads)])\n"
    "        assert (lead is None and np.isnan(nc)) or abs(nc - lead) < 1e-12, (c['name'], nc)\n"
    "        leads.append(lead)\n"
    "    with_lead = sum(1 for x in leads if x is not None and x >= dt * 0.5) / len(events)\n"
    "    assert abs(c['recall_lead_at_least_one_record']['value'] - with_lead) < 1e-12, c\n"
    "    curve = v['roc']['curves'][ci]; assert curve['name'] == c['name']\n"
    "    for k, L in enumerate(v['roc']['levels']):\n"
    "        on = s - peak <= (1 - L) * s; cover = np.zeros(n, bool)\n"
    "        eps_l = runs(on)\n"
    "        for a, b in eps_l: cover[a:min(n, b + w)] = True\n"
    "        rec = sum(any(a <= e0 < b + w for a, b in eps_l) for e0, _ in events) / len(events)\n"
    "        assert abs(curve['recall'][k] - rec) < 1e-12, (c['name'], L)\n"
    "        assert abs(curve['base_rate'][k] - cover.mean()) < 1e-12, (c['name'], L)\n"
    "        assert abs(o['roc_recall'][ci, k] - rec) < 1e-12\n"
    "print('events', len(events), 'levels', len(v['roc']['levels']))\n";

TEST(Validate, DeclusterLeadsAndRocMatchAnIndependentImplementation) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-options");
  std::ofstream(dir / "make.py") << kMakeRun;
  ASSERT_EQ(runShell("/usr/bin/python3 make.py", dir).exitCode, 0);
  const CommandResult r = runShell(
      kExe + " validate run.nc --decluster 0.05 --leads --roc --json v.json --out v.nc -q", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::ofstream(dir / "check.py") << kCheckOptions;
  const CommandResult py = runShell("/usr/bin/python3 check.py", dir);
  ASSERT_EQ(py.exitCode, 0) << py.out << py.err;
  // The drops at 300 and 700 are 400 records apart (< 500): one event; 1500 stays apart.
  EXPECT_EQ(py.out, "events 2 levels 41\n");
  // A negative declustering time is refused in one line.
  const CommandResult bad = runShell(kExe + " validate run.nc --decluster -1", dir);
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.err.find("--decluster: must be >= 0 seconds"), std::string::npos) << bad.err;
}

TEST(Validate, SyntheticRunMatchesHandValuesAndAnIndependentImplementation) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-synthetic");
  std::ofstream(dir / "make.py") << kMakeRun;
  ASSERT_EQ(runShell("/usr/bin/python3 make.py tractions", dir).exitCode, 0);
  const CommandResult r = runShell(kExe + " validate run.nc --json v.json --out v.nc", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::ofstream(dir / "check.py") << kCheck;
  const CommandResult py = runShell("/usr/bin/python3 check.py", dir);
  ASSERT_EQ(py.exitCode, 0) << py.out << py.err;
  // Planar explains 1 of 3, surface 2 of 3; planar precision 1/2; the surface's leads are both
  // 5e-4 s (episodes starting at 295 and 695 before onsets at 300 and 700); the third event is
  // inertial (kinetic energy 50x the median).
  EXPECT_NE(py.out.find("by hand: 0.3333333333333333 0.6666666666666666 0.5 0.0005 "
                        "[False, False, True]"),
            std::string::npos)
      << py.out;
  EXPECT_NE(py.out.find("frames: [3, 7, 15]"), std::string::npos) << py.out;
  // The null model (episodes shifted in time) explains less than the aligned surface.
  const CommandResult nc = runShell(
      "/usr/bin/python3 -c \"import netCDF4; d = netCDF4.Dataset('v.nc'); "
      "print(float(d['skill'][3]) > 0.3, float(d['null_recall'][3]) < 0.3)\"",
      dir);
  EXPECT_EQ(nc.out, "True True\n") << nc.err;
}

// The contact truth is scored like a criterion whose episodes are the records where
// contact_weakest_normal_low <= tolerance: here [1495, 1500) at 0.02 (explains the third event,
// lead 5e-4 s) and [1800, 1802) at 0.03 (a false alarm); 0.05 at record 100 is above the
// tolerance. A run without the series is scored without it, and so is a mix.
TEST(Validate, ContactTruthIsScoredLikeACriterionWhenEveryRunCarriesIt) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-contact");
  std::ofstream(dir / "make.py") << kMakeRun;
  std::ofstream(dir / "contact.py")
      << "import netCDF4, numpy as np\n"
         "d = netCDF4.Dataset('run.nc', 'a'); low = np.full(2000, 0.8)\n"
         "low[1495:1500] = 0.02; low[1800:1802] = 0.03; low[100] = 0.05\n"
         "d.createVariable('contact_weakest_normal_low', 'f8', ('time',))[:] = low\n"
         "d.close()\n";
  ASSERT_EQ(runShell("/usr/bin/python3 make.py && cp run.nc plain.nc && /usr/bin/python3 "
                     "contact.py",
                     dir)
                .exitCode,
            0);
  ASSERT_EQ(runShell(kExe + " validate run.nc --leads --json v.json", dir).exitCode, 0);
  ASSERT_EQ(runShell(kExe + " validate plain.nc --json plain.json", dir).exitCode, 0);
  ASSERT_EQ(runShell(kExe + " validate run.nc plain.nc --json mixed.json", dir).exitCode, 0);
  std::ofstream(dir / "check.py")
      << "import json\n"
         "v = json.load(open('v.json'))\n"
         "c = {x['name']: x for x in v['criteria']}['contact_weakest']\n"
         "print('contact', c['episodes'], c['recall']['value'], c['precision']['value'])\n"
         "e = v['events'][2]\n"
         "print('third', 'contact_weakest' in e['explained_by'], e['lead']['contact_weakest'])\n"
         "print('first', 'contact_weakest' in v['events'][0]['explained_by'])\n"
         "for f in ['plain.json', 'mixed.json']:\n"
         "    names = [x['name'] for x in json.load(open(f))['criteria']]\n"
         "    print(f, 'contact_weakest' in names, len(names))\n";
  const CommandResult py = runShell("/usr/bin/python3 check.py", dir);
  ASSERT_EQ(py.exitCode, 0) << py.out << py.err;
  EXPECT_NE(py.out.find("contact 2 0.3333333333333333 0.5"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("third True 0.0005"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("first False"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("plain.json False 4"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("mixed.json False 4"), std::string::npos) << py.out;
}

// The start of a script that adds three pore_pressure frames of nz x nx cells (1 mm) to run.nc:
// the coordinates, frame_time and the variable `p`; the caller fills p[:] and closes d.
std::string mapsPreamble(int nz, int nx) {
  return "import sys, netCDF4, numpy as np\n"
         "d = netCDF4.Dataset('run.nc', 'a'); nz, nx = " +
         std::to_string(nz) + ", " + std::to_string(nx) +
         "; s = 2.4e6\n"
         "d.createDimension('frame', None); d.createDimension('z', nz)\n"
         "d.createDimension('x', nx)\n"
         "x = d.createVariable('x', 'f8', ('x',)); x[:] = (np.arange(nx) + 0.5) * 1e-3\n"
         "x.axis = 'X'\n"
         "z = d.createVariable('z', 'f8', ('z',)); z[:] = (np.arange(nz) + 0.5) * 1e-3\n"
         "z.axis = 'Z'; z.positive = 'up'\n"
         "d.createVariable('frame_time', 'f8', ('frame',))[:] = [0.0, 0.1, 0.2]\n"
         "p = d.createVariable('pore_pressure', 'f8', ('frame', 'z', 'x')); p.units = 'Pa'\n";
}

// The row-shuffle null on maps: rows that are constant along x are unchanged by any shift, so
// the shuffled surfaces equal the real ones; a high band along a diagonal (which a connected
// surface of slope 1 can follow, but no plane) is broken up by the shifts.
TEST(Validate, RowShuffleNullKeepsConstantRowsAndBreaksADiagonalBand) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-shuffle");
  std::ofstream(dir / "make.py") << kMakeRun;
  std::ofstream(dir / "maps.py") << mapsPreamble(6, 6)
                                 << "m = np.zeros((3, nz, nx))\n"
                                    "if sys.argv[1] == 'rows':\n"
                                    "    m[:] = (np.arange(nz) * 0.1 * s)[None, :, None]\n"
                                    "else:\n"
                                    "    for i in range(nx): m[:, i, i] = 2.0 * s\n"
                                    "p[:] = m; d.close()\n";
  for (const char* kind : {"rows", "diagonal"}) {
    ASSERT_EQ(
        runShell("/usr/bin/python3 make.py && /usr/bin/python3 maps.py " + std::string(kind), dir)
            .exitCode,
        0);
    const CommandResult r = runShell(
        kExe + " validate run.nc --null shuffle-rows --shuffle-draws 10 --json v.json -q", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const CommandResult py = runShell(
        "/usr/bin/python3 -c \"import json; s = json.load(open('v.json'))['shuffle_rows']; "
        "print(s['frames'], s['surface_excess_real'] - s['surface_excess_shuffled'])\"",
        dir);
    ASSERT_EQ(py.exitCode, 0) << py.err;
    std::istringstream is(py.out);
    double frames = 0, gap = 0;
    is >> frames >> gap;
    EXPECT_EQ(frames, 2.0) << py.out;  // frames 1 and 2 (frame 0 is the prepared packing)
    if (std::string(kind) == "rows") {
      EXPECT_EQ(gap, 0.0) << py.out;
    } else {
      // The real surface follows the band (2 sigma_n); on shuffled rows it still meets some of
      // the high cells by chance (measured gap 0.4 sigma_n).
      EXPECT_GT(gap, 0.2) << py.out;
    }
  }
}

// The phase null on maps: rows constant along x have no wavenumber to randomise, so every
// surrogate is the map (p = 1 on every frame; IAAFT flags each as collapsed); a meandering band of
// 2 standard deviations of the noise, which a connected surface follows but no plane, is detected
// on both frames (the power measured in tests/surrogates is 0.995).
TEST(Validate, PhaseNullKeepsConstantRowsAndDetectsAMeanderingBand) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-phase");
  std::ofstream(dir / "make.py") << kMakeRun;
  std::ofstream(dir / "maps.py")
      << mapsPreamble(12, 34)
      << "if sys.argv[1] == 'rows':\n"
         "    m = np.zeros((3, nz, nx)) + (np.arange(nz) * 0.05 * s)[None, :, None]\n"
         "else:\n"
         "    m = 0.5 * s + 0.1 * s * np.random.default_rng(4).standard_normal((3, nz, nx))\n"
         "    for i in range(nx):\n"
         "        m[:, 6 + int(round(3 * np.sin(2 * np.pi * i / nx))), i] += 0.2 * s\n"
         "p[:] = m; d.close()\n";
  for (const char* kind : {"rows", "band"}) {
    ASSERT_EQ(
        runShell("/usr/bin/python3 make.py && /usr/bin/python3 maps.py " + std::string(kind), dir)
            .exitCode,
        0);
    const CommandResult r =
        runShell(kExe + " validate run.nc --null phase,iaaft --json v.json -o v.nc -q", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const CommandResult py = runShell(
        "/usr/bin/python3 -c \"import json, netCDF4; s = json.load(open('v.json'))['phase']; "
        "d = netCDF4.Dataset('v.nc'); "
        "print(s['frames'], s['surrogates_per_frame'], s['share_p_at_most_0_05'], s['mean_p'], "
        "s['surface_excess_real'] - s['surface_excess_surrogates'], "
        "d.getncattr('phase_share_p_at_most_0_05') == s['share_p_at_most_0_05'], "
        "json.load(open('v.json'))['iaaft']['collapsed_surrogates'])\"",
        dir);
    ASSERT_EQ(py.exitCode, 0) << py.err;
    std::istringstream is(py.out);
    double frames = 0, draws = 0, share = 0, meanP = 0, gap = 0, collapsed = 0;
    std::string same;
    is >> frames >> draws >> share >> meanP >> gap >> same >> collapsed;
    EXPECT_EQ(frames, 2.0) << py.out;  // frames 1 and 2 (frame 0 is the prepared packing)
    EXPECT_EQ(draws, 19.0) << py.out;
    EXPECT_EQ(same, "True") << py.out;
    if (std::string(kind) == "rows") {
      EXPECT_EQ(share, 0.0) << py.out;
      EXPECT_EQ(meanP, 1.0) << py.out;
      EXPECT_NEAR(gap, 0.0, 1e-12) << py.out;
      EXPECT_EQ(collapsed, 38.0) << py.out;  // IAAFT of a constant row is the row: 2 x 19
    } else {
      EXPECT_LT(collapsed, 38.0) << py.out;
      EXPECT_EQ(share, 1.0) << py.out;
      EXPECT_GT(gap, 0.01) << py.out;  // measured 0.034 sigma_n
    }
  }
}

// The figure: well-formed SVG with the four time panels, an arrow per event, and the map of the
// chosen event (the synthetic run with maps: the first event only a surface explains is the
// second, at 0.07 s; the frame before it is the one at 0.0 s).
TEST(Validate, FigureHasThePanelsTheEventsAndTheEventMap) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-figure");
  std::ofstream(dir / "make.py") << kMakeRun;
  std::ofstream(dir / "maps.py") << "import netCDF4, numpy as np\n"
                                    "d = netCDF4.Dataset('run.nc', 'a'); nz, nx = 6, 6\n"
                                    "d.createDimension('frame', None); d.createDimension('z', nz)\n"
                                    "d.createDimension('x', nx)\n"
                                    "x = d.createVariable('x', 'f8', ('x',)); x.axis = 'X'\n"
                                    "x[:] = (np.arange(nx) + 0.5) * 1e-3\n"
                                    "z = d.createVariable('z', 'f8', ('z',)); z.axis = 'Z'\n"
                                    "z.positive = 'up'; z[:] = (np.arange(nz) + 0.5) * 1e-3\n"
                                    "d.createVariable('frame_time', 'f8', ('frame',))[:] = "
                                    "[0.0, 0.1, 0.2]\n"
                                    "p = d.createVariable('pore_pressure', 'f8', ('frame', 'z', "
                                    "'x'))\n"
                                    "p.units = 'Pa'; p[:] = np.full((3, nz, nx), 2.5e6)\n"
                                    "import sys\n"
                                    "if len(sys.argv) < 2: p[:, :, 0] = 2.6e6  # not uniform\n"

                                    "d.close()\n";
  ASSERT_EQ(runShell("/usr/bin/python3 make.py && /usr/bin/python3 maps.py", dir).exitCode, 0);
  const CommandResult r = runShell(kExe + " validate run.nc --figure f.svg -q", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const CommandResult py = runShell(
      "/usr/bin/python3 -c \"import xml.etree.ElementTree as E; t = E.parse('f.svg'); "
      "ns = '{http://www.w3.org/2000/svg}'; ids = {e.get('id') for e in t.iter()}; "
      "print(sorted(i for i in ids if i and i.startswith('panel-')), "
      "len(t.find('.//' + ns + \\\"g[@id='events']\\\").findall(ns + 'path')), "
      "'map-clip' in ids)\"",
      dir);
  ASSERT_EQ(py.exitCode, 0) << py.err;
  EXPECT_EQ(py.out, "['panel-a', 'panel-b', 'panel-c', 'panel-d', 'panel-f'] 3 True\n") << py.out;
  // Panels lettered (a) to (e) in order; a uniform (lumped) map is not drawn.
  const std::string svg = slurp(dir / "f.svg");
  for (const char* label : {"(a) mean P", "(b) max P", "(c) rows", "(d) mu_a", "(e) event"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  ASSERT_EQ(runShell("/usr/bin/python3 make.py && /usr/bin/python3 maps.py uniform", dir).exitCode,
            0);
  ASSERT_EQ(runShell(kExe + " validate run.nc --figure u.svg -q", dir).exitCode, 0);
  const std::string uniform = slurp(dir / "u.svg");
  EXPECT_EQ(uniform.find("panel-f"), std::string::npos);
  EXPECT_NE(uniform.find("no pressure map: the pore pressure is uniform (lumped) in this run"),
            std::string::npos);
  expectOneLineError(runShell(kExe + " validate run.nc --figure g.svg --figure-run 1", dir),
                     "--figure-run 1");
}

// A run without a fluid (no p_mean): every event is unexplained, no criterion has an episode.
TEST(Validate, DryRunCountsEventsAsUnexplained) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-dry");
  std::ofstream(dir / "make.py") << kMakeRun;
  ASSERT_EQ(runShell("/usr/bin/python3 make.py && /usr/bin/python3 -c \"import netCDF4; "
                     "d = netCDF4.Dataset('run.nc', 'a'); d.renameVariable('p_mean', 'q'); "
                     "d.close()\" && " +
                         kExe + " validate run.nc --json v.json -q",
                     dir)
                .exitCode,
            0);
  const CommandResult py = runShell(
      "/usr/bin/python3 -c \"import json; v = json.load(open('v.json')); "
      "print(len(v['events']), [c['episodes'] for c in v['criteria']], "
      "[c['recall']['value'] for c in v['criteria']])\"",
      dir);
  EXPECT_EQ(py.out, "3 [0, 0, 0, 0] [0, 0, 0, 0]\n") << py.out << py.err;
}

// A run with fluid and its dry copy: the dry one is scored apart (the controls), so the main
// scores are the fluid run's alone; three events give the few-events warning; a results file
// is named by its schema; the figure's default run is the first with events.
TEST(Validate, ControlsApartWarningsAndTheFileKind) {
  if (!havePython("json, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  const auto dir = scratchDir("validate-controls");
  std::ofstream(dir / "make.py") << kMakeRun;
  ASSERT_EQ(runShell("/usr/bin/python3 make.py && cp run.nc dry.nc && /usr/bin/python3 -c "
                     "\"import netCDF4; d = netCDF4.Dataset('dry.nc', 'a'); "
                     "d.renameVariable('p_mean', 'q'); d.close()\"",
                     dir)
                .exitCode,
            0);
  const CommandResult alone = runShell(kExe + " validate run.nc --json a.json -q", dir);
  ASSERT_EQ(alone.exitCode, 0) << alone.err;
  EXPECT_EQ(alone.err,
            "liqcrit validate: warning: only 3 events: intervals from so few are wide or "
            "collapse to a point (such as 0.5 [0.5, 0.5]); score more runs or longer shears\n");
  const CommandResult mixed =
      runShell(kExe + " validate dry.nc run.nc --json m.json --figure f.svg", dir);
  ASSERT_EQ(mixed.exitCode, 0) << mixed.err;
  EXPECT_NE(mixed.out.find("controls: the runs without fluid (P = 0), scored apart"),
            std::string::npos)
      << mixed.out;
  EXPECT_NE(mixed.out.find("1 runs (all without fluid: P = 0, the dry control)"),
            std::string::npos);
  const CommandResult py = runShell(
      "/usr/bin/python3 -c \"import json; a = json.load(open('a.json')); "
      "m = json.load(open('m.json')); print(a['criteria'] == m['criteria'], m['runs'], "
      "m['controls']['runs'], len(m['controls']['events']))\"",
      dir);
  EXPECT_EQ(py.out, "True ['run.nc'] ['dry.nc'] 3\n") << py.out << py.err;
  // The figure's default run is the first with events: dry.nc, first on the command line.
  EXPECT_NE(slurp(dir / "f.svg").find("dry.nc"), std::string::npos);
  ASSERT_EQ(runShell("/usr/bin/python3 -c \"import netCDF4; d = netCDF4.Dataset('res.nc', 'w'); "
                     "d.setncattr('liqcrit_schema', 'results'); d.close()\"",
                     dir)
                .exitCode,
            0);
  expectOneLineError(runShell(kExe + " validate res.nc", dir),
                     "run res.nc: an analyze results file; validate takes simulate run files "
                     "(liqcrit_schema \"run\")");
}

TEST(Validate, BadInputGivesOneLine) {
  const auto dir = scratchDir("validate-bad");
  expectOneLineError(runShell(kExe + " validate", dir), "no run files");
  expectOneLineError(runShell(kExe + " validate nope.nc", dir), "nope.nc");
  std::ofstream(dir / "make.py") << kMakeRun;
  if (havePython("netCDF4, numpy")) {
    ASSERT_EQ(runShell("/usr/bin/python3 make.py", dir).exitCode, 0);
    expectOneLineError(runShell(kExe + " validate run.nc --null bogus", dir), "--null bogus");
    expectOneLineError(runShell(kExe + " validate run.nc --mu-threshold 2", dir), "--mu-threshold");
    // Times take units; an option typo gets a suggestion.
    expectOneLineError(runShell(kExe + " validate run.nc --window 2parsec", dir),
                       "validate: '2parsec' for option '--window' is not a time: expected seconds "
                       "or a number with a unit ('0.02 s', '20 ms')");
    expectOneLineError(runShell(kExe + " validate run.nc --windw 1", dir),
                       "validate: unrecognised option '--windw'; did you mean --window?");
    EXPECT_EQ(runShell(kExe + " validate run.nc -q --window '2 ms' --block 50ms --json w.json", dir)
                  .exitCode,
              0);
    EXPECT_NE(slurp(dir / "w.json").find("\"window\": 0.002"), std::string::npos);
    // A run without in-run criteria (a dry run, or one of an older liqcrit).
    ASSERT_EQ(runShell("/usr/bin/python3 -c \"import netCDF4; d = netCDF4.Dataset('run.nc', 'a'); "
                       "d.renameVariable('planar_best_peak', 'x'); d.close()\"",
                       dir)
                  .exitCode,
              0);
    expectOneLineError(runShell(kExe + " validate run.nc", dir), "planar_best_peak");
    // Tractions over a different number of frames than frame_time.
    ASSERT_EQ(runShell("/usr/bin/python3 make.py tractions && /usr/bin/python3 -c \"import "
                       "netCDF4; d = netCDF4.Dataset('run.nc', 'a'); d.createDimension('f5', 5); "
                       "d.renameVariable('surface_form_drag', 'old'); "
                       "d.createVariable('surface_form_drag', 'f8', ('f5',))[:] = 0; "
                       "d.close()\"",
                       dir)
                  .exitCode,
              0);
    expectOneLineError(runShell(kExe + " validate run.nc", dir), "surface_form_drag");
  }
}

}  // namespace
}  // namespace liqcrit::test
