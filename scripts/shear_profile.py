#!/usr/bin/env python3
"""Steady-shear summary of liqcrit run files: friction and velocity profile.

For each RUN.nc (written by `liqcrit simulate` with grain snapshots), over the second half of the
shear (or --from T seconds on):

  mu_a       mean apparent friction of the time series, with a 95% interval from the means of
             10 consecutive blocks (t distribution over the block means)
  I          inertial number (V/H) d sqrt(rho / sigma_n), from the mean wall height
  profile    the free grains' mean vx / V in 12 bins of (z - z_bottom) / H over the frames, and
             the share of the velocity jump taken by the bottom and top bins

Usage: scripts/shear_profile.py RUN.nc [RUN.nc ...] [--from T] [--bins N]
"""
import argparse
import sys

import netCDF4
import numpy as np


def block_interval(x, blocks=10):
    n = len(x) // blocks
    if n < 1:
        return float(np.mean(x)), float("nan")
    means = np.array([x[k * n:(k + 1) * n].mean() for k in range(blocks)])
    # t quantile 0.975 with 9 degrees of freedom
    half = 2.262 * means.std(ddof=1) / np.sqrt(blocks)
    return float(means.mean()), float(half)


def summarise(path, t_from, bins):
    with netCDF4.Dataset(path) as ds:
        scene = ds.getncattr("scene")
        t = ds["time"][:].filled(np.nan)
        mu = ds["mu_a"][:].filled(np.nan)
        h = ds["wall_height"][:].filled(np.nan)
        shear_start = t[0]
        t_end = t[-1]
        start = t_from if t_from is not None else 0.5 * (shear_start + t_end)
        sel = t >= start
        mu_mean, mu_half = block_interval(mu[sel])
        keys = dict(line.split(" = ", 1) for line in scene.splitlines() if " = " in line)
        v = float(keys.get("velocity", 0.76))
        sigma = float(ds.getncattr("sigma_n"))
        d = float(keys.get("diameter_mean", 1e-3))
        rho = float(keys.get("density", 2650.0))
        hm = float(np.mean(h[sel]))
        inertial = v / hm * d * np.sqrt(rho / sigma)
        ft = ds["frame_time"][:].filled(np.nan)
        kind = ds["grain_kind"][:]
        free = kind == 0
        edges = np.linspace(0.0, 1.0, bins + 1)
        sums = np.zeros(bins)
        counts = np.zeros(bins)
        frames = np.nonzero(ft >= start)[0]
        for k in frames:
            z = ds["grain_z"][k, :]
            vx = ds["grain_vx"][k, :]
            zb = z[kind == 1].mean()
            zt = z[kind == 2].mean()
            s = (z[free] - zb) / (zt - zb)
            b = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, bins - 1)
            np.add.at(sums, b, vx[free] / v)
            np.add.at(counts, b, 1.0)
        prof = sums / np.maximum(counts, 1)
    return dict(path=path, n=int(sel.sum()), frames=len(frames), mu=mu_mean, mu_half=mu_half,
                inertial=inertial, profile=prof, edges=edges)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="t_from", type=float, default=None,
                    help="start of the steady window (s); default: the second half of the shear")
    ap.add_argument("--bins", type=int, default=12)
    a = ap.parse_args()
    for path in a.runs:
        try:
            r = summarise(path, a.t_from, a.bins)
        except (OSError, KeyError) as e:
            sys.exit(f"{path}: {e}")
        p = r["profile"]
        print(f"{path}: mu_a = {r['mu']:.4f} +- {r['mu_half']:.4f} (95%, 10 blocks of "
              f"{r['n'] // 10} records), I = {r['inertial']:.2e}, {r['frames']} frames")
        print("  (z - z_b)/H  vx/V")
        for k in range(len(p)):
            print(f"  {0.5 * (r['edges'][k] + r['edges'][k + 1]):.3f}       {p[k]:+.3f}")
        print(f"  first bin {p[0]:+.3f}, last bin {p[-1]:+.3f}: slip at the bottom wall "
              f"{p[0]:.3f} V, at the top wall {1 - p[-1]:.3f} V")


if __name__ == "__main__":
    main()
