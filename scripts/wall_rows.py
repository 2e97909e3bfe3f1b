#!/usr/bin/env python3
"""The rows next to the walls: does the row mean of the pore pressure zig-zag there?

Reads run files written by `liqcrit simulate` with a grid fluid (frame variable pore_pressure,
frame_time; planar_frame_row and surface_frame_rows where the run has them) and prints, over the
frames after --skip seconds (frame 0, the prepared packing, is always left out):

- m_k, the row mean of P over x (masked cells left out), and its second difference
  d_k = m_{k-1} - 2 m_k + m_{k+1} for the rows k = 0 .. nz-1. On the wall rows the value
  beyond the wall is the ghost of a drained wall at P = 0, m_{-1} = -m_0 (--ghost dirichlet,
  the default: the ghost of the pressure equation, docs/fluid.md "The implicit step"; then
  d_0 = m_1 - 3 m_0, and with a quasi-steady P, d_k = (eta / k) dz^2 s_k, the row's source) or
  none (--ghost none: d_0 and d_{nz-1} are left out);
- rms ratio: the rms over frames of d_k on the two rows next to each wall (0, 1 at the bottom,
  nz-2, nz-1 at the top; 1, 2 and nz-3, nz-2 with --ghost none) over the rms of d_k on the
  interior rows (5 <= k <= nz-6);
- sign change: the share of frames where d_k and d_{k+1} have opposite signs, for the first
  pair of rows next to each wall ((0, 1) and (nz-2, nz-1); (1, 2) and (nz-3, nz-2) with
  --ghost none) and, pooled, for every pair of interior rows. White noise gives 0.5; a zig-zag
  from row to row gives more;
- the share of the best planes (planar_frame_row) and of the best surfaces' cells
  (surface_frame_rows) that lie in the three rows next to either wall (0-2, nz-3..nz-1), against
  6 / nz for rows drawn evenly;
- with --filter model, the same statistics of S P, the simulator's own coarse-graining in z
  (1-2-1, wall rows 3-1; docs/physics.md section 3.7).

One line per run, then the mean and the range (min - max) over the runs.
With --profile, the rms of d_k per row (over the interior rms), with the row's distance from
each wall in mm (mean dz of the run), and the sign-change share per pair, for the first run.
Then, per band of distance from each wall (--bands, mm), the rms of d_k over the rows whose
centre lies in the band, over the interior rms: a pattern set by the grid shrinks with the
cells, one set by the grains keeps its width in mm.
With --grains (runs with grain snapshots), the free grains' mean v_x / V and rms v_z per 4 mm
band of height above the lowest wall grain: where the layer shears and how much the grains move
vertically there. These come first, and runs without a map (fluid.model = none, the dry
control) get only them.
Usage: scripts/wall_rows.py [--skip 0.005] [--filter none|model] [--ghost dirichlet|none]
                            [--bands 2,4,6,8,12,16] [--profile] [--grains] RUN.nc...
Needs /usr/bin/python3 with netCDF4 and numpy.
"""
import argparse
import sys

import netCDF4
import numpy as np


def model_z(p):
    """1-2-1 in z per column, the wall rows 3-1 (docs/physics.md section 3.7)."""
    up = np.vstack([p[1:], p[-1:]])
    down = np.vstack([p[:1], p[:-1]])
    return 0.25 * down + 0.5 * p + 0.25 * up


def per_run(path, skip, filt, ghost):
    d = netCDF4.Dataset(path)
    if "pore_pressure" not in d.variables:
        sys.exit(f"{path}: no variable pore_pressure (a run without a grid fluid)")
    maps = np.ma.filled(d["pore_pressure"][:], np.nan).astype(float)
    ft = np.asarray(d["frame_time"][:], float)
    keep = [f for f in range(1, len(ft)) if ft[f] >= ft[0] + skip]
    if len(keep) < 4:
        sys.exit(f"{path}: {len(keep)} frames after --skip {skip}; need at least 4")
    nz = maps.shape[1]
    if nz < 12:
        sys.exit(f"{path}: {nz} rows; the statistics need at least 12")
    if filt == "model":
        maps = np.stack([model_z(m) for m in maps])
    m = np.nanmean(maps[keep], axis=2)  # frames x rows
    dd = np.full_like(m, np.nan)
    dd[:, 1:-1] = m[:, :-2] - 2.0 * m[:, 1:-1] + m[:, 2:]
    first = 1
    if ghost == "dirichlet":
        dd[:, 0] = m[:, 1] - 3.0 * m[:, 0]
        dd[:, -1] = m[:, -2] - 3.0 * m[:, -1]
        first = 0
    b, t = first, nz - 1 - first  # the wall rows with a d_k
    interior = list(range(5, nz - 5))
    with np.errstate(invalid="ignore"):
        rms = np.sqrt(np.mean(dd ** 2, axis=0))
    rms_int = np.sqrt(np.nanmean(dd[:, interior] ** 2))
    change = np.full(nz - 1, np.nan)  # pair (k, k+1)
    for k in range(first, nz - 1 - first):
        change[k] = np.mean(dd[:, k] * dd[:, k + 1] < 0.0)
    inner_pairs = [k for k in interior if k + 1 in interior]
    out = {
        "frames": len(keep), "nz": nz,
        "rms_bottom": float(np.sqrt(np.mean(dd[:, [b, b + 1]] ** 2)) / rms_int),
        "rms_top": float(np.sqrt(np.mean(dd[:, [t - 1, t]] ** 2)) / rms_int),
        "change_bottom": float(change[b]), "change_top": float(change[t - 1]),
        "change_interior": float(np.mean(change[inner_pairs])),
        "profile_rms": rms / rms_int, "profile_change": change,
        "z": np.asarray(d["z"][:], float),
        "dd": dd, "rms_int": rms_int,
    }
    band = set([0, 1, 2, nz - 3, nz - 2, nz - 1])
    if "planar_frame_row" in d.variables:
        rows = np.asarray(d["planar_frame_row"][:], int)[keep]
        rows = rows[rows >= 0]
        out["plane_band"] = float(np.mean([r in band for r in rows])) if len(rows) else np.nan
    if "surface_frame_rows" in d.variables:
        srows = np.asarray(d["surface_frame_rows"][:], int)[keep].ravel()
        srows = srows[srows >= 0]
        out["surface_band"] = float(np.mean([r in band for r in srows])) if len(srows) else np.nan
    out["even_band"] = 6.0 / nz
    return out


def shear_velocity(d):
    """V from the run's scene text ([shear] velocity), or nan."""
    section = ""
    for line in str(getattr(d, "scene", "")).splitlines():
        line = line.strip()
        if line.startswith("["):
            section = line
        elif section == "[shear]" and line.startswith("velocity") and "=" in line:
            return float(line.split("=", 1)[1])
    return float("nan")


def grain_bands(paths, skip):
    print("# free grains per 4 mm band from the bottom wall: mean v_x / V, rms v_z (m/s), "
          "over the frames after --skip")
    for path in paths:
        d = netCDF4.Dataset(path)
        if "grain_vz" not in d.variables:
            print(f"{path}: no grain snapshots")
            continue
        ft = np.asarray(d["frame_time"][:], float)
        keep = [f for f in range(1, len(ft)) if ft[f] >= ft[0] + skip]
        kind = np.asarray(d["grain_kind"][:])
        free = kind == 0
        z = np.asarray(d["grain_z"][:], float)[keep]
        vx = np.asarray(d["grain_vx"][:], float)[keep]
        vz = np.asarray(d["grain_vz"][:], float)[keep]
        zz = 1e3 * (z - z[:, ~free].min(axis=1, keepdims=True))  # from the lowest wall grain
        v = shear_velocity(d)
        print(f"{path} ({len(keep)} frames, V = {v:g} m/s)")
        print("band_mm vx/V rms_vz")
        for lo in np.arange(0.0, zz[:, free].max(), 4.0):
            sel = (zz >= lo) & (zz < lo + 4.0) & free[None, :]
            if sel.any():
                print(f"{lo:g}-{lo + 4:g} {vx[sel].mean() / v:.3f} {vz[sel].std():.4f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--skip", type=float, default=0.005,
                    help="leave out the frames of the first SKIP seconds of shear (default 0.005)")
    ap.add_argument("--filter", choices=["none", "model"], default="none")
    ap.add_argument("--ghost", choices=["dirichlet", "none"], default="dirichlet")
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--grains", action="store_true",
                    help="also the free grains' mean v_x / V and rms v_z per 4 mm band from the "
                    "bottom wall (runs with grain snapshots)")
    ap.add_argument("--bands", default="2,4,6,8,12,16",
                    help="upper edges (mm) of the distance bands from each wall (default "
                    "2,4,6,8,12,16)")
    a = ap.parse_args()
    keys = ["rms_bottom", "rms_top", "change_bottom", "change_top", "change_interior",
            "plane_band", "surface_band", "even_band"]
    if a.grains:
        grain_bands(a.runs, a.skip)
        # A dry control (fluid.model = none) has grains but no map: the bands only.
        a.runs = [p for p in a.runs if "pore_pressure" in netCDF4.Dataset(p).variables]
        if not a.runs:
            return
    res = [per_run(p, a.skip, a.filter, a.ghost) for p in a.runs]
    print(f"# filter {a.filter}, ghost {a.ghost}; rms of d_k near the wall over the interior's; sign-change share "
          f"of the first pair of rows; share of best planes / surface cells in the 3 rows next "
          f"to either wall")
    print("run frames nz " + " ".join(keys))
    for p, r in zip(a.runs, res):
        vals = " ".join(f"{r.get(k, np.nan):.3f}" for k in keys)
        print(f"{p} {r['frames']} {r['nz']} {vals}")
    if len(res) > 1:
        for name, f in [("mean", np.nanmean), ("min", np.nanmin), ("max", np.nanmax)]:
            vals = " ".join(f"{f([r.get(k, np.nan) for r in res]):.3f}" for k in keys)
            print(f"{name} {sum(r['frames'] for r in res)} - {vals}")
    edges = [0.0] + [float(v) for v in a.bands.split(",")]
    print("# rms of d_k over the rows whose centre lies in each band of distance from the wall, "
          "over the interior's (mean over runs; min - max)")
    print("band_mm bottom top")
    for lo, hi in zip(edges[:-1], edges[1:]):
        cols = {"bottom": [], "top": []}
        for r in res:
            z = r["z"]
            nz = r["nz"]
            dz = (z[-1] - z[0]) / (nz - 1)
            zb = 1e3 * (np.arange(nz) + 0.5) * dz
            for side, dist in (("bottom", zb), ("top", zb[::-1])):
                rows = [k for k in range(nz) if lo <= dist[k] < hi and np.isfinite(r["dd"][0, k])]
                cols[side].append(np.sqrt(np.mean(r["dd"][:, rows] ** 2)) / r["rms_int"]
                                  if rows else np.nan)
        txt = " ".join(f"{np.nanmean(v):.2f} ({np.nanmin(v):.2f}-{np.nanmax(v):.2f})"
                       for v in cols.values())
        print(f"{lo:g}-{hi:g} {txt}")
    if a.profile:
        r = res[0]
        z = r["z"]
        dz = (z[-1] - z[0]) / (len(z) - 1)
        print("# row z_from_bottom_mm z_from_top_mm rms(d_k)/rms_interior sign_change(k,k+1)")
        for k in range(r["nz"]):
            ch = r["profile_change"][k] if k < r["nz"] - 1 else np.nan
            zb, zt = 1e3 * (k + 0.5) * dz, 1e3 * (r["nz"] - k - 0.5) * dz
            print(f"{k} {zb:.1f} {zt:.1f} {r['profile_rms'][k]:.3f} {ch:.3f}")


if __name__ == "__main__":
    main()
