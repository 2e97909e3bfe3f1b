"""liqcrit.analyze(..., coarse_grain=) against the command line's --coarse-grain and numpy's
own tent filter (docs/physics.md section 3.7)."""
import os
import subprocess

import numpy as np
import pytest
import xarray as xr

import liqcrit

SRC = os.environ.get("LIQCRIT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("LIQCRIT_EXE", "liqcrit")
SERIES = os.path.join(SRC, "datasets", "maps", "band_series.nc")
EXACT = 1e-12  # two exact algorithms summing the same cells (tests/support/tolerances.hpp)


def test_length_equals_the_command_line_and_states_the_scale(tmp_path):
    out = tmp_path / "cli.nc"
    p = subprocess.run([EXE, "analyze", SERIES, "--frames", "28:34", "--coarse-grain", "4 mm",
                        "-q", "--out", str(out)], cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    ref = xr.open_dataset(out)
    py = liqcrit.analyze(SERIES, frames=slice(28, 34), coarse_grain="4 mm")
    for key in ("coarse_grain", "coarse_grain_length", "coarse_grain_description"):
        assert py.attrs[key] == ref.attrs[key], key
    assert py.attrs["coarse_grain_description"] == "tent in z, FWHM 4 mm"
    for name in ("planar_best_average", "surface_best_average", "p_max_best_average"):
        assert np.array_equal(py[name].values, ref[name].values), name
    plain = liqcrit.analyze(SERIES, frames=slice(28, 34))
    assert plain.attrs["coarse_grain"] == "none" and "coarse_grain_length" not in plain.attrs
    assert not np.array_equal(plain.planar_best_average.values, py.planar_best_average.values)


def test_numpy_frame_is_filtered_in_z_only():
    rng = np.random.default_rng(3)
    p = rng.uniform(0.0, 2e6, (9, 7))
    p[4, 2] = np.nan
    dz = 0.002
    z = (np.arange(9) + 0.5) * dz
    w = np.maximum(0.0, 1.0 - np.abs(z[:, None] - z[None, :]) / 0.006)
    valid = ~np.isnan(p)
    s = (w @ np.where(valid, p, 0.0)) / (w @ valid)
    s[~valid] = np.nan
    with pytest.warns(UserWarning, match="masked"):
        ds = liqcrit.analyze(p, sigma_n=2.4e6, spacing=(dz, 0.003), coarse_grain=0.006)
    # The planar profile is the row mean of the valid cells of the filtered map.
    assert np.allclose(ds.planar_profile.values[0], np.nanmean(s, axis=1), rtol=EXACT, atol=0)
    assert abs(np.nanmax(s) - float(ds.p_max_best_average[0])) <= EXACT * np.nanmax(s)
    assert ds.attrs["coarse_grain_length"] == 0.006


def test_model_is_refused_without_a_run_file():
    with pytest.raises(ValueError, match="no global attribute 'fluid_model'"):
        liqcrit.analyze(SERIES, coarse_grain="model")
    with pytest.raises(ValueError, match="needs the liqcrit simulate run file"):
        liqcrit.analyze(np.ones((4, 3)), sigma_n=1e6, spacing=(0.002, 0.002),
                        coarse_grain="model")
    with pytest.raises(ValueError, match="coarse_grain 'smooth'"):
        liqcrit.analyze(SERIES, coarse_grain="smooth")


def test_validate_states_the_runs_scale(tmp_path):
    scene = tmp_path / "s.ini"
    scene.write_text("seed = 3\n[grains]\ncolumns = 20\nrows = 6\n[shear]\nduration = 2e-3\n"
                     "compaction_window = 5e-4\ncompaction_max_time = 0.01\n"
                     "compaction_speed = 3\n[fluid]\nmodel = grid\nboundary = drained\n"
                     "permeability = 1e-14\n[criterion]\ncoarse_grain = 3 mm\n"
                     "[output]\nseries_interval = 1e-4\nframe_interval = 1e-3\n")
    p = subprocess.run([EXE, "simulate", str(scene), "-q", "-o", "r.nc"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        v = liqcrit.validate(str(tmp_path / "r.nc"), boot=10, null_draws=10)
    assert v.attrs["coarse_grain"] == "length" and v.attrs["coarse_grain_length"] == 0.003
    assert v.attrs["coarse_grain_description"] == "tent in z, FWHM 3 mm"
    ds = liqcrit.analyze(str(tmp_path / "r.nc"), coarse_grain="model")
    assert ds.attrs["coarse_grain"] == "model"
    # criteria_from_maps= recomputes the criteria from the frames at the scale asked, as
    # `liqcrit validate --criteria-from-maps` does, and states that scale.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = liqcrit.validate(str(tmp_path / "r.nc"), boot=10, null_draws=10,
                             criteria_from_maps="model")
    assert m.attrs["coarse_grain"] == "model"
    assert m.attrs["runs_criteria_from_maps"] == 1
    c = tmp_path / "cli.json"
    p = subprocess.run([EXE, "validate", str(tmp_path / "r.nc"), "--boot", "10", "--null-draws",
                        "10", "--criteria-from-maps", "model", "--json", str(c), "-q"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    import json
    cli = json.loads(c.read_text())
    assert cli["runs_criteria_from_maps"] == 1
    assert [x["episodes"] for x in cli["criteria"]] == list(m["episodes"].values)
    with pytest.raises(ValueError, match="criteria_from_maps"):
        liqcrit.validate(str(tmp_path / "r.nc"), criteria_from_maps="smooth")


def test_dask_blocks_keep_the_scale():
    pytest.importorskip("dask")
    serial = liqcrit.analyze(SERIES, coarse_grain="4 mm")
    da = xr.open_dataset(SERIES)["pore_pressure"].chunk({"time": 16})
    lazy = liqcrit.analyze(da, sigma_n=2.4e6, coarse_grain="4 mm").compute()
    assert lazy.attrs["coarse_grain_description"] == "tent in z, FWHM 4 mm"
    assert np.array_equal(lazy.planar_best_average.values, serial.planar_best_average.values)
