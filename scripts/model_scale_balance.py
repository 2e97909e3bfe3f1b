#!/usr/bin/env python3
"""The vertical balance on the surfaces searched at the model scale (issue 21 item 3(a)).

Reads run files of `liqcrit simulate` run with `criterion.coarse_grain = model` (checked: the
attribute criterion_coarse_grain), so that the frame's best surface and best plane
(surface_frame_rows, planar_frame_row) were searched on the filtered map S P. Per frame (all but
frame 0, the prepared packing, and those before --skip seconds of shear) it computes

    B = (t_n + <S P>) / sigma_n

with t_n the contact normal traction across the surface (surface_contact_normal, already over
sigma_n), S the simulator's operator (1-2-1 in z, the wall ghost folded onto the boundary row:
scripts/traction_balance.py model_z, docs/physics.md section 3.7) and <.> the mean over the
columns of the surface's cells. In equilibrium B = 1 on a horizontal plane; on an inclined
surface the pressure's sideways push (the form drag) is left out. The control is the plane
through the middle row, which no search chose.

Prints, per permeability (the runs grouped by their fluid permeability), for the best surface,
the best plane and the middle plane: the median of B over the pooled frames with a 95% bootstrap
interval over runs (2000 replicates, seed 1), the range of the runs' own medians, and the number
of runs and frames; then, as diagnostics of the surface's departure, its median by the surface's
number of steps, on the map filtered 1-2-1 in x as well, and the map's roughness in x (the rms
of S P minus its 1-2-1 filter in x, over sigma_n), and the same balance on the contact
network's weakest surface (contact_weakest_normal + <S P> on contact_weakest_rows, at the records
at frame times: a stepped surface no pressure search chose); then each run's median. The target of issue 21 item 3(a): the surface's
median within 1 +- 0.02.

Usage: scripts/model_scale_balance.py [--skip SECONDS] RUN.nc...
"""
import argparse
import os
import sys

import netCDF4
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from traction_balance import model_z  # noqa: E402  (the same operator as the traction table)


def permeability(scene):
    """fluid.permeability from the run's scene text (the attribute `scene`)."""
    section = ""
    for line in scene.splitlines():
        line = line.strip()
        if line.startswith("["):
            section = line.strip("[]")
        elif section == "fluid" and line.split("=")[0].strip() == "permeability":
            return float(line.split("=", 1)[1])
    sys.exit("no fluid.permeability in the run's scene")


def per_run(path, skip):
    d = netCDF4.Dataset(path)
    scale = getattr(d, "criterion_coarse_grain", None)
    if scale != "model":
        sys.exit(f"{path}: criterion_coarse_grain is {scale!r}, not 'model' (simulate with "
                 "--set criterion.coarse_grain=model)")
    for name in ["planar_frame_row", "surface_frame_rows", "planar_contact_normal",
                 "surface_contact_normal", "middle_contact_normal", "pore_pressure"]:
        if name not in d.variables:
            sys.exit(f"{path}: no variable {name} (a run without tractions)")
    sn = float(d["pore_pressure"].sigma_n)
    k = permeability(d.scene)
    ft = np.asarray(d["frame_time"][:], float)
    rows = np.asarray(d["planar_frame_row"][:])
    srows = np.asarray(d["surface_frame_rows"][:])
    tn = np.asarray(d["planar_contact_normal"][:], float)
    stn = np.asarray(d["surface_contact_normal"][:], float)
    mid = np.asarray(d["middle_contact_normal"][:], float)
    maps = np.asarray(d["pore_pressure"][:], float)
    t = np.asarray(d["time"][:], float)
    has_weakest = "contact_weakest_rows" in d.variables
    if has_weakest:
        wrows = np.asarray(d["contact_weakest_rows"][:])
        wn = np.asarray(d["contact_weakest_normal"][:], float)
    t0 = ft[0]
    out = {"surface": [], "plane": [], "middle": [], "surface_zx": [], "steps": [],
           "x_rough": [], "weakest": []}
    cols = np.arange(maps.shape[2])
    for f in range(1, len(ft)):
        if ft[f] - t0 < skip or rows[f] < 0 or np.any(srows[f] < 0):
            continue
        mo = model_z(maps[f])
        out["surface"].append(stn[f] + mo[np.asarray(srows[f], int), cols].mean() / sn)
        out["plane"].append(tn[f] + mo[int(rows[f])].mean() / sn)
        out["middle"].append(mid[f] + mo[maps.shape[1] // 2].mean() / sn)
        # Diagnostics: the same surface on the map also filtered 1-2-1 in x (periodic), and the
        # surface's steps (sum of |row change| between neighbouring columns, across x = 0 too).
        mx = 0.25 * np.roll(mo, 1, axis=1) + 0.5 * mo + 0.25 * np.roll(mo, -1, axis=1)
        r = np.asarray(srows[f], int)
        out["surface_zx"].append(stn[f] + mx[r, cols].mean() / sn)
        out["steps"].append(np.abs(np.diff(np.r_[r, r[:1]])).sum())
        out["x_rough"].append(np.sqrt(np.mean((mo - mx) ** 2)) / sn)  # the map's roughness in x
        # The control no pressure search chose: the contact network's weakest surface at the
        # record of the frame's time, with S P on its rows.
        i = int(np.argmin(np.abs(t - ft[f])))
        if has_weakest and abs(t[i] - ft[f]) <= 1e-9 and np.all(wrows[i] >= 0):
            out["weakest"].append(wn[i] + mo[np.asarray(wrows[i], int), cols].mean() / sn)
    return k, {key: np.asarray(v, float) for key, v in out.items()}


def boot(runs, key, rng, n=2000):
    def stat(rs):
        return float(np.median(np.concatenate([r[key] for r in rs])))
    reps = [stat([runs[i] for i in rng.integers(0, len(runs), len(runs))]) for _ in range(n)]
    lo, hi = np.percentile(reps, [2.5, 97.5])
    return stat(runs), lo, hi


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--skip", type=float, default=0.0,
                    help="leave out the frames of the first SECONDS of shear (default 0)")
    a = ap.parse_args()
    groups = {}
    for p in a.runs:
        k, r = per_run(p, a.skip)
        groups.setdefault(k, []).append((p, r))
    rng = np.random.default_rng(1)
    print(f"frames after {a.skip:g} s of shear; medians of (t_n + <S P>) / sigma_n, 95% bootstrap "
          "intervals over runs, range of the runs' medians")
    print("| k (m^2) | runs | frames | best surface | best plane | middle plane (control) |")
    print("|---|---|---|---|---|---|")
    for k in sorted(groups, key=lambda v: -(v or 0)):
        runs = [r for _, r in groups[k]]
        cells = []
        for key in ["surface", "plane", "middle"]:
            m, lo, hi = boot(runs, key, rng)
            per = [float(np.median(r[key])) for r in runs]
            cells.append(f"{m:.4f} [{lo:.4f}, {hi:.4f}] (runs {min(per):.4f}-{max(per):.4f})")
        frames = sum(len(r["surface"]) for r in runs)
        print(f"| {k:g} | {len(runs)} | {frames} | " + " | ".join(cells) + " |")
    print()
    print("diagnostics, best surface: median balance by its steps (sum of |row change|), and on "
          "the map filtered 1-2-1 in x as well")
    print("| k (m^2) | steps 0-4 | steps 5-8 | steps >= 9 | z and x filtered | "
          "rms(S P - its x filter) / sigma_n | weakest contact surface (frames) |")
    print("|---|---|---|---|---|---|---|")
    for k in sorted(groups, key=lambda v: -(v or 0)):
        runs = [r for _, r in groups[k]]
        b = np.concatenate([r["surface"] for r in runs])
        st = np.concatenate([r["steps"] for r in runs])
        cells = []
        for lo, hi in [(0, 4), (5, 8), (9, 10**9)]:
            m = (st >= lo) & (st <= hi)
            cells.append(f"{np.median(b[m]):.4f} (n {m.sum()})" if m.any() else "- (n 0)")
        m, lo, hi = boot(runs, "surface_zx", rng)
        cells.append(f"{m:.4f} [{lo:.4f}, {hi:.4f}]")
        m, lo, hi = boot(runs, "x_rough", rng)
        cells.append(f"{m:.4f} [{lo:.4f}, {hi:.4f}]")
        if all(len(r["weakest"]) for r in runs):
            m, lo, hi = boot(runs, "weakest", rng)
            n = sum(len(r["weakest"]) for r in runs)
            cells.append(f"{m:.4f} [{lo:.4f}, {hi:.4f}] ({n})")
        else:
            cells.append("-")
        print(f"| {k:g} | " + " | ".join(cells) + " |")
    print()
    for k in sorted(groups, key=lambda v: -(v or 0)):
        for p, r in groups[k]:
            print(f"{os.path.basename(p)} k={k:g} frames={len(r['surface'])} "
                  f"surface={np.median(r['surface']):.4f} plane={np.median(r['plane']):.4f} "
                  f"middle={np.median(r['middle']):.4f}")


if __name__ == "__main__":
    main()
