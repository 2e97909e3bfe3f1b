#!/usr/bin/env bash
# Runs the validation study (docs/validation.md) through `liqcrit study`, block by block, with
# --resume: an interrupted run of this script continues where it stopped. Then scores every
# block with `liqcrit validate`.
# Usage: scripts/validation_study.sh [OUTDIR] [JOBS]     (default build/validation-study, 2)
# LIQCRIT_VALIDATION_BLOCKS="k dry" runs only those blocks (default: k dry walls grid storage);
# LIQCRIT_EXE names the liqcrit to run (default: build/release/apps/liqcrit).
# Outputs in OUTDIR: the study folders, undrained.nc, undrained.txt, figure1.svg, figure2.svg,
# score_BLOCK_VALUE.{txt,json}, tractions_BLOCK_VALUE.txt (scripts/traction_balance.py on the
# runs that record tractions); scripts/validation_tables.py OUTDIR prints the tables of
# docs/validation.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/validation-study}
jobs=${2:-2}
exe=${LIQCRIT_EXE:-$root/build/release/apps/liqcrit}
[[ -x $exe ]] || { echo "validation_study.sh: build first (scripts/setup.sh release)" >&2; exit 2; }
mkdir -p "$out"
for block in ${LIQCRIT_VALIDATION_BLOCKS:-k dry walls grid storage}; do
  "$exe" study "$root/datasets/studies/validation_$block.ini" --jobs "$jobs" --out "$out/$block" \
    --resume -q
done

# The undrained run (the paper's Figure 1) with its in-run criteria.
[[ -f $out/undrained.nc ]] || "$exe" simulate "$root/datasets/scenes/undrained.ini" \
  --out "$out/undrained.nc" -q
/usr/bin/python3 "$root/scripts/undrained_check.py" "$out/undrained.nc" > "$out/undrained.txt"
"$exe" validate "$out/undrained.nc" --figure "$out/figure1.svg" -q

# Scores: one validate per block and value of its varied key (the finished runs only); a value
# whose runs have not changed since its scores were written is not scored again.
/usr/bin/python3 - "$out" "$exe" "$root" <<'PY'
import glob, json, os, subprocess, sys
import netCDF4
out, exe, root = sys.argv[1], sys.argv[2], sys.argv[3]
for block in ["k", "dry", "walls", "grid", "storage"]:
    index = os.path.join(out, block, "study.nc")
    if not os.path.exists(index):
        continue
    d = netCDF4.Dataset(index)
    keys = [v for v in d.variables if v not in ("variant", "seed", "overrides", "run_file", "status",
            "error", "wall_seconds", "estimated_steps") and not v.startswith(("mean_", "event_",
            "time_", "planar_", "surface_"))]
    key = keys[0] if keys else None
    groups = {}
    for i in range(len(d["status"])):
        if d["status"][i] != 1:
            continue
        value = str(d[key][i]) if key else "all"
        groups.setdefault(value, []).append(os.path.join(out, block, str(d["run_file"][i])))
    # The grid's 2 mm cells are the k block's runs at k = 1e-14 for the grid block's seeds.
    if block == "grid" and os.path.exists(os.path.join(out, "k", "study.nc")):
        seeds = {int(d["seed"][i]) for i in range(len(d["status"]))}
        k = netCDF4.Dataset(os.path.join(out, "k", "study.nc"))
        groups["0.002"] = [os.path.join(out, "k", str(k["run_file"][i]))
                           for i in range(len(k["status"])) if k["status"][i] == 1 and
                           int(k["seed"][i]) in seeds and float(k["fluid.permeability"][i]) == 1e-14]
    # The variant order of the index, so that the figure's run is the first seed.
    for value, runs in sorted(groups.items()):
        tag = f"{block}_{value}".replace("/", "_")
        # Scores already made from exactly these runs, after their last change, are kept.
        done = os.path.join(out, f"score_{tag}.json")
        if os.path.exists(done) and os.path.exists(os.path.join(out, f"score_{tag}.txt")):
            with open(done) as f:
                same = json.load(f).get("runs") == runs
            if same and all(os.path.getmtime(r) < os.path.getmtime(done) for r in runs):
                print(f"score_{tag}: {len(runs)} runs (unchanged)")
                continue
        cmd = [exe, "validate", *runs, "--null", "time-shift,shuffle-rows",
               "--json", os.path.join(out, f"score_{tag}.json")]
        if block == "k" and value == "1e-14":
            cmd += ["--figure", os.path.join(out, "figure2.svg")]
            with open(os.path.join(out, f"score_{tag}_strict.txt"), "w") as f:
                subprocess.run([exe, "validate", *runs, "--tolerance", "0", "--null",
                                "time-shift,shuffle-rows", "--json",
                                os.path.join(out, f"score_{tag}_strict.json")], stdout=f,
                               check=True)
        with open(os.path.join(out, f"score_{tag}.txt"), "w") as f:
            f.write(f"{key} = {value}: {len(runs)} runs\n")
            f.flush()
            subprocess.run(cmd, stdout=f, check=True)
        print(f"score_{tag}: {len(runs)} runs")
        # What the grains carry across the best plane and surface (runs that record it).
        traced = []
        for run in runs:
            with netCDF4.Dataset(run) as r:
                if "middle_contact_normal" in r.variables:
                    traced.append(run)
        if traced:
            with open(os.path.join(out, f"tractions_{tag}.txt"), "w") as f:
                subprocess.run(["/usr/bin/python3", os.path.join(root, "scripts",
                                "traction_balance.py"), *traced], stdout=f, check=True)
            print(f"tractions_{tag}: {len(traced)} runs")
PY
