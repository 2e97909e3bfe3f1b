"""The Python module against the command line, on the shipped maps and on random maps."""
import os
import re
import subprocess
import warnings

import numpy as np
import pytest
import xarray as xr

import liqcrit

SRC = os.environ.get("LIQCRIT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("LIQCRIT_EXE", "liqcrit")
MAPS = os.path.join(SRC, "datasets", "maps")
EXACT = 1e-12  # two exact algorithms summing the same cells (tests/support/tolerances.hpp)


def cli(*args, cwd):
    p = subprocess.run([EXE, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    return p


def cli_results(tmp_path, *args):
    out = tmp_path / "cli.nc"
    p = cli("analyze", *args, "-q", "--out", out, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    return xr.open_dataset(out, mask_and_scale=True)


def assert_same_dataset(py, ref):
    assert set(py.data_vars) == set(ref.data_vars) - {"time"} or \
        set(py.data_vars) | {"time"} == set(ref.data_vars) | {"time"}, \
        (set(py.data_vars) ^ set(ref.data_vars))
    for name in ref.data_vars:
        if name == "time":
            continue
        a, b = py[name], ref[name]
        assert a.dims == b.dims, name
        for key in ("units", "long_name", "flag_meanings"):
            assert a.attrs.get(key) == b.attrs.get(key), (name, key)
        av = np.asarray(a.values, dtype=float)
        bv = np.asarray(b.values, dtype=float)
        both_nan = np.isnan(av) & np.isnan(bv)
        assert np.array_equal(av[~both_nan], bv[~both_nan]), name
    for key in ("liqcrit_schema", "liqcrit_schema_version", "tolerance", "Conventions"):
        assert py.attrs[key] == ref.attrs[key], key


@pytest.mark.parametrize("map_name, extra", [("band_series.nc", []),
                                             ("band_series.nc", ["all", "--decide"]),
                                             ("band_3d.nc", ["all"]),
                                             ("small_grid.csv", ["all"])])
def test_analyze_equals_the_command_line(tmp_path, map_name, extra):
    path = os.path.join(MAPS, map_name)
    criteria = extra[0] if extra else None
    decide = "--decide" in extra
    args = [path] + (["--criteria", criteria] if criteria else []) + (["--decide"] if decide else [])
    ref = cli_results(tmp_path, *args)
    py = liqcrit.analyze(path, criteria=criteria, decide=decide)
    assert_same_dataset(py, ref)


def test_random_maps_and_masked_cells_equal_the_command_line(tmp_path):
    rng = np.random.default_rng(20261216)
    for trial in range(12):
        nz, nx = rng.integers(2, 14), rng.integers(2, 20)
        p = rng.uniform(0, 3e6, (nz, nx))
        if trial % 3 == 0:
            p[rng.uniform(size=p.shape) < 0.1] = np.nan
        csv = tmp_path / f"r{trial}.csv"
        with open(csv, "w") as f:
            f.write("# units: Pa\n# sigma_n: 2.4e6\n# dx: 2 mm\n# dz: 2 mm\n")
            for row in p:
                f.write(",".join("nan" if np.isnan(v) else repr(float(v)) for v in row) + "\n")
        ref = cli_results(tmp_path, csv, "--criteria", "all")
        from_file = liqcrit.analyze(csv, criteria="all")
        assert_same_dataset(from_file, ref)
        # The same frame as a numpy array with spacings: the same records.
        rec = liqcrit.surface(p, sigma_n=2.4e6, spacing=(0.002, 0.002))
        best = float(ref.surface_best_average[0])
        if np.isnan(best):
            assert np.isnan(rec["best_average"])
        else:
            assert abs(rec["best_average"] - best) <= EXACT * abs(best)
            assert np.array_equal(rec["rows"], ref.surface_rows[0].values.astype(int))
        pl = liqcrit.planar(p, sigma_n=2.4e6, spacing=(0.002, 0.002))
        assert pl["best_average"] == float(ref.planar_best_average[0]) or \
            np.isnan(pl["best_average"])


def test_dataarray_units_dims_and_warnings():
    path = os.path.join(MAPS, "band_series.nc")
    da = xr.open_dataset(path)["pore_pressure"]
    direct = liqcrit.analyze(path)
    via = liqcrit.analyze(da, sigma_n=2.4e6)
    assert np.array_equal(via.planar_best_average.values, direct.planar_best_average.values)
    kpa = (da.astype(float) / 1e3).assign_attrs(units="kPa")
    assert np.allclose(liqcrit.analyze(kpa, sigma_n="2.4 MPa").surface_best_average.values,
                       direct.surface_best_average.values, rtol=1e-12)
    bare = (da * 1.0).assign_attrs({})
    with pytest.warns(UserWarning, match="has no units; read as Pa"):
        liqcrit.analyze(bare, sigma_n=2.4e6)
    # Dimensions in another order and a depth axis (positive down) are read as the CLI reads them.
    flipped = da.transpose("time", "x", "z")
    assert np.array_equal(liqcrit.analyze(flipped, sigma_n=2.4e6).planar_best_average.values,
                          direct.planar_best_average.values)
    depth = da.isel(z=slice(None, None, -1)).rename(z="depth")
    depth = depth.assign_coords(depth=("depth", 0.024 - depth["depth"].values, {"units": "m"}))
    assert np.array_equal(liqcrit.analyze(depth, sigma_n=2.4e6).planar_profile.values,
                          direct.planar_profile.values)


def test_bad_input_raises_value_error_with_the_cli_message(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        liqcrit.analyze(tmp_path / "nope.nc")
    with pytest.raises(ValueError, match="sigma_n must be a positive number"):
        liqcrit.analyze(os.path.join(MAPS, "band_series.nc"), sigma_n=-1)
    with pytest.raises(ValueError, match="unknown criterion 'nosuch'"):
        liqcrit.analyze(os.path.join(MAPS, "band_series.nc"), criteria="nosuch")
    with pytest.raises(ValueError, match="spacing"):
        liqcrit.surface(np.ones((3, 4)), sigma_n=1.0)
    with pytest.raises(ValueError, match="is not recognised as time, z, y or x"):
        liqcrit.analyze(xr.DataArray(np.ones((3, 4)), dims=("a", "b")), sigma_n=1.0)
    p = cli("analyze", tmp_path / "nope.nc", cwd=tmp_path)
    try:
        liqcrit.analyze(tmp_path / "nope.nc")
    except ValueError as e:
        assert p.stderr.strip() == "liqcrit: " + str(e)


def test_zero_copy_for_float64_c_order():
    a = np.random.default_rng(1).uniform(size=(2, 12, 35))
    assert liqcrit._liqcrit._zero_copy(a)
    assert not liqcrit._liqcrit._zero_copy(a.astype(np.float32))
    assert not liqcrit._liqcrit._zero_copy(np.asfortranarray(a))
    # Other dtypes and layouts are converted once and give the same answer.
    f = liqcrit.surface(a[0].astype(np.float32), sigma_n=1.0, spacing=(1, 1))
    g = liqcrit.surface(a[0].astype(np.float32).astype(np.float64), sigma_n=1.0, spacing=(1, 1))
    assert f["best_average"] == g["best_average"]


def test_open_run_and_simulate(tmp_path):
    run = liqcrit.open_run(os.path.join(SRC, "datasets", "runs", "undrained_seed1.nc"))
    assert run.attrs["liqcrit_schema"] == "run" and "mu_a" in run and "pore_pressure" in run
    ds = liqcrit.analyze(os.path.join(SRC, "datasets", "runs", "undrained_seed1.nc"))
    assert int(ds.planar_liquefied.sum()) == 17
    out = tmp_path / "tiny.nc"
    r = liqcrit.simulate(os.path.join(SRC, "datasets", "scenes", "drained.ini"),
                         {"grains.columns": 8, "grains.rows": 12, "shear.duration": 0.002,
                          "shear.compaction_max_time": 0.005,
                          "output.grain_snapshots": "false"}, out)
    assert "pore_pressure" in r and r.sizes["time"] > 0
    with pytest.raises(ValueError, match="unknown key 'grains.colour'"):
        liqcrit.simulate(os.path.join(SRC, "datasets", "scenes", "dry.ini"),
                         ["grains.colour=red"])
    with pytest.raises(ValueError, match="a liqcrit results file"):
        p = cli("analyze", os.path.join(MAPS, "band_series.nc"), "-q", "--out",
                tmp_path / "res.nc", cwd=tmp_path)
        assert p.returncode == 0
        liqcrit.open_run(tmp_path / "res.nc")


def test_dask_local_cluster_equals_the_serial_call():
    distributed = pytest.importorskip("distributed")
    path = os.path.join(MAPS, "band_series.nc")
    serial = liqcrit.analyze(path, criteria="all")
    da = xr.open_dataset(path)["pore_pressure"].chunk({"time": 16})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, \
                distributed.Client(cluster):
            lazy = liqcrit.analyze(da, sigma_n=2.4e6, criteria="all")
            assert lazy.planar_best_average.chunks is not None
            result = lazy.compute()
    for name in serial.data_vars:
        if name in ("time", "frame_index"):
            continue
        a = np.asarray(result[name].values, dtype=float)
        b = np.asarray(serial[name].values, dtype=float)
        assert a.shape == b.shape, name
        assert np.array_equal(np.nan_to_num(a, nan=-7.0), np.nan_to_num(b, nan=-7.0)), name


def _small_drained_run(tmp_path):
    """A small drained run (20 x 6 grains, 0.01 s of shear, about a second) in tmp_path."""
    (tmp_path / "small.ini").write_text(
        "seed = 3\n[grains]\ncolumns = 20\nrows = 6\n[shear]\nduration = 0.01\n"
        "compaction_window = 5e-4\ncompaction_max_time = 0.01\ncompaction_speed = 3\n"
        "[fluid]\nmodel = grid\nboundary = drained\npermeability = 1e-14\n"
        "[output]\nseries_interval = 1e-4\nframe_interval = 1e-3\n")
    assert cli("simulate", "small.ini", "-q", "-o", "run.nc", cwd=tmp_path).returncode == 0
    return str(tmp_path / "run.nc")


def test_validate_equals_the_command_line(tmp_path):
    """liqcrit.validate() is the validation library behind `liqcrit validate`: the same
    per-criterion and per-event variables as its --out file, at the same options."""
    run = _small_drained_run(tmp_path)
    opts = ["--mu-threshold", "0.2", "--boot", "100", "--null-draws", "20", "--seed", "3"]
    p = cli("validate", run, *opts, "-q", "--out", tmp_path / "v.nc", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    ref = xr.open_dataset(tmp_path / "v.nc")
    ds = liqcrit.validate(run, mu_threshold=0.2, boot=100, null_draws=20, seed=3)
    assert ds.sizes["event"] > 0
    assert list(ds.criterion.values) == [str(c) for c in ref.criterion.values]
    assert ds.attrs["liqcrit_schema"] == "validation"
    for name in ref.data_vars:
        if name == "criterion":
            continue
        a = np.asarray(ds[name].values, dtype=float)
        b = np.asarray(ref[name].values, dtype=float)
        if ref[name].dims == ("event",) and ds.sizes["event"] == 0:
            assert b.size == 1 and np.isnan(b[0]), name  # the file's placeholder record
            continue
        both_nan = np.isnan(a) & np.isnan(b)
        assert np.array_equal(a[~both_nan], b[~both_nan]), name
    with pytest.raises(ValueError, match="--boot: expected 10 to 1000000"):
        liqcrit.validate(run, boot=1)


def _same(a, b, what):
    """Equal values, NaN (JSON null) where the other is NaN."""
    a = np.asarray(a, dtype=float)
    b = np.asarray([np.nan if v is None else v for v in np.ravel(b)], dtype=float).reshape(
        np.shape(a))
    both_nan = np.isnan(a) & np.isnan(b)
    assert np.array_equal(a[~both_nan], b[~both_nan]) and np.array_equal(
        np.isnan(a), np.isnan(b)), what


def test_validate_roc_and_sensitivity_equal_the_command_line(tmp_path):
    """liqcrit.validate(roc=True, sensitivity=True) gives the tables of `liqcrit validate
    --roc --sensitivity`: every number of its --json output, and the ROC variables and
    attributes of its --out file, exactly; without the options neither table is there."""
    import json
    run = _small_drained_run(tmp_path)
    opts = ["--mu-threshold", "0.2", "--boot", "100", "--null-draws", "20", "--seed", "3"]
    p = cli("validate", run, *opts, "--roc", "--sensitivity", "-q", "--json",
            tmp_path / "v.json", "--out", tmp_path / "v.nc", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    ref = json.loads((tmp_path / "v.json").read_text())
    ds = liqcrit.validate(run, mu_threshold=0.2, boot=100, null_draws=20, seed=3, roc=True,
                          sensitivity=True)
    roc = ref["roc"]
    _same(ds.roc_level.values, roc["levels"], "levels")
    assert [c["name"] for c in roc["curves"]] == list(ds.criterion.values)
    assert ds.roc_recall.dims == ("criterion", "level")
    _same(ds.roc_recall.values, [c["recall"] for c in roc["curves"]], "recall")
    _same(ds.roc_base_rate.values, [c["base_rate"] for c in roc["curves"]], "base_rate")
    _same(ds.roc_partial_area.values, [c["partial_area"] for c in roc["curves"]], "area")
    band = roc["surface_minus_plane"]
    for attr, value in (("roc_surface_recall", roc["surface_recall"]),
                        ("roc_surface_base_rate", roc["surface_base_rate"]),
                        ("roc_plane_recall_at_surface_base_rate",
                         roc["plane_recall_at_surface_base_rate"]),
                        ("roc_surface_minus_plane", band["value"]),
                        ("roc_surface_minus_plane_lo", band["lo"]),
                        ("roc_surface_minus_plane_hi", band["hi"]),
                        ("roc_max_base_rate", roc["max_base_rate"])):
        _same([ds.attrs[attr]], [value], attr)
    assert np.isfinite(ds.roc_recall.values).any()  # not vacuous
    rows = ref["sensitivity"]
    assert ds.sizes["sensitivity"] == len(rows) == 16
    assert list(ds.sensitivity_option.values) == [r["option"] for r in rows]
    _same(ds.sensitivity_value.values, [r["value"] for r in rows], "value")
    _same(ds.sensitivity_events.values, [r["events"] for r in rows], "events")
    for crit in ("planar", "surface"):
        for key in ("recall", "base_rate", "lift"):
            _same(ds[f"sensitivity_{crit}_{key}"].values, [r[crit][key] for r in rows],
                  f"{crit} {key}")
    assert np.isfinite(ds.sensitivity_surface_recall.values).any()
    # The ROC as validate --out writes it: the same variables, dimensions and attributes.
    out = xr.open_dataset(tmp_path / "v.nc")
    for name in ("roc_level", "roc_recall", "roc_base_rate", "roc_partial_area"):
        assert ds[name].dims == out[name].dims, name
        for key in ("units", "long_name"):
            assert ds[name].attrs.get(key) == out[name].attrs.get(key), (name, key)
        _same(ds[name].values, out[name].values.tolist(), name)
    for attr in [a for a in out.attrs if a.startswith("roc_")]:
        _same([ds.attrs[attr]], [float(out.attrs[attr])], attr)
    # The other scores do not change with the options.
    plain = liqcrit.validate(run, mu_threshold=0.2, boot=100, null_draws=20, seed=3)
    assert "roc_recall" not in plain and "sensitivity_option" not in plain
    assert "roc_surface_recall" not in plain.attrs
    for name in plain.data_vars:
        _same(ds[name].values, plain[name].values.tolist(), name)


def _kpa_file(tmp_path):
    """ONE netCDF file as a lab writes it: pressures in kPa, global sigma_n = 100 kPa, no
    periodic attribute (a walled cell)."""
    rng = np.random.default_rng(22)
    p = rng.uniform(0.0, 140.0, (2, 6, 9))
    p[:, 3, :] = rng.uniform(95.0, 130.0, (2, 9))
    ds = xr.Dataset({"p": (("time", "z", "x"), p, {"units": "kPa"})},
                    coords={"time": ("time", [0.0, 0.5], {"units": "s"}),
                            "z": ("z", (np.arange(6) + 0.5) * 2.0, {"units": "mm"}),
                            "x": ("x", (np.arange(9) + 0.5) * 2.0, {"units": "mm"})},
                    attrs={"sigma_n": 100.0, "sigma_n_units": "kPa"})
    path = tmp_path / "lab.nc"
    ds.to_netcdf(path)
    return path, p


def test_one_file_gives_the_same_sigma_n_and_records_on_every_path(tmp_path):
    path, p = _kpa_file(tmp_path)
    from_file = liqcrit.analyze(path, criteria="all")
    opened = xr.open_dataset(path)
    from_dataset = liqcrit.analyze(opened, criteria="all")
    from_dataarray = liqcrit.analyze(opened["p"], criteria="all")
    from_numpy = [liqcrit.analyze(p[k], units="kPa", sigma_n=1e5, spacing=(0.002, 0.002),
                                  criteria="all") for k in range(2)]
    for ds in (from_file, from_dataset, from_dataarray):
        assert np.array_equal(ds.sigma_n.values, [1e5, 1e5])
        assert ds.surface_periodic.values.tolist() == [0, 0]  # no attribute: bounded
    for name in from_file.data_vars:
        a = np.nan_to_num(np.asarray(from_file[name].values, dtype=float), nan=-7.0)
        for other in (from_dataset, from_dataarray):
            b = np.nan_to_num(np.asarray(other[name].values, dtype=float), nan=-7.0)
            assert np.array_equal(a, b), name
        if name not in ("time", "frame_index"):
            for k in range(2):
                b = np.nan_to_num(np.asarray(from_numpy[k][name].values[0], dtype=float),
                                  nan=-7.0)
                assert np.array_equal(a[k], b), (name, k)
    # The attribute forms the readers take, through the same C++ code.
    assert liqcrit._liqcrit._sigma_n_from_attrs("2.4 MPa", "", 1, "a") == [2.4e6]
    assert liqcrit._liqcrit._sigma_n_from_attrs([1.0, 2.0], "kPa", 2, "a") == [1e3, 2e3]
    with pytest.raises(ValueError, match="not a pressure unit"):
        liqcrit._liqcrit._sigma_n_from_attrs(1.0, "furlong", 1, "a")


def test_periodic_is_said_or_false():
    rng = np.random.default_rng(3)
    p = rng.uniform(0, 2, (5, 8))
    da = xr.DataArray(p, dims=("z", "x"), attrs={"units": "Pa", "sigma_n": 1.0})
    assert int(liqcrit.analyze(da).surface_periodic[0]) == 0
    assert int(liqcrit.analyze(da.assign_attrs(periodic="no")).surface_periodic[0]) == 0
    assert int(liqcrit.analyze(da.assign_attrs(periodic="yes")).surface_periodic[0]) == 1
    assert int(liqcrit.analyze(da, periodic=True).surface_periodic[0]) == 1
    assert not liqcrit.surface(p, sigma_n=1.0, spacing=(1, 1))["periodic"]
    assert int(liqcrit.analyze(p, sigma_n=1.0, spacing=(1, 1)).surface_periodic[0]) == 0
    # The shipped periodic maps say so.
    assert bool(liqcrit.analyze(os.path.join(MAPS, "band_series.nc"), frames=0)
                .surface_periodic[0])


def test_plausibility_warnings():
    p = np.array([[50.0, 60.0, 70.0], [80.0, 90.0, 100.0]])
    with pytest.warns(UserWarning) as got:
        liqcrit.analyze(p, units="kPa", sigma_n=100.0, spacing=(1, 1))
    assert [str(w.message) for w in got] == [
        "values: frame 0: the layer mean 7.5e+04 Pa is above 3 sigma_n (sigma_n = 100 Pa): are "
        "the pressure units and sigma_n right?",
        "values: sigma_n = 100 Pa is below 1 kPa for a map given in kPa: was sigma_n meant in "
        "kPa?"]
    s = np.array([[100.0, -999.0, 300.0], [400.0, np.nan, 600.0]])
    with pytest.warns(UserWarning) as got:
        liqcrit.surface(s, sigma_n=500.0, spacing=(1, 1))
    assert [str(w.message) for w in got] == [
        "values: frame 0: 1 of 6 cells below -sigma_n (-500 Pa; lowest -999 Pa): suction beyond "
        "the load, or a missing-value marker such as -999 (declare it as _FillValue or "
        "missing_value)",
        "values: frame 0: 1 of 6 cells masked (missing values): the criteria use the valid cells "
        "only"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        liqcrit.analyze(p, units="kPa", sigma_n="100 kPa", spacing=(1, 1))


BAD_DTYPES = [("complex128", lambda p: p + 1j),
              ("datetime64[s]", lambda p: p.astype("datetime64[s]")),
              ("timedelta64[s]", lambda p: p.astype("timedelta64[s]")),
              ("<U32", lambda p: p.astype(str)), ("|S32", lambda p: p.astype("S32")),
              ("object", lambda p: p.astype(object)), ("bool", lambda p: p > 1)]


@pytest.mark.parametrize("dtype, make", BAD_DTYPES, ids=[d for d, _ in BAD_DTYPES])
def test_complex_datetime_and_string_pressures_are_refused_naming_the_dtype(dtype, make):
    p = make(np.arange(1.0, 13.0).reshape(3, 4))
    assert str(p.dtype) == dtype
    # (xarray stores datetimes and timedeltas in ns, whatever unit they came in)
    match = rf"dtype {re.escape(dtype.split('[')[0])}(\[[a-z]+\])? is not a pressure"
    da = xr.DataArray(p[np.newaxis], dims=("time", "z", "x"), name="p", attrs={"units": "Pa"})
    calls = [lambda: liqcrit.surface(p, sigma_n=1.0, spacing=(1, 1)),
             lambda: liqcrit.planar(p, sigma_n=1.0, spacing=(1, 1), units="kPa"),
             lambda: liqcrit.analyze(p, sigma_n=1.0, spacing=(1, 1)),
             lambda: liqcrit.analyze(da, sigma_n=1.0),
             lambda: liqcrit.analyze(da.to_dataset(), sigma_n=1.0),
             lambda: liqcrit.surface(da, sigma_n=1.0),
             lambda: liqcrit.analyze(da.chunk({"time": 1}), sigma_n=1.0),
             lambda: liqcrit._liqcrit._analyze(p[np.newaxis], np.arange(3.0), None,
                                               np.arange(4.0), False, False, np.ones(1), 0.04,
                                               "", 1, None, None, "impassable", False)]
    for call in calls:
        with pytest.raises(TypeError, match=match) as e:
            call()
        assert "\n" not in str(e.value)
    with pytest.raises(TypeError, match="sigma_n: dtype complex128 is not a pressure"):
        liqcrit.analyze(np.ones((3, 4)), sigma_n=np.array([1.0 + 1j]), spacing=(1, 1))
    # Integer and floating pressures stay accepted.
    for ok in (np.int16, np.uint8, np.float32):
        rec = liqcrit.surface(np.arange(1, 13).reshape(3, 4).astype(ok), sigma_n=12.0,
                              spacing=(1, 1))
        assert rec["best_average"] > 0
