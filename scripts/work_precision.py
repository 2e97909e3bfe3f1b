#!/usr/bin/python3
"""Scores one work-precision study (docs/work-precision.md): cost against error for one knob.

Reads a study folder written by `liqcrit study` (its index study.nc and the variants' run files)
whose [vary] keys are `grains.packing` (the shared states: one prepared packing per seed), the
KNOB, and optionally further keys (groups, e.g. fluid.permeability in the lumped/grid study; the
reference is then taken within each group). Against the reference setting (--reference, the
finest) on the same packing it measures, per variant:

  cost      CPU seconds per simulated second (from OUT/cpu_seconds.tsv, which
            scripts/work_precision_run.py writes; else the study's per-run wall time) over the
            shear duration, as a ratio to the shipped default (--default) in the same group on the
            same packing; mean of those ratios over the packings (their range beside it);
  (a) trajectory, over the window [0, --window] before the runs separate:
            e_mu   rms of mu_a - mu_a_ref over the records in the window;
            e_P    rms of (P - P_ref) / sigma_n over the frames in the window (the whole map where
                   the grids agree, else the x-mean profiles on the coarser grid's heights);
            e_peak rms of (surface_best_peak - its reference) / sigma_n over the records
                   before t_div (the whole run when the runs never separate, as for the
                   criterion interval, which does not touch the dynamics);
            t_div  the first record time at which |mu_a - mu_a_ref| exceeds half the rms
                   difference between two different packings at the reference setting (the level
                   of independent runs): the divergence time, mean over the packings;
  (b) statistics of what users read, over the whole shear: mean mu_a, the share of records with
      p_max >= sigma_n, the event rate (intervals of records with mu_a < 0.01, per s), the
      criterion episode rate (intervals of records with surface_best_peak >= sigma_n, per s) and
      the mean of surface_best / sigma_n. For each, the paired difference to the reference over
      the packings, with its 95% t interval; the difference counts as an error only where its
      mean lies outside that interval ("within" otherwise, and the interval's half-width is the
      bound that is plotted).

Writes a markdown table to stdout (or --markdown FILE) and, with --svg FILE, the work-precision
diagram: one panel per error measure, cost ratio against error on log axes, the Pareto front
(the settings no other setting beats in both) drawn as a line. Hand-written SVG, no dependency.

Usage: scripts/work_precision.py STUDY_DIR --knob KEY [--reference V] [--default V]
       [--window S] [--svg FILE] [--markdown FILE] [--title TEXT]
"""
import argparse
import math
import os
import sys

import netCDF4
import numpy as np

# Per knob: (reference = the finest setting, the shipped default), as the study files say.
KNOBS = {
    "contact.steps_per_contact": ("40", "10"),
    "fluid.grid_spacing": ("0.001", "0.002"),
    "criterion.interval": ("1", "10"),
    "contact.skin": ("0.05", "0.1"),
    "fluid.model": ("grid", "grid"),
    "fluid.solver": ("direct", "auto"),
    "fluid.coefficient_tolerance": ("0", "0.001"),
    "output.series_interval": ("1e-05", "0.0001"),
    "output.frame_interval": ("0.0001", "0.005"),
    "fluid.substeps": ("1", "1"),
}
EVENT_MU_A = 0.01  # the study index's and validate's event threshold
# two-sided 95% Student t quantiles by degrees of freedom
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}

STATS = [  # (key, column title, unit)
    ("mean_mu_a", "mean mu_a", ""),
    ("share_pmax", "share p_max >= sigma_n", ""),
    ("event_rate", "event rate", "1/s"),
    ("episode_rate", "criterion episode rate", "1/s"),
    ("mean_surface", "mean surface_best / sigma_n", ""),
]
TRAJ = [("e_mu", "trajectory mu_a (rms)", ""), ("e_P", "trajectory P / sigma_n (rms)", ""),
        ("e_peak", "surface_best_peak / sigma_n (rms)", "")]


def text(v):
    """A study.nc value as the text the study file gave (numbers in shortest form)."""
    if isinstance(v, (bytes, str)):
        return v.decode() if isinstance(v, bytes) else v
    if np.ma.is_masked(v):
        return ""
    x = float(v)
    return repr(int(x)) if x == int(x) and abs(x) < 1e15 else repr(x)


def same(a, b):
    try:
        return math.isclose(float(a), float(b), rel_tol=1e-12)
    except ValueError:
        return a == b


def intervals(mask):
    """Number of maximal runs of True in a boolean series."""
    m = np.asarray(mask, dtype=bool)
    if m.size == 0:
        return 0
    return int(m[0]) + int(np.count_nonzero(m[1:] & ~m[:-1]))


class Run:
    def __init__(self, path):
        with netCDF4.Dataset(path) as d:
            self.sigma = float(d.getncattr("sigma_n"))
            self.time = np.asarray(d["time"][:], dtype=float)
            self.mu = np.asarray(d["mu_a"][:], dtype=float)
            v = d.variables
            self.pmax = np.asarray(v["p_max"][:], float) if "p_max" in v else None
            peak = v.get("surface_best_peak")
            self.speak = np.asarray(peak[:], float) if peak is not None else None
            sb = v.get("surface_best")
            self.surface = np.asarray(sb[:], float) if sb is not None else None
            self.frame_time = np.asarray(v["frame_time"][:], float) if "frame_time" in v else None
            self.pressure = np.asarray(v["pore_pressure"][:], float) if "pore_pressure" in v else None
            self.choice = d.getncattr("fluid_choice") if "fluid_choice" in d.ncattrs() else ""
            self.model = d.getncattr("fluid_model") if "fluid_model" in d.ncattrs() else "none"
        # the shear's length: the last record falls on the step at or after shear.duration, so
        # the nominal length (3 digits) keeps rates of runs with other time steps comparable
        self.duration = float(f"{self.time[-1]:.3g}") if self.time.size else 0.0

    def stats(self):
        D = self.duration
        out = {"mean_mu_a": float(np.mean(self.mu))}
        out["event_rate"] = intervals(self.mu < EVENT_MU_A) / D
        if self.pmax is not None:
            out["share_pmax"] = float(np.mean(self.pmax >= self.sigma))
        if self.speak is not None:
            out["episode_rate"] = intervals(self.speak >= self.sigma) / D
        if self.surface is not None:
            out["mean_surface"] = float(np.nanmean(self.surface)) / self.sigma
        return out


def profile_on(p, nz):
    """x-mean profile of map p (z, x) resampled to nz cells of the same layer (cell centres)."""
    prof = np.nanmean(p, axis=1)
    src = (np.arange(prof.size) + 0.5) / prof.size
    dst = (np.arange(nz) + 0.5) / nz
    return np.interp(dst, src, prof)


def field_error(a, b, window):
    """rms of (P_a - P_b) / sigma_n over the common frames in (0, window]."""
    if a.pressure is None or b.pressure is None:
        return float("nan"), ""
    errs = []
    how = "map"
    quarter = 0.25 * np.min(np.diff(a.frame_time)) if a.frame_time.size > 1 else 0.0
    for k, t in enumerate(a.frame_time):
        if t <= 0.0 or t > window + quarter:  # a frame's time is its step's, at or after
            continue
        # frames fall on the first step at or after each multiple of the frame interval, so
        # two time steps give times a step apart: the nearest frame within a quarter interval
        spacing = np.min(np.diff(b.frame_time)) if b.frame_time.size > 1 else np.inf
        j = int(np.argmin(np.abs(b.frame_time - t)))
        if not abs(b.frame_time[j] - t) <= 0.25 * spacing:
            continue
        pa, pb = a.pressure[k], b.pressure[j]
        if pa.shape == pb.shape:
            d = pa - pb
        else:
            how = "profile"
            nz = min(pa.shape[0], pb.shape[0])
            d = profile_on(pa, nz) - profile_on(pb, nz)
        errs.append(np.sqrt(np.nanmean(d * d)) / a.sigma)
    return (float(np.mean(errs)) if errs else float("nan")), how


def mu_on(run, times):
    return np.interp(times, run.time, run.mu)


def trajectory(a, ref, window, level):
    n = min(a.time.size, ref.time.size)
    t = a.time[:n] if np.allclose(a.time[:n], ref.time[:n]) else None
    if t is None:  # another series interval: the reference at this run's record times
        t = a.time
        d = a.mu - mu_on(ref, t)
    else:
        d = a.mu[:n] - ref.mu[:n]
    w = t <= window * (1 + 1e-9)
    e_mu = float(np.sqrt(np.mean(d[w] ** 2))) if np.any(w) else float("nan")
    over = np.flatnonzero(np.abs(d) > level)
    t_div = float(t[over[0]]) if over.size else float(t[-1])
    e_p, how = field_error(a, ref, window)
    e_peak = float("nan")
    if a.speak is not None and ref.speak is not None:
        n2 = min(a.speak.size, ref.speak.size)
        before = a.time[:n2] < t_div if over.size else np.ones(n2, bool)
        dp = (a.speak[:n2] - ref.speak[:n2])[before] / a.sigma
        e_peak = float(np.sqrt(np.mean(dp ** 2))) if dp.size else float("nan")
        flags = (a.speak[:n2] >= a.sigma) != (ref.speak[:n2] >= ref.sigma)
        flip = float(np.mean(flags[before])) if dp.size else float("nan")
        short = float(-np.mean(dp)) if dp.size else float("nan")
    else:
        flip = short = float("nan")
    return {"e_mu": e_mu, "e_P": e_p, "t_div": t_div, "field": how, "e_peak": e_peak,
            "flip": flip, "short": short}


def read_index(folder):
    with netCDF4.Dataset(os.path.join(folder, "study.nc")) as d:
        d.set_auto_mask(False)
        n = d.dimensions["variant"].size
        fixed = {"variant", "overrides", "run_file", "status", "error", "wall_seconds",
                 "estimated_steps", "mean_mu_a", "event_count", "time_p_max_above_sigma_n",
                 "planar_best_q50", "planar_best_q90", "planar_best_max", "surface_best_q50",
                 "surface_best_q90", "surface_best_max"}
        keys = [k for k, v in d.variables.items()
                if k not in fixed and v.dimensions and v.dimensions[0] == "variant"]
        rows = []
        for i in range(n):
            r = {k: text(d[k][i]) for k in keys}
            r["run_file"] = text(d["run_file"][i])
            r["status"] = int(d["status"][i])
            r["wall"] = float(d["wall_seconds"][i])
            r["steps"] = float(d["estimated_steps"][i])
            r["variant"] = i
            rows.append(r)
    cpu = os.path.join(folder, "cpu_seconds.tsv")  # scripts/work_precision_run.py
    if os.path.exists(cpu):
        with open(cpu) as f:
            got = {int(v): float(c) for v, c, _ in (l.split("\t") for l in f.read().splitlines()[1:])}
        for r in rows:
            r["cpu"] = got.get(r["variant"], float("nan"))
    return keys, rows


def paired(values, refs):
    """Mean paired difference and its 95% t half-width (NaN half-width for one pair)."""
    d = np.array([v - r for v, r in zip(values, refs) if np.isfinite(v) and np.isfinite(r)])
    if d.size == 0:
        return float("nan"), float("nan"), 0
    if d.size == 1:
        return float(d[0]), float("nan"), 1
    h = T95.get(d.size - 1, 1.96) * float(np.std(d, ddof=1)) / math.sqrt(d.size)
    return float(np.mean(d)), h, int(d.size)


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "-"
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def score(folder, knob, reference, default, window):
    keys, rows = read_index(folder)
    if knob not in keys:
        sys.exit(f"{folder}/study.nc: no [vary] key {knob} (has: {', '.join(keys)})")
    groups = [k for k in keys if k not in (knob, "grains.packing", "seed")]
    seedkey = "_seed"  # the shared state: the packing, else the seed, else one state
    for r in rows:
        r["_seed"] = r.get("grains.packing", r.get("seed", ""))
    runs = {}
    for r in rows:
        if r["status"] == 1:
            runs[id(r)] = Run(os.path.join(folder, r["run_file"]))
    failed = [r for r in rows if r["status"] != 1]
    cost_of = "cpu" if all("cpu" in r and np.isfinite(r["cpu"]) for r in rows if r["status"] == 1) else "wall"

    def gkey(r):
        return tuple(r[g] for g in groups)

    out = []
    for g in sorted({gkey(r) for r in rows}):
        grows = [r for r in rows if gkey(r) == g and r["status"] == 1]
        seeds = sorted({r[seedkey] for r in grows})
        ref = {r[seedkey]: r for r in grows if same(r[knob], reference)}
        dflt = {r[seedkey]: r for r in grows if same(r[knob], default)}
        # the level of independent runs: rms mu_a difference between packings at the reference
        refruns = [runs[id(ref[s])] for s in seeds if s in ref]
        pair_rms = []
        for i in range(len(refruns)):
            for j in range(i + 1, len(refruns)):
                n = min(refruns[i].time.size, refruns[j].time.size)
                pair_rms.append(np.sqrt(np.mean((refruns[i].mu[:n] - refruns[j].mu[:n]) ** 2)))
        level = 0.5 * float(np.mean(pair_rms)) if pair_rms else 0.05
        dcost = np.mean([dflt[s][cost_of] / runs[id(dflt[s])].duration for s in dflt]) if dflt else float("nan")
        values = []
        for r in grows:
            if not any(same(r[knob], v) for v in values):
                values.append(r[knob])
        for v in values:
            vrows = {r[seedkey]: r for r in grows if same(r[knob], v)}
            common = [s for s in seeds if s in vrows and s in ref]
            costs = [vrows[s][cost_of] / runs[id(vrows[s])].duration for s in vrows]
            # the cost ratio paired by packing (runs of one packing ran next to each other, so
            # the machine's drift over a study cancels)
            ratios = [vrows[s][cost_of] / dflt[s][cost_of] for s in vrows if s in dflt]
            tr = [trajectory(runs[id(vrows[s])], runs[id(ref[s])], window, level) for s in common]
            st = {s: runs[id(vrows[s])].stats() for s in vrows}
            rst = {s: runs[id(ref[s])].stats() for s in ref}
            res = {"group": dict(zip(groups, g)), "value": v, "n": len(vrows),
                   "is_ref": same(v, reference), "is_default": same(v, default),
                   "cost": float(np.mean(ratios)) if ratios else float("nan"),
                   "cost_lo": min(ratios) if ratios else float("nan"),
                   "cost_hi": max(ratios) if ratios else float("nan"),
                   "wall_per_s": float(np.mean(costs)),
                   "steps": float(np.mean([vrows[s]["steps"] for s in vrows])),
                   "choice": sorted({runs[id(vrows[s])].choice for s in vrows}),
                   "model": sorted({runs[id(vrows[s])].model for s in vrows})}
            res["flip_range"] = [t["flip"] for t in tr]
            res["short_range"] = [t["short"] for t in tr]
            for k in ("e_mu", "e_P", "t_div", "e_peak"):
                xs = [t[k] for t in tr if np.isfinite(t[k])]
                res[k] = float(np.mean(xs)) if xs else float("nan")
            res["field"] = "/".join(sorted({t["field"] for t in tr if t["field"]}))
            for k, _, _ in STATS:
                vals = [st[s].get(k, float("nan")) for s in common]
                refs = [rst[s].get(k, float("nan")) for s in common]
                m, h, npair = paired(vals, refs)
                allv = [st[s].get(k, float("nan")) for s in vrows]
                res[k] = float(np.nanmean(allv)) if np.any(np.isfinite(allv)) else float("nan")
                res[k + "_d"], res[k + "_h"] = m, h
                res[k + "_sig"] = bool(np.isfinite(h) and abs(m) > h)
            out.append(res)
    for r in out:
        r["cost_of"] = cost_of
    return out, failed, level if out else None


def label(r):
    g = ", ".join(f"{k.split('.')[-1]} {v}" for k, v in r["group"].items())
    rs = [float(c.split("tau_1 / dt = ")[1].split(" ")[0]) for c in r["choice"] if "tau_1 / dt = " in c]
    if r["group"] and rs:  # the lumped/grid study: R = tau_1 / dt tells the groups apart
        g += f", R {np.mean(rs):.2g}"
    return (r["value"] + (f" ({g})" if g else ""))


def markdown(results, knob, window, failed):
    lines = []
    lines.append(f"| {knob} | n | cost ratio (range) | t_div (s) | e_mu | e_P/sigma_n | e_peak | "
                 + " | ".join(f"d {t} (+-95%)" for _, t, _ in STATS) + " |")
    lines.append("|" + "---|" * (7 + len(STATS)))
    for r in results:
        tag = " (ref)" if r["is_ref"] else (" (default)" if r["is_default"] else "")
        cells = [label(r) + tag, str(r["n"]),
                 f"{fmt(r['cost'])} ({fmt(r['cost_lo'], 2)}-{fmt(r['cost_hi'], 2)})",
                 "-" if r["is_ref"] else fmt(r["t_div"], 2),
                 "-" if r["is_ref"] else fmt(r["e_mu"], 2),
                 "-" if r["is_ref"] else fmt(r["e_P"], 2) + (" (profile)" if r["field"] == "profile" else ""),
                 "-" if r["is_ref"] else fmt(r["e_peak"], 2)]
        for k, _, _ in STATS:
            if r["is_ref"]:
                cells.append(fmt(r[k]) + " (value)")
                continue
            m, h = r[k + "_d"], r[k + "_h"]
            if not np.isfinite(m):
                cells.append("-")
            elif m == 0 and (h == 0 or not np.isfinite(h)):
                cells.append("0")
            elif not np.isfinite(h):
                cells.append(f"{fmt(m, 2)} (one pair, no interval)")
            else:
                cells.append(f"{fmt(m, 2)} +- {fmt(h, 2)}" + (" **error**" if r[k + "_sig"] else " within"))
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"Cost: {results[0]['cost_of'] if results else 'wall'} seconds per simulated second, as a ratio to the default. "
                 f"Trajectory window: [0, {window:g}] s. Statistics over the whole shear, "
                 "paired by packing; 'within' = the mean difference lies inside its 95% t interval.")
    for r in failed:
        lines.append(f"- failed or pending variant: {r.get(knob)} ({r.get('grains.packing', '')}): status {r['status']}")
    if knob == "criterion.interval":  # what the peaks lose: per packing, before t_div
        for r in results:
            if r["is_ref"]:
                continue
            f = ", ".join(f"{100 * x:.2g}%" for x in r["flip_range"])
            m = ", ".join(fmt(x, 2) for x in r["short_range"])
            lines.append(f"- {label(r)}: mean shortfall of surface_best_peak / sigma_n {m}; "
                         f"records whose surface_best_peak >= sigma_n flag differs {f} (the packings)")
    if knob == "fluid.model":
        for r in results:  # R = tau_1 / dt from each run's fluid_choice attribute
            rs = [c.split("tau_1 / dt = ")[1].split(" ")[0] for c in r["choice"] if "tau_1 / dt = " in c]
            lines.append(f"- {label(r)}: R = tau_1 / dt = {', '.join(rs)} (the packings), model {', '.join(r['model'])}")
    return "\n".join(lines) + "\n"


# ---- SVG ---------------------------------------------------------------------------------------

def esc(s):
    return (str(s).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace('"', "&quot;"))


def log_ticks(lo, hi):
    a, b = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
    return [10.0 ** e for e in range(a, b + 1)]


def pareto(points):
    """Indices of the points no other point beats in both cost and error (lower is better)."""
    front = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for j, (c2, e2) in enumerate(points) if j != i):
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def panel(x0, y0, w, h, title, pts, xr, front_drawn=True):
    """pts: (cost, error, label, significant, is_default). Log-log axes."""
    s = [f'<g><rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="#fff" stroke="#999"/>',
         f'<text x="{x0 + w / 2}" y="{y0 - 6}" text-anchor="middle" font-size="13">{esc(title)}</text>']
    good = [p for p in pts if np.isfinite(p[0]) and np.isfinite(p[1]) and p[0] > 0 and p[1] > 0]
    if not good:
        s.append(f'<text x="{x0 + w / 2}" y="{y0 + h / 2}" text-anchor="middle" font-size="12" '
                 f'fill="#666">no nonzero error in these runs</text></g>')
        return "\n".join(s)
    ys = [p[1] for p in good]
    ylo, yhi = min(ys) / 2, max(ys) * 2
    xlo, xhi = xr
    X = lambda c: x0 + (math.log10(c) - math.log10(xlo)) / (math.log10(xhi) - math.log10(xlo)) * w
    Y = lambda e: y0 + h - (math.log10(e) - math.log10(ylo)) / (math.log10(yhi) - math.log10(ylo)) * h
    ticks = [t for t in log_ticks(ylo, yhi) if ylo <= t <= yhi]
    if len(ticks) < 2:
        ticks = [m * t for t in log_ticks(ylo, yhi) for m in (1, 2, 5) if ylo <= m * t <= yhi]
    for t in ticks:
        if True:
            s.append(f'<line x1="{x0}" x2="{x0 + w}" y1="{Y(t):.1f}" y2="{Y(t):.1f}" stroke="#eee"/>')
            s.append(f'<text x="{x0 - 4}" y="{Y(t) + 4:.1f}" text-anchor="end" font-size="10">{t:g}</text>')
    for t in [0.1, 0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 20]:
        if xlo <= t <= xhi:
            s.append(f'<line x1="{X(t):.1f}" x2="{X(t):.1f}" y1="{y0}" y2="{y0 + h}" stroke="#eee"/>')
            s.append(f'<text x="{X(t):.1f}" y="{y0 + h + 13}" text-anchor="middle" font-size="10">{t:g}</text>')
    # the front over the settings whose error is resolved (filled points)
    resolved = [i for i, p in enumerate(good) if p[3]] if front_drawn else []
    front = [resolved[i] for i in pareto([(good[i][0], good[i][1]) for i in resolved])]
    if not resolved and front_drawn:
        s.append(f'<text x="{x0 + w - 4}" y="{y0 + 12}" text-anchor="end" font-size="10" '
                 f'fill="#666">no difference exceeds its interval</text>')
    if len(front) > 1:
        path = " ".join(f"{X(good[i][0]):.1f},{Y(good[i][1]):.1f}" for i in front)
        s.append(f'<polyline points="{path}" fill="none" stroke="#d62728" stroke-width="1.5" '
                 f'stroke-dasharray="5,3"/>')
    for i, (c, e, lab, sig, dflt) in enumerate(good):
        fill = "#1f77b4" if sig else "#fff"
        stroke = "#000" if dflt else "#1f77b4"
        r = 5 if dflt else 4
        s.append(f'<circle cx="{X(c):.1f}" cy="{Y(e):.1f}" r="{r}" fill="{fill}" stroke="{stroke}" '
                 f'stroke-width="1.5"><title>{esc(lab)}: cost {c:.3g}, error {e:.3g}</title></circle>')
        dy = -5 if i % 2 == 0 else 13  # alternate above and below: close points stay legible
        s.append(f'<text x="{X(c) + 6:.1f}" y="{Y(e) + dy:.1f}" font-size="10">{esc(lab)}</text>')
    s.append("</g>")
    return "\n".join(s)


def svg(results, knob, title, window):
    pts_by = []
    for k, t, u in TRAJ:
        pts_by.append((t + (" before t_div" if k == "e_peak" else f" over [0, {window:g}] s"),
                       [(r["cost"], r[k], label(r), True, r["is_default"]) for r in results if not r["is_ref"]]))
    for k, t, u in STATS:
        pts = []
        for r in results:
            if r["is_ref"]:
                continue
            m, h = r[k + "_d"], r[k + "_h"]
            e = abs(m) if r[k + "_sig"] else (h if np.isfinite(h) else abs(m))
            pts.append((r["cost"], e, label(r), r[k + "_sig"], r["is_default"]))
        pts_by.append(("|d " + t + "|" + (f" ({u})" if u else ""), pts))
    what = "CPU" if results and results[0]["cost_of"] == "cpu" else "wall"
    costs = [r["cost"] for r in results if np.isfinite(r["cost"]) and r["cost"] > 0]
    xr = (min(costs) / 1.4, max(costs) * 1.4) if costs else (0.5, 2)
    cols, pw, ph = 2, 340, 170
    rows = (len(pts_by) + cols - 1) // cols
    W, H = 60 + cols * (pw + 80), 100 + rows * (ph + 60) + 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
           f'font-family="sans-serif">', f'<rect width="{W}" height="{H}" fill="#fff"/>',
           f'<text x="{W / 2}" y="24" text-anchor="middle" font-size="16">{esc(title)}</text>',
           f'<text x="{W / 2}" y="44" text-anchor="middle" font-size="11" fill="#444">x: {what} time per '
           f'simulated second / the shipped default; y: error against the finest setting (log axes)</text>',
           f'<text x="{W / 2}" y="60" text-anchor="middle" font-size="11" fill="#444">filled: the '
           f'error exceeds its 95% interval over the packings; hollow: within it (its half-width '
           f'plotted)</text>', f'<text x="{W / 2}" y="76" text-anchor="middle" font-size="11" fill="#444">'
           f'black ring: shipped default; dashed red: Pareto front (no other setting cheaper and '
           f'closer)</text>']
    for i, (t, pts) in enumerate(pts_by):
        cx, cy = i % cols, i // cols
        # with groups (another [vary] key) the points are different problems: no common front
        out.append(panel(60 + cx * (pw + 80), 110 + cy * (ph + 60), pw, ph, t, pts, xr,
                         front_drawn=not any(r["group"] for r in results)))
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder")
    ap.add_argument("--knob", required=True)
    ap.add_argument("--reference")
    ap.add_argument("--default")
    ap.add_argument("--window", type=float, default=2e-3)
    ap.add_argument("--svg")
    ap.add_argument("--markdown")
    ap.add_argument("--title")
    a = ap.parse_args()
    ref, dflt = KNOBS.get(a.knob, (None, None))
    ref = a.reference or ref
    dflt = a.default or dflt
    if ref is None or dflt is None:
        sys.exit(f"--knob {a.knob}: give --reference and --default")
    results, failed, level = score(a.folder, a.knob, ref, dflt, a.window)
    md = markdown(results, a.knob, a.window, failed)
    md += f"- divergence level: |mu_a - mu_a_ref| > {level:.3g} (half the rms mu_a difference between packings at the reference)\n"
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(md)
    else:
        sys.stdout.write(md)
    if a.svg:
        with open(a.svg, "w") as f:
            f.write(svg(results, a.knob, a.title or f"Work-precision: {a.knob}", a.window))


if __name__ == "__main__":
    main()
