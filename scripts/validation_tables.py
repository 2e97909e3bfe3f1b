#!/usr/bin/env python3
"""The tables of docs/validation.md from the outputs of scripts/validation_study.sh.

Reads OUTDIR/score_*.json (liqcrit validate --json) and prints, per block and value:
the layer's statements (events per second, share of time with max P >= sigma_n, the largest
<P> / sigma_n), the criteria's scores with intervals and nulls, the row-shuffle null, and the
tractions across the best plane and surface at the events.

Usage: scripts/validation_tables.py OUTDIR
"""
import glob
import json
import os
import sys


def band(b, digits=3):
    v, lo, hi = b["value"], b["lo"], b["hi"]
    if v is None:
        return "-"
    f = lambda x: "-" if x is None else f"{x:.{digits}g}"
    return f"{f(v)} [{f(lo)}, {f(hi)}]"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "build/validation-study"
    files = sorted(glob.glob(os.path.join(out, "score_*.json")))
    if not files:
        sys.exit(f"no score_*.json in {out}")
    print("| block | runs | events | inertial | events / s | share max P >= sigma_n | "
          "largest <P> / sigma_n |")
    print("|---|---|---|---|---|---|---|")
    data = []
    for f in files:
        d = json.load(open(f))
        tag = os.path.basename(f)[6:-5]
        data.append((tag, d))
        print(f"| {tag} | {len(d['runs'])} | {len(d['events'])} | {d['inertial_events']} | "
              f"{band(d['events_per_second'])} | {band(d['share_max_p_above_sigma_n'])} | "
              f"{d['largest_mean_p_over_sigma_n']:.3g} |" if d['largest_mean_p_over_sigma_n'] is not None
              else f"| {tag} | {len(d['runs'])} | {len(d['events'])} | {d['inertial_events']} | "
              f"{band(d['events_per_second'])} | - | - |")
    print()
    print("| block | criterion | episodes | recall | precision | false alarms / s | base rate | "
          "lift | null recall (time-shift) | skill |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for tag, d in data:
        for c in d["criteria"]:
            if c["name"] not in ("planar", "surface"):
                continue
            br = c["base_rate"]
            print(f"| {tag} | {c['name']} | {c['episodes']:.0f} | {band(c['recall'])} | "
                  f"{band(c['precision'])} | {band(c['false_alarms_per_second'])} | "
                  f"{br:.3g} | {band(c['lift'])} | {band(c['null_recall'])} | "
                  f"{c['skill']:.3g} |" if br is not None and c['skill'] is not None else
                  f"| {tag} | {c['name']} | {c['episodes']:.0f} | {band(c['recall'])} | - | - | - | - | - | - |")
    print()
    print("| block | frames | surface - plane, real | surface - plane, row-shuffled | "
          "frames with a liquefied plane | surface | shuffled surface |")
    print("|---|---|---|---|---|---|---|")
    for tag, d in data:
        s = d.get("shuffle_rows")
        if not s:
            continue
        print(f"| {tag} | {s['frames']:.0f} | {s['surface_excess_real']:.3f} | "
              f"{s['surface_excess_shuffled']:.3f} | {s['plane_liquefied_share']:.4f} | "
              f"{s['surface_liquefied_share']:.4f} | {s['shuffled_surface_liquefied_share']:.4f} |")
    # Events explained only by a surface, and their inertial share.
    print()
    print("| block | events | by a plane | by a surface | only by a surface | inertial among "
          "them | inertial among the rest |")
    print("|---|---|---|---|---|---|---|")
    for tag, d in data:
        ev = d["events"]
        plane = [e for e in ev if "planar" in e["explained_by"]]
        surf = [e for e in ev if "surface" in e["explained_by"]]
        only = [e for e in surf if "planar" not in e["explained_by"]]
        rest = [e for e in ev if e not in only]
        frac = lambda es: f"{sum(e['inertial'] for e in es)}/{len(es)}"
        print(f"| {tag} | {len(ev)} | {len(plane)} | {len(surf)} | {len(only)} | {frac(only)} | "
              f"{frac(rest)} |")
    # Tractions across the frame's best plane and surface (runs that record them).
    rows = [(tag, d) for tag, d in data if d.get("tractions")]
    if rows:
        print()
        print("| block | traction / sigma_n | at the last frame before events: n, median "
              "[25%, 75%] | every frame |")
        print("|---|---|---|---|")
        q = lambda x: "-" if x["median"] is None else (
            f"{x['n']:.0f}: {x['median']:.3g} [{x['q25']:.3g}, {x['q75']:.3g}]")
        for tag, d in rows:
            for name, t in d["tractions"].items():
                print(f"| {tag} | {name} | {q(t['at_events'])} | {q(t['all_frames'])} |")


if __name__ == "__main__":
    main()
