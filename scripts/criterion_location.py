#!/usr/bin/env python3
"""Where the best planes and surfaces sit across the layer (docs/validation.md).

Runs `liqcrit analyze RUN.nc --json -` on each run and histograms, over all frames, the row of
the best plane and the mean row of the best surface, as a share of frames per fifth of the
layer (row 0 is next to the bottom wall). Also reports the share of frames whose best plane is
in the bottom or top 4 rows, and the same for the frames where the best surface is liquefied.

Usage: scripts/criterion_location.py RUN.nc [...] [--liqcrit build/release/apps/liqcrit]
"""
import argparse
import json
import subprocess

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--liqcrit", default="build/release/apps/liqcrit")
    a = ap.parse_args()
    planes, surfaces, liq_planes, nz = [], [], [], None
    for run in a.runs:
        out = subprocess.run([a.liqcrit, "analyze", run, "--criteria", "planar,surface", "--json",
                              "-"], check=True, capture_output=True, text=True).stdout
        d = json.loads(out)
        nz = d["shape"][0]
        for f in d["frames"][1:]:  # frame 0: the prepared packing, P = 0
            planes.append(f["planar"]["best_row"])
            rows = f["surface"].get("rows") or []
            surfaces.append(float(np.mean(rows)) if rows else np.nan)
            if f["surface"]["liquefied"]:
                liq_planes.append(float(np.mean(rows)))
    planes, surfaces = np.array(planes, float), np.array(surfaces, float)
    edges = np.linspace(0, nz, 6)
    print(f"{len(a.runs)} runs, {len(planes)} frames, {nz} rows")
    print("| layer fifth (from the bottom) | best plane | best surface (mean row) |")
    print("|---|---|---|")
    for k in range(5):
        sel = lambda v: np.mean((v >= edges[k]) & (v < edges[k + 1]))
        print(f"| {k + 1} | {sel(planes):.3f} | {sel(surfaces):.3f} |")
    near = lambda v: np.mean((v < 4) | (v >= nz - 4))
    print(f"best plane within 4 rows of a wall: {near(planes):.3f} of frames "
          f"(8 of {nz} rows: {8 / nz:.3f} if uniform); best surface: {near(surfaces):.3f}; "
          f"liquefied surfaces: {len(liq_planes)} frames, {near(np.array(liq_planes)) if liq_planes else float('nan'):.3f} near a wall")


if __name__ == "__main__":
    main()
