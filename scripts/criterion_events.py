#!/usr/bin/env python3
"""Transient liquefaction events of a simulated run against the separating-surface criterion.

Usage: python3 scripts/criterion_events.py RUN.nc ANALYZE.json [--lag 1e-3]

RUN.nc is a `liqcrit simulate` run file (its mu_a series), ANALYZE.json the output of
`liqcrit analyze RUN.nc --json ANALYZE.json` (per-frame best plane and best surface). A friction
event is a run of mu_a records below a threshold (0.01, the paper's, and 0.05); it is "preceded"
by the criterion when some frame in the `lag` seconds before its last record has a best plane
(or surface) average >= sigma_n. Prints the events, the criterion frames with the lowest mu_a in
the `lag` after them, and the base rate of events in windows of length `lag`.
"""
import argparse
import json

import netCDF4
import numpy as np


def events(mu, threshold, gap=2):
    """Runs of record indices with mu < threshold (records at most `gap` apart join)."""
    runs = []
    for k in np.flatnonzero(mu < threshold):
        if runs and k - runs[-1][-1] <= gap:
            runs[-1].append(k)
        else:
            runs.append([k])
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("analysis")
    ap.add_argument("--lag", type=float, default=1e-3, help="window in seconds (default 1e-3)")
    a = ap.parse_args()
    with netCDF4.Dataset(a.run) as d:
        t = np.asarray(d["time"][:], dtype=float)
        mu = np.asarray(d["mu_a"][:], dtype=float)
    frames = json.load(open(a.analysis))["frames"]
    ft = np.array([f["time"] for f in frames])
    sn = np.array([f["sigma_n"] for f in frames])
    plane = np.array([f["planar"]["best_average"] for f in frames]) / sn
    surface = np.array([f["surface"]["best_average"] if "surface" in f else np.nan
                        for f in frames]) / sn
    print(f"{len(frames)} frames, {len(t)} mu_a records; frames with a plane >= sigma_n: "
          f"{int((plane >= 1).sum())}, with a surface >= sigma_n: {int((surface >= 1).sum())}")
    for threshold in (0.01, 0.05):
        runs = events(mu, threshold)
        by_plane = by_surface = 0
        print(f"mu_a < {threshold}: {len(runs)} events")
        for r in runs:
            end = t[r[-1]]
            before = (ft >= end - a.lag) & (ft <= end)
            p = plane[before].max() if before.any() else np.nan
            s = surface[before].max() if before.any() else np.nan
            by_plane += p >= 1
            by_surface += s >= 1
            print(f"  ending {end:.4f} s, min mu_a {mu[r].min():.4f}: in the {a.lag:g} s before, "
                  f"best plane {p:.3f}, best surface {s:.3f} sigma_n")
        print(f"  preceded by a plane >= sigma_n: {by_plane}, by a surface: {by_surface}")
    for k in np.flatnonzero(surface >= 1):
        after = (t > ft[k]) & (t <= ft[k] + a.lag)
        low = mu[after].min() if after.any() else np.nan
        print(f"criterion frame {ft[k]:.5f} s (surface {surface[k]:.3f}, plane {plane[k]:.3f}): "
              f"min mu_a in the {a.lag:g} s after {low:.4f}")
    starts = np.arange(0.0, t[-1], a.lag)
    hits = sum(bool(((t > s) & (t <= s + a.lag) & (mu < 0.05)).any()) for s in starts)
    print(f"base rate: windows of {a.lag:g} s with a mu_a < 0.05 record: {hits} of {len(starts)}")


if __name__ == "__main__":
    main()
