"""Shared pieces of the scripts that score simulator runs frame by frame (contact_distance.py,
grid_length_scores.py): each frame's criteria from `liqcrit analyze`, and a mean over runs with
its 95% percentile bootstrap interval over runs."""
import os
import subprocess

import netCDF4
import numpy as np


def analyze_frames(exe, run, scale, criteria, scratch, variables):
    """`liqcrit analyze RUN --criteria CRITERIA --coarse-grain SCALE` at the run's
    criterion_slope; returns the requested per-frame variables of its --out file as arrays."""
    out = os.path.join(scratch, "a.nc")
    if os.path.exists(out):
        os.remove(out)
    with netCDF4.Dataset(run) as r:
        slope = int(r.getncattr("criterion_slope"))
    subprocess.run([exe, "analyze", run, "--criteria", criteria, "--coarse-grain", scale,
                    "--slope", str(slope), "--out", out, "-q"], check=True,
                   stderr=subprocess.DEVNULL)
    with netCDF4.Dataset(out) as a:
        return [np.asarray(a[v][:], float) for v in variables]


def mean_band(values, rng, n=2000):
    """(mean, 2.5%, 97.5%) of the mean over the finite values, resampling them n times;
    None when there is none."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return None
    boots = [np.mean(rng.choice(v, len(v))) for _ in range(n)]
    return np.mean(v), np.percentile(boots, 2.5), np.percentile(boots, 97.5)


def fmt(b, digits=3):
    return "-" if b is None else f"{b[0]:.{digits}g} [{b[1]:.{digits}g}, {b[2]:.{digits}g}]"
