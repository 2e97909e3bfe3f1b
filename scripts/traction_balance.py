#!/usr/bin/env python3
"""What the grains carry across the criterion's best plane and best surface, per frame.

Reads run files written by `liqcrit simulate` with a grid fluid (the frame variables
planar_frame_row, surface_frame_rows, *_contact_normal, *_contact_shear, surface_form_drag and
pore_pressure) and prints, over all frames but the prepared packing (frame 0):

- balance: (t_n + <P>) / sigma_n, where t_n is the contact normal traction across the best
  plane (surface) and <P> its average pressure (the surface's projected average). In
  equilibrium it is 1 for any surface (docs/validation.md "Tractions"); above 1, the grains do
  not feel all of the pressure the criterion reports. The same with the map smoothed by 1-2-1
  weights in z and x (zero beyond the walls) tests whether the grains feel the pressure over
  about three cells, as the fluid force's interpolation implies. The same with S = model, the
  simulator's own operator (1-2-1 in z only, wall rows 3-1; docs/physics.md section 3.7, what
  `analyze --coarse-grain model` applies). The control is the plane through the middle pressure
  row (middle_contact_normal), which no search chose.
- the contact shear traction t_s / sigma_n and mu_a at the frame time, and their correlation;
- at the frames whose best plane (surface) is liquefied (sigma_n - <P> <= TOL sigma_n): t_n and
  t_s across it.

Values are medians with 95% intervals from a bootstrap over runs (2000 replicates, seed 1).
Usage: scripts/traction_balance.py [--tolerance 0.04] RUN.nc...
"""
import argparse
import sys

import netCDF4
import numpy as np


def per_run(path, tol):
    d = netCDF4.Dataset(path)
    need = ["planar_frame_row", "surface_frame_rows", "planar_contact_normal",
            "surface_contact_normal", "planar_contact_shear", "surface_contact_shear",
            "surface_form_drag", "middle_contact_normal", "pore_pressure"]
    missing = [n for n in need if n not in d.variables]
    if missing:
        sys.exit(f"{path}: no variable {missing[0]} (a run without tractions: simulate it with "
                 "a grid fluid and a liqcrit that writes them)")
    sn = float(d["pore_pressure"].sigma_n)
    t, ft = d["time"][:], d["frame_time"][:]
    mu = d["mu_a"][:]
    rows, srows = d["planar_frame_row"][:], d["surface_frame_rows"][:]
    maps = np.asarray(d["pore_pressure"][:], float)
    # Every variable read once, whole.
    tn, ts = d["planar_contact_normal"][:], d["planar_contact_shear"][:]
    stn, sts = d["surface_contact_normal"][:], d["surface_contact_shear"][:]
    mid, drag = d["middle_contact_normal"][:], d["surface_form_drag"][:]
    out = {k: [] for k in ["plane_model", "surface_model", "middle_model",
                           "plane_smooth", "surface_smooth", "middle_balance", "plane_balance",
                           "surface_balance", "plane_ts", "surface_ts", "mu", "liq_tn", "liq_ts",
                           "drag", "liq", "pliq_tn", "pliq_ts"]}
    cols = np.arange(maps.shape[2])
    for f in range(1, len(ft)):
        if rows[f] < 0 or np.any(srows[f] < 0):
            continue
        k = int(np.argmin(np.abs(t - ft[f])))
        p, row, srow = maps[f], int(rows[f]), np.asarray(srows[f], int)
        sm = smooth121(p)
        mo = model_z(p)
        out["plane_model"].append(float(tn[f]) + float(mo[row].mean()) / sn)
        out["surface_model"].append(float(stn[f]) + float(mo[srow, cols].mean()) / sn)
        out["middle_model"].append(float(mid[f]) + float(mo[p.shape[0] // 2].mean()) / sn)
        pp, ps = float(p[row].mean()), float(p[srow, cols].mean())
        out["plane_smooth"].append(float(tn[f]) + float(sm[row].mean()) / sn)
        out["surface_smooth"].append(float(stn[f]) + float(sm[srow, cols].mean()) / sn)
        out["middle_balance"].append(float(mid[f]) + float(p[p.shape[0] // 2].mean()) / sn)
        out["plane_balance"].append(float(tn[f]) + pp / sn)
        out["surface_balance"].append(float(stn[f]) + ps / sn)
        out["plane_ts"].append(float(ts[f]))
        out["surface_ts"].append(float(sts[f]))
        out["drag"].append(float(drag[f]))
        out["mu"].append(float(mu[k]))
        if sn - pp <= tol * sn:
            out["pliq_tn"].append(float(tn[f]))
            out["pliq_ts"].append(float(ts[f]))
        liq = sn - ps <= tol * sn
        out["liq"].append(liq)
        if liq:
            out["liq_tn"].append(float(stn[f]))
            out["liq_ts"].append(float(sts[f]))
    return {k: np.asarray(v, float) for k, v in out.items()}


def smooth121(p):
    """The map smoothed by 1-2-1 weights along z (zero outside the walls) and x (periodic)."""
    z = np.pad(p, ((1, 1), (0, 0)))
    q = 0.25 * z[:-2] + 0.5 * z[1:-1] + 0.25 * z[2:]
    return 0.25 * np.roll(q, 1, axis=1) + 0.5 * q + 0.25 * np.roll(q, -1, axis=1)


def model_z(p):
    """The simulator's operator (docs/physics.md 3.7): 1-2-1 in z, the wall ghost folded onto
    the boundary row (3/4, 1/4); nothing in x."""
    if p.shape[0] == 1:
        return p.copy()
    z = np.concatenate([p[:1], p, p[-1:]])
    return 0.25 * z[:-2] + 0.5 * z[1:-1] + 0.25 * z[2:]


def boot(runs, stat, rng, n=2000):
    point = stat(runs)
    reps = []
    for _ in range(n):
        pick = [runs[i] for i in rng.integers(0, len(runs), len(runs))]
        v = stat(pick)
        if np.isfinite(v):
            reps.append(v)
    lo, hi = (np.percentile(reps, [2.5, 97.5]) if reps else (np.nan, np.nan))
    return f"{point:.3g} [{lo:.3g}, {hi:.3g}]"


def pooled(key, fn=np.median):
    def stat(runs):
        v = np.concatenate([r[key] for r in runs])
        return fn(v) if len(v) else np.nan
    return stat


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--tolerance", type=float, default=0.04)
    a = ap.parse_args()
    runs = [per_run(p, a.tolerance) for p in a.runs]
    rng = np.random.default_rng(1)
    frames = sum(len(r["mu"]) for r in runs)
    liq = sum(len(r["liq_tn"]) for r in runs)
    pliq = sum(len(r["pliq_tn"]) for r in runs)
    print(f"{len(runs)} runs, {frames} frames ({pliq} with the best plane liquefied, {liq} with "
          f"the best surface, "
          f"tolerance {a.tolerance}); medians, 95% intervals over runs")
    print("| quantity | middle plane (control) | best plane | best surface |")
    print("|---|---|---|---|")
    print(f"| (t_n + <P>) / sigma_n | {boot(runs, pooled('middle_balance'), rng)} | "
          f"{boot(runs, pooled('plane_balance'), rng)} | "
          f"{boot(runs, pooled('surface_balance'), rng)} |")
    print(f"| (t_n + <P smoothed 1-2-1>) / sigma_n | - | {boot(runs, pooled('plane_smooth'), rng)} | "
          f"{boot(runs, pooled('surface_smooth'), rng)} |")
    print(f"| (t_n + <S P>) / sigma_n, S = model (1-2-1 in z) | "
          f"{boot(runs, pooled('middle_model'), rng)} | {boot(runs, pooled('plane_model'), rng)} | "
          f"{boot(runs, pooled('surface_model'), rng)} |")
    print(f"| t_s / sigma_n | - | {boot(runs, pooled('plane_ts'), rng)} | "
          f"{boot(runs, pooled('surface_ts'), rng)} |")

    def corr(key):
        def stat(rs):
            x = np.concatenate([r[key] for r in rs])
            y = np.concatenate([r["mu"] for r in rs])
            return np.corrcoef(x, y)[0, 1] if len(x) > 2 else np.nan
        return stat
    print(f"| correlation of t_s / sigma_n with mu_a | - | {boot(runs, corr('plane_ts'), rng)} | "
          f"{boot(runs, corr('surface_ts'), rng)} |")
    print(f"| surface form drag / sigma_n | - | - | {boot(runs, pooled('drag'), rng)} |")
    print(f"| t_n / sigma_n, frames where it is liquefied | - | "
          f"{boot(runs, pooled('pliq_tn'), rng)} | {boot(runs, pooled('liq_tn'), rng)} |")
    print(f"| t_s / sigma_n, frames where it is liquefied | - | "
          f"{boot(runs, pooled('pliq_ts'), rng)} | {boot(runs, pooled('liq_ts'), rng)} |")


if __name__ == "__main__":
    main()
