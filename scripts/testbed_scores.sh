#!/usr/bin/env bash
# Scores a test-bed study (datasets/studies/testbed_walls_tight.ini and the other testbed_*.ini)
# with the validation of docs/validation.md: one `liqcrit validate` per value of the walls'
# grain diameter, with the time-shift and phase nulls, the equal-alarm-rate comparison, events
# declustered at 5 ms, lead times, run-bootstrap intervals and the sensitivity table; then the
# contact network's weakest surface at the events (its lowest value within one window of each
# onset, and how far from a wall it lies) against every record.
# Usage: scripts/testbed_scores.sh STUDY_DIR [STUDY_DIR ...] [KEY]   (one validate per value of
# the study key KEY, default walls.grain_diameter, over the runs of all the studies given, which
# are pooled; writes FIRST_DIR/score_walls_VALUE.{txt,json}, or for another key
# FIRST_DIR/score_<KEY's last part>_VALUE.{txt,json}, e.g. score_permeability_1e-14.txt)
# LIQCRIT_EXE names the liqcrit to run (default: build/release/apps/liqcrit).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[[ $# -ge 1 ]] || { echo "usage: scripts/testbed_scores.sh STUDY_DIR [STUDY_DIR ...] [KEY]" >&2; exit 2; }
dirs=() key=walls.grain_diameter
for a in "$@"; do  # a folder with a study index is a study; the last other argument is the key
  if [[ -f $a/study.nc ]]; then dirs+=("$a"); elif [[ -d $a ]]; then
    echo "testbed_scores.sh: $a/study.nc: no study index" >&2; exit 2
  else key=$a; fi
done
[[ ${#dirs[@]} -ge 1 ]] || { echo "testbed_scores.sh: no study folder given" >&2; exit 2; }
exe=${LIQCRIT_EXE:-$root/build/release/apps/liqcrit}
/usr/bin/python3 - "$exe" "$key" "${dirs[@]}" <<'PY'
import os, subprocess, sys
import netCDF4
import numpy as np
exe, key, studies = sys.argv[1], sys.argv[2], sys.argv[3:]
out = studies[0]
short = "walls" if key == "walls.grain_diameter" else key.split(".")[-1]
groups = {}
for study in studies:
    d = netCDF4.Dataset(os.path.join(study, "study.nc"))
    for i in range(len(d["status"])):
        if d["status"][i] != 1:
            continue
        value = f"{float(d[key][i]):g}" if key in d.variables else "all"
        groups.setdefault(value, []).append(os.path.join(study, str(d["run_file"][i])))
for value, runs in sorted(groups.items()):
    tag = os.path.join(out, f"score_{short}_{value}")
    args = [exe, "validate", *runs, "--null", "time-shift,phase", "--roc", "--decluster", "5 ms",
            "--leads", "--run-bootstrap", "--sensitivity", "--json", tag + ".json"]
    with open(tag + ".txt", "w") as f:
        subprocess.run(args, stdout=f, stderr=subprocess.STDOUT, check=True)
    # The contact truth around the events: the onsets validate counted (its JSON: mu_a < 0.01
    # once the layer is loaded, declustered at 5 ms), the lowest contact_weakest_normal_low
    # within 1 ms of each, and where that weakest surface lies at the onset: its mean row (over
    # x), as a distance in pressure rows to the nearer wall row.
    import json
    scored = json.load(open(tag + ".json"))
    onsets_of = {}
    for e in scored["events"]:
        onsets_of.setdefault(scored["runs"][e["run"]], []).append(e["onset"])
    at, every, wall_rows = [], [], []
    for path in runs:
        r = netCDF4.Dataset(path)
        if "contact_weakest_normal_low" not in r.variables:
            continue
        cw = np.asarray(r["contact_weakest_normal_low"][:], float)
        t = np.asarray(r["time"][:], float)
        w = max(1, int(round(1e-3 / ((t[-1] - t[0]) / (len(t) - 1)))))
        onsets = [int(np.argmin(np.abs(t - o))) for o in onsets_of.get(path, [])]
        at += [np.nanmin(cw[max(0, k - w):k + w + 1]) for k in onsets]
        every += list(cw[np.isfinite(cw)])
        if "contact_weakest_rows" in r.variables:
            rows = np.asarray(r["contact_weakest_rows"][:], float)
            nz = len(r.dimensions["z"])
            for k in onsets:
                m = np.nanmean(rows[k])
                wall_rows.append(min(m, nz - 1 - m))
    with open(tag + ".txt", "a") as f:
        if at:
            q = np.percentile(at, [0, 25, 50, 75, 100])
            f.write(f"contact truth at {len(at)} events (lowest within 1 ms of the onset, "
                    f"/ sigma_n): min {q[0]:.3f}, quartiles {q[1]:.3f} {q[2]:.3f} {q[3]:.3f}, "
                    f"max {q[4]:.3f}\n")
        if wall_rows:
            q = np.percentile(wall_rows, [0, 50, 100])
            f.write(f"contact-weakest surface at {len(wall_rows)} onsets: mean row's distance to "
                    f"the nearer wall row, min {q[0]:.1f}, median {q[1]:.1f}, max {q[2]:.1f}; "
                    f"within 3 rows: {np.mean(np.asarray(wall_rows) <= 3):.2f} (a uniform "
                    f"place: {min(1, 8 / nz):.2f})\n")
        if every:
            e = np.asarray(every)
            f.write(f"contact truth over {len(e)} records: median {np.median(e):.3f}, 1% "
                    f"{np.percentile(e, 1):.3f}, share <= 0.04: {np.mean(e <= 0.04):.4f}\n")
    print(f"{key} = {value}: {len(runs)} runs -> {tag}.txt")
PY
