#!/usr/bin/env bash
# The in-run criterion's cost (docs/fluid.md "Run-file outputs", issue 21 item 5): CPU seconds
# (user + system, /usr/bin/time) of the shear of datasets/scenes/drained.ini from one prepared
# packing, for the four combinations of criterion.coarse_grain (none, model) and
# criterion.contact_surface (false, true), interleaved (one repeat of each in turn, REPEATS
# times), one simulation at a time under nice. Prints each run, then per combination the median,
# the range and the median's ratio to none/false, and the ratio to none/false within each repeat
# (paired: the runs of a repeat follow each other; median and range over the repeats).
#
# Usage: scripts/criterion_cost.sh [LIQCRIT] [REPEATS] [DURATION] [WORKDIR]
#   defaults: build/release/apps/liqcrit, 5, 0.05 (s of shear), a fresh mktemp -d
# The packing is made once in WORKDIR (seed 1) unless WORKDIR/packed.nc exists.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/release/apps/liqcrit}
repeats=${2:-5}
duration=${3:-0.05}
work=${4:-$(mktemp -d)}
scene=$here/datasets/scenes/drained.ini
mkdir -p "$work"
if [[ ! -f $work/packed.nc ]]; then
  nice "$bin" simulate "$scene" --set shear.duration=0.001 --set output.packing="$work/packed.nc" \
    --out "$work/prepare.nc" --overwrite >/dev/null
fi
combos=("none false" "model false" "none true" "model true")
: >"$work/times.txt"
for ((r = 1; r <= repeats; ++r)); do
  for combo in "${combos[@]}"; do
    read -r cg cs <<<"$combo"
    /usr/bin/time -f "%U %S" -o "$work/time.txt" nice "$bin" simulate "$scene" \
      --set grains.packing="$work/packed.nc" --set shear.duration="$duration" \
      --set criterion.coarse_grain="$cg" --set criterion.contact_surface="$cs" \
      --out "$work/run.nc" --overwrite >/dev/null 2>"$work/run.err"
    cpu=$(awk 'END {print $1 + $2}' "$work/time.txt")
    echo "$r $cg $cs $cpu" | tee -a "$work/times.txt"
  done
done
/usr/bin/python3 - "$work/times.txt" <<'EOF'
import statistics, sys
runs, by_repeat = {}, {}
for line in open(sys.argv[1]):
    r, cg, cs, cpu = line.split()
    runs.setdefault((cg, cs), []).append(float(cpu))
    by_repeat.setdefault(r, {})[(cg, cs)] = float(cpu)
base = statistics.median(runs[("none", "false")])
print("coarse_grain contact_surface n median_cpu_s min max ratio_of_medians paired_ratio_median "
      "paired_min paired_max")
for (cg, cs), v in runs.items():
    m = statistics.median(v)
    paired = [t[(cg, cs)] / t[("none", "false")] for t in by_repeat.values()]
    print(f"{cg} {cs} {len(v)} {m:.3f} {min(v):.3f} {max(v):.3f} {m / base:.4f} "
          f"{statistics.median(paired):.4f} {min(paired):.4f} {max(paired):.4f}")
EOF
