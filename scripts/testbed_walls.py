#!/usr/bin/env python3
"""The walls of a test-bed study: velocity profile, slip and inertial numbers per group of runs.

For every completed run of each STUDY_DIR (the study.nc index written by `liqcrit study`), over
the frames of the second half of the shear (frame_time >= half the last frame time):

- the mean velocity profile v / V against the band height s (`profile_z`, 0 and 1 the wall centre
  lines), and its ratio to the no-slip line V s at the first free band and 5 and 10 bands from
  each wall (bottom: v_k / (V s_k); top: (V - v_k) / (V (1 - s_k)); 1 = no slip);
- the slip length of the bulk line (docs/simulator.md "Velocity profile and wall slip"): the
  least-squares line through the middle half of the bands, extended to each wall's centre line;
  b_bottom = v_B(0) / gamma_B and b_top = (V - v_B(1)) / gamma_B, in mean diameters (H = the mean
  `wall_height` over the same frames);
- the mean <P> / sigma_n and the share of cells at or below the cavitation floor
  (`cavitation_fraction`) over the second half;
- the run file's attributes inertial_number_bulk, _bottom, _top, _nominal (the simulator's own
  values over the second half), and the mean mu_a over the second half.

Each group (one value of the study key KEY, or the whole study) is printed as the median
[min, max] over its runs. With --svg FILE, the groups' median profiles are drawn against the
no-slip line (one curve per study and group).

Usage: scripts/testbed_walls.py STUDY_DIR[:KEY] [STUDY_DIR[:KEY] ...] [--key KEY] [--svg FILE]
(STUDY_DIR:KEY groups that study by its own key, e.g. rk:fluid.permeability)
"""
import argparse
import os
import sys

import netCDF4
import numpy as np


def run_summary(path):
    d = netCDF4.Dataset(path)
    try:
        # The shear velocity V: the scene's [shear] velocity, as the run file records the scene.
        section, v_shear = "", None
        for line in d.getncattr("scene").splitlines():
            line = line.strip()
            if line.startswith("["):
                section = line
            elif section == "[shear]" and line.split("=")[0].strip() == "velocity":
                v_shear = float(line.split("=")[1])
        if v_shear is None:
            sys.exit(f"testbed_walls.py: {path}: the recorded scene has no [shear] velocity")
        s = np.asarray(d["profile_z"][:], float)
        ft = np.asarray(d["frame_time"][:], float)
        prof = np.asarray(d["velocity_profile"][:], float)
        keep = ft >= 0.5 * ft[-1]
        keep[0] = False  # frame 0 is the prepared packing
        v = np.nanmean(prof[keep], axis=0) / v_shear
        t = np.asarray(d["time"][:], float)
        half = t >= 0.5 * t[-1]
        mu = float(np.nanmean(np.asarray(d["mu_a"][:], float)[half]))
        sigma_n = float(d.getncattr("sigma_n"))
        series = lambda name: (float(np.nanmean(np.asarray(d[name][:], float)[half]))
                               if name in d.variables else float("nan"))
        h = float(np.nanmean(np.asarray(d["wall_height"][:], float)[half]))
        dmean = 2.0 * float(np.mean(np.asarray(d["grain_radius"][:], float)))
        n = len(s)
        mid = slice(n // 4, n - n // 4)
        ok = np.isfinite(v[mid])
        slope, icpt = np.polyfit(s[mid][ok], v[mid][ok], 1)  # in V per unit s
        out = {
            "profile": v,
            "s": s,
            "mu_a": mu,
            "p_mean": series("p_mean") / sigma_n,
            "cavitation_fraction": series("cavitation_fraction"),
            "slip_length_bottom": icpt / slope * h / dmean,
            "slip_length_top": (1.0 - (icpt + slope)) / slope * h / dmean,
        }
        for k in (0, 5, 10):
            out[f"ratio_bottom_{k}"] = v[k] / s[k]
            out[f"ratio_top_{k}"] = (1.0 - v[n - 1 - k]) / (1.0 - s[n - 1 - k])
        for a in ("inertial_number_bulk", "inertial_number_bottom", "inertial_number_top",
                  "inertial_number_nominal"):
            out[a] = float(d.getncattr(a)) if a in d.ncattrs() else float("nan")
        return out
    finally:
        d.close()


def groups_of(study, key):
    d = netCDF4.Dataset(os.path.join(study, "study.nc"))
    groups = {}
    for i in range(len(d["status"])):
        if d["status"][i] != 1:
            continue
        value = f"{float(d[key][i]):g}" if key and key in d.variables else "all"
        groups.setdefault(value, []).append(os.path.join(study, str(d["run_file"][i])))
    d.close()
    return groups


def fmt(x):
    a = np.asarray(x, float)
    a = a[np.isfinite(a)]
    if len(a) == 0:
        return "-"
    g = lambda y: f"{y:.3g}"
    return f"{g(np.median(a))} [{g(a.min())}, {g(a.max())}]"


COLUMNS = [
    ("first-row slip, bottom / top", ("ratio_bottom_0", "ratio_top_0")),
    ("ratio 5 rows in, bottom / top", ("ratio_bottom_5", "ratio_top_5")),
    ("ratio 10 rows in, bottom / top", ("ratio_bottom_10", "ratio_top_10")),
    ("slip length (d), bottom / top", ("slip_length_bottom", "slip_length_top")),
    ("I bulk", ("inertial_number_bulk",)),
    ("I bottom / top", ("inertial_number_bottom", "inertial_number_top")),
    ("I nominal", ("inertial_number_nominal",)),
    ("mean mu_a", ("mu_a",)),
    ("mean <P> / sigma_n", ("p_mean",)),
    ("cells at or below cavitation", ("cavitation_fraction",)),
]


def svg(curves, path):
    W, H, L, B, R, T = 640, 420, 60, 50, 230, 20
    pw, ph = W - L - R, H - T - B
    xmin = min(0.0, min(float(np.nanmin(c[2])) for c in curves))
    xmax = max(1.0, max(float(np.nanmax(c[2])) for c in curves))
    X = lambda u: L + (u - xmin) / (xmax - xmin) * pw
    Y = lambda s: T + (1.0 - s) * ph
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"]
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">',
         f'<rect x="{L}" y="{T}" width="{pw}" height="{ph}" fill="none" stroke="black"/>',
         f'<line x1="{X(0)}" y1="{Y(0)}" x2="{X(1)}" y2="{Y(1)}" stroke="gray" '
         'stroke-dasharray="5,4"/>']
    for u in np.linspace(xmin, xmax, 5):
        o.append(f'<text x="{X(u):.1f}" y="{H - B + 16}" text-anchor="middle">{u:.2g}</text>')
    for s in (0, 0.25, 0.5, 0.75, 1):
        o.append(f'<text x="{L - 6}" y="{Y(s) + 4:.1f}" text-anchor="end">{s:g}</text>')
    o.append(f'<text x="{L + pw / 2}" y="{H - 10}" text-anchor="middle">mean grain velocity '
             'v / V (median over runs)</text>')
    o.append(f'<text transform="translate(16,{T + ph / 2}) rotate(-90)" text-anchor="middle">'
             's = (z - z_bottom) / (z_top - z_bottom)</text>')
    for i, (label, s, v) in enumerate(curves):
        c = colours[i % len(colours)]
        pts = " ".join(f"{X(a):.1f},{Y(b):.1f}" for a, b in zip(v, s) if np.isfinite(a))
        o.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="1.6"/>')
        y = T + 14 + 18 * i
        o.append(f'<line x1="{W - R + 10}" y1="{y - 4}" x2="{W - R + 30}" y2="{y - 4}" '
                 f'stroke="{c}" stroke-width="2"/>')
        o.append(f'<text x="{W - R + 34}" y="{y}">{label}</text>')
    y = T + 14 + 18 * len(curves)
    o.append(f'<line x1="{W - R + 10}" y1="{y - 4}" x2="{W - R + 30}" y2="{y - 4}" '
             'stroke="gray" stroke-dasharray="5,4"/>')
    o.append(f'<text x="{W - R + 34}" y="{y}">no slip (V s)</text>')
    o.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(o) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("studies", nargs="+")
    ap.add_argument("--key", default="walls.grain_diameter",
                    help="study key to group by (default walls.grain_diameter; a study without "
                         "it is one group)")
    ap.add_argument("--svg", help="write the groups' median profiles to this SVG file")
    ap.add_argument("--label", action="append", default=[], metavar="'STUDY, GROUP=TEXT'",
                    help="a group's name in the table and the SVG's legend (its default name, "
                         "e.g. 'rr, 0=shipped walls'); groups given one name are pooled; when any "
                         "is given, the SVG draws only the named groups")
    a = ap.parse_args()
    labels = dict(x.split("=", 1) for x in a.label)
    # Groups with the same --label text are pooled (e.g. two studies of the same scene).
    pooled = {}
    for arg in a.studies:
        study, _, key = arg.partition(":")
        if not os.path.isfile(os.path.join(study, "study.nc")):
            sys.exit(f"testbed_walls.py: {study}/study.nc: no study index")
        for value, runs in sorted(groups_of(study, key or a.key).items()):
            label = f"{os.path.basename(os.path.normpath(study))}, {value}"
            pooled.setdefault(labels.get(label, label), []).extend(runs)
    curves = []
    print("| group | runs | " + " | ".join(c[0] for c in COLUMNS) + " |")
    print("|---|---|" + "---|" * len(COLUMNS))
    for label, runs in pooled.items():
        rs = [run_summary(p) for p in runs]
        cells = [" / ".join(fmt([r[k] for r in rs]) for k in keys) for _, keys in COLUMNS]
        print(f"| {label} | {len(rs)} | " + " | ".join(cells) + " |")
        # Runs differ in their band count (the gap over the mean diameter): the median of the
        # profiles interpolated onto one grid of s.
        grid = np.linspace(0.0, 1.0, 101)
        lo = max(r["s"][0] for r in rs)
        hi = min(r["s"][-1] for r in rs)
        inner = grid[(grid >= lo) & (grid <= hi)]
        prof = [np.interp(inner, r["s"], r["profile"]) for r in rs]
        if not labels or label in labels.values():
            curves.append((label, inner, np.nanmedian(prof, axis=0)))
    if a.svg and curves:
        svg(curves, a.svg)
        print(f"wrote {a.svg}")


if __name__ == "__main__":
    main()
