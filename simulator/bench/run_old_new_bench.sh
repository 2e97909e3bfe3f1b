#!/usr/bin/env bash
# Old binary against new, interleaved on the same machine, on the drained scene
# (datasets/scenes/drained.ini, from a prepared packing: no compaction) and on the dry scene
# (datasets/scenes/dry.ini), and the drained scene's grains without their fluid (the row
# "nofluid": drained.ini with fluid.model = none, the same packing), whose ratio to the
# drained row is the coupled step's speed over the dry one's (coupled / dry). CPU time (user + sys of the process, /usr/bin/time), so that a
# loaded machine slows both alike; the runs alternate old, new, old, new...
# Usage (from the repository root, after building the release preset and an old one):
#   simulator/bench/run_old_new_bench.sh OLD_LIQCRIT [REPEATS] [DURATION] [OUTDIR]
#   OLD_LIQCRIT  the old build's apps/liqcrit (e.g. from `git archive 4de405b`, built with the
#                release preset)
#   REPEATS      runs of each binary per scene (default 5)
#   DURATION     seconds of shear per run (default 0.01: 22,000 steps of the drained scene)
# Prints each run's CPU seconds, then per scene the median of each binary and their ratio.
# OLD_DRAINED_SET="KEY=VALUE ..." gives the old binary's drained runs (drained and nofluid) these
# --set overrides, to time the drained scene as it was shipped at the old commit against the
# scene now (e.g. OLD_DRAINED_SET=contact.steps_per_contact=10, the step drained.ini had until
# docs/work-precision.md "Steps per contact" moved it to 7).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
old=${1:?usage: run_old_new_bench.sh OLD_LIQCRIT [REPEATS] [DURATION] [OUTDIR]}
repeats=${2:-5}
duration=${3:-0.01}
out=${4:-$root/build/bench-old-new}
new=$root/build/release/apps/liqcrit
mkdir -p "$out"
export OMP_NUM_THREADS=1
for scene in drained dry; do
  packing=$out/$scene.packing
  if [[ ! -f $packing ]]; then  # compaction once, with the new binary
    "$new" simulate "$root/datasets/scenes/$scene.ini" --set shear.duration=0.0001 \
      --set "output.packing=$packing" --overwrite --out "$out/prepare.nc" > /dev/null
  fi
done
cpu() {  # binary case -> CPU seconds of one run (time's line is the last of stderr)
  local scene=$2 extra=()
  [[ $2 == nofluid ]] && scene=drained extra=(--set fluid.model=none)
  if [[ $1 == "$old" && $scene == drained ]]; then
    for kv in ${OLD_DRAINED_SET:-}; do extra+=(--set "$kv"); done
  fi
  /usr/bin/time -f "%U %S" "$1" simulate "$root/datasets/scenes/$scene.ini" "${extra[@]}" \
    --set "grains.packing=$out/$scene.packing" --set "shear.duration=$duration" --overwrite \
    --out "$out/run.nc" > /dev/null 2> "$out/run.err"
  tail -1 "$out/run.err" | awk '{printf "%.3f", $1 + $2}'
}
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
echo "scene,binary,run,cpu_s" > "$out/results.csv"
for scene in drained nofluid dry; do
  for ((r = 1; r <= repeats; r++)); do
    for b in old new; do
      bin=$old
      [[ $b == new ]] && bin=$new
      echo "$scene,$b,$r,$(cpu "$bin" "$scene")" | tee -a "$out/results.csv"
    done
  done
done
echo
echo "| scene | old CPU s (median of $repeats) | new CPU s | old / new |"
echo "|---|---|---|---|"
for scene in drained nofluid dry; do
  o=$(awk -F, -v s=$scene '$1==s && $2=="old" {print $4}' "$out/results.csv" | median)
  n=$(awk -F, -v s=$scene '$1==s && $2=="new" {print $4}' "$out/results.csv" | median)
  awk -v s=$scene -v o="$o" -v n="$n" 'BEGIN {printf "| %s | %.3f | %.3f | %.2fx |\n", s, o, n, o/n}'
done
echo
echo "coupled / dry (CPU of the drained scene's grains without fluid over with it):"
for b in old new; do
  c=$(awk -F, -v b=$b '$1=="drained" && $2==b {print $4}' "$out/results.csv" | median)
  d=$(awk -F, -v b=$b '$1=="nofluid" && $2==b {print $4}' "$out/results.csv" | median)
  awk -v b=$b -v c="$c" -v d="$d" 'BEGIN {printf "  %s: %.2fx\n", b, d/c}'
done
