#!/usr/bin/env python3
"""Grid convergence of the criterion at a fixed physical scale (docs/validation.md "Grid
convergence at a fixed LENGTH"), from a study over fluid.grid_spacing
(datasets/studies/grid_length.ini).

Per grid spacing and per scale (the cell scale `none`, and the fixed tent LENGTH given by
--length), over the runs of that spacing:
  - the share of frames with max S P >= sigma_n (S: the scale's filter in z);
  - the 99th percentile of the best surface's average over sigma_n, over frames;
  - the best plane's median over sigma_n;
each a mean over runs with a 95% bootstrap interval over runs (2000 resamples, seed 1), from
`liqcrit analyze RUN --criteria p_max,planar,surface --coarse-grain SCALE` on every frame but
the first (the prepared packing). Then the recall of the surface and of the plane against the
friction drops (mu_a < 0.01, declustered 5 ms) with its block-bootstrap interval, from
`liqcrit validate --criteria-from-maps SCALE` on the same frames.

Usage: scripts/grid_length_scores.py STUDY_DIR [--length 4mm] [--exe LIQCRIT]
Prints one table; writes STUDY_DIR/grid_length_<spacing>_<scale>.json (validate's JSON).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import netCDF4
import numpy as np

from run_stats import analyze_frames, fmt, mean_band


def per_frame(exe, run, scale, scratch):
    sig, pmax, plane, surf = analyze_frames(
        exe, run, scale, "p_max,planar,surface", scratch,
        ["sigma_n", "p_max_best_average", "planar_best_average", "surface_best_average"])
    return pmax[1:] / sig[1:], plane[1:] / sig[1:], surf[1:] / sig[1:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("--length", default="4mm")
    ap.add_argument("--exe", default=os.environ.get("LIQCRIT_EXE", "liqcrit"))
    o = ap.parse_args()
    d = netCDF4.Dataset(os.path.join(o.study, "study.nc"))
    groups = {}
    for i in range(len(d["status"])):
        if d["status"][i] != 1:
            continue
        h = float(d["fluid.grid_spacing"][i])
        groups.setdefault(h, []).append(os.path.join(o.study, str(d["run_file"][i])))
    print("grid | scale | runs | share of frames with max S P >= sigma_n | best surface p99 / "
          "sigma_n | best plane median / sigma_n | surface recall (events) | plane recall")
    with tempfile.TemporaryDirectory() as scratch:
        for h in sorted(groups):
            runs = groups[h]
            for scale in ("none", o.length):
                rng = np.random.default_rng(1)
                share, p99, plane = [], [], []
                for run in runs:
                    pmax, pl, surf = per_frame(o.exe, run, scale, scratch)
                    share.append(np.mean(pmax >= 1.0))
                    p99.append(np.percentile(surf, 99))
                    plane.append(np.median(pl))
                tag = os.path.join(o.study, f"grid_length_{h:g}_{scale}.json")
                subprocess.run([o.exe, "validate", *runs, "--criteria-from-maps", scale,
                                "--decluster", "5 ms", "--null", "none", "--json", tag, "-q"],
                               check=True, stderr=subprocess.DEVNULL)
                v = json.load(open(tag))
                rec = {c["name"]: c["recall"] for c in v["criteria"]}
                r = lambda n: fmt((rec[n]["value"], rec[n]["lo"], rec[n]["hi"])) \
                    if rec[n]["value"] is not None else "-"
                print(f"{h * 1e3:g} mm | {scale} | {len(runs)} | {fmt(mean_band(share, rng))} | "
                      f"{fmt(mean_band(p99, rng), 4)} | {fmt(mean_band(plane, rng), 4)} | "
                      f"{r('surface')} ({len(v['events'])}) | {r('planar')}")


if __name__ == "__main__":
    sys.exit(main())
