#!/usr/bin/env python3
"""The pressure criterion's best surface against the contact network's weakest surface
(docs/validation.md "The criterion against the contact truth"), per scale, over simulator runs
that carry the in-run contact truth (contact_weakest_rows, contact_weakest_normal).

For every pressure frame but the first (the prepared packing) and every scale asked, the frame's
best surface is searched by `liqcrit analyze --criteria surface --coarse-grain SCALE` (at the
run's criterion_slope) and compared with the contact truth at the last record at or before the
frame's time:
  - the mean over columns of |row(pressure-best) - row(contact-weakest)|, in rows, per frame;
  - its control: the same distance with the contact truth of the same frame index of another run
    (runs paired cyclically), the distance two unrelated surfaces of these layers have;
  - on frames the surface flags liquefied (sigma_n - best <= 0.04 sigma_n), the share whose
    contact truth is <= 0.04 sigma_n; and on frames whose contact truth is <= 0.04, the share the
    surface flags.
Intervals: 95% percentile bootstrap over runs (2000 resamples, seed 1).

Usage: scripts/contact_distance.py [--scales none,model] [--exe LIQCRIT] RUN.nc...
Prints one table; writes nothing but a scratch folder it removes.
"""
import argparse
import os
import sys
import tempfile

import netCDF4
import numpy as np

from run_stats import analyze_frames, fmt, mean_band

TOLERANCE = 0.04  # liqcrit's default tolerance (validate --tolerance)


def frame_rows(exe, run, scale, scratch):
    rows, liquefied = analyze_frames(exe, run, scale, "surface", scratch,
                                     ["surface_rows", "surface_liquefied"])
    return rows, liquefied == 1


def contact_at_frames(run):
    with netCDF4.Dataset(run) as r:
        t = np.asarray(r["time"][:], float)
        ft = np.asarray(r["frame_time"][:], float)
        rows = np.ma.filled(r["contact_weakest_rows"][:].astype(float), np.nan)
        rows[rows < 0] = np.nan
        low = np.asarray(r["contact_weakest_normal"][:], float)
    k = np.searchsorted(t, ft, side="right") - 1
    ok = k >= 0
    kk = np.where(ok, k, 0)
    return np.where(ok[:, None], rows[kk], np.nan), np.where(ok, low[kk], np.nan)


def distance(a, b):
    d = np.abs(a - b)
    return np.nanmean(np.where(np.isfinite(d), d, np.nan), axis=1)


def band(per_run, rng):
    return fmt(mean_band(per_run, rng))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--scales", default="none,model")
    ap.add_argument("--exe", default=os.environ.get("LIQCRIT_EXE", "liqcrit"))
    o = ap.parse_args()
    truth = [contact_at_frames(r) for r in o.runs]
    with tempfile.TemporaryDirectory() as scratch:
        for scale in o.scales.split(","):
            rows = [frame_rows(o.exe, r, scale, scratch) for r in o.runs]
            dist, ctrl, flagged_low, low_flagged = [], [], [], []
            n_flag = n_low = 0
            for i, ((pr, liq), (cr, cw)) in enumerate(zip(rows, truth)):
                other = truth[(i + 1) % len(truth)][0]
                n = min(len(pr), len(cr), len(other))
                sel = slice(1, n)  # frame 0: the prepared packing
                dist.append(np.nanmean(distance(pr[sel], cr[sel])))
                ctrl.append(np.nanmean(distance(pr[sel], other[sel])))
                f, low = liq[sel], cw[sel] <= TOLERANCE
                n_flag += int(f.sum())
                n_low += int(low.sum())
                flagged_low.append(np.mean(low[f]) if f.any() else np.nan)
                low_flagged.append(np.mean(f[low]) if low.any() else np.nan)
            rng = np.random.default_rng(1)
            frames = sum(min(len(p[0]), len(c[0])) - 1 for p, c in zip(rows, truth))
            print(f"scale {scale}: {len(o.runs)} runs, {frames} frames")
            print(f"  mean row distance, pressure-best to contact-weakest: {band(dist, rng)}")
            print(f"  control (contact truth of another run):               {band(ctrl, rng)}")
            print(f"  frames flagged liquefied: {n_flag}; of them with contact truth <= "
                  f"{TOLERANCE}: {band(flagged_low, rng)}")
            print(f"  frames with contact truth <= {TOLERANCE}: {n_low}; of them flagged: "
                  f"{band(low_flagged, rng)}")


if __name__ == "__main__":
    sys.exit(main())
