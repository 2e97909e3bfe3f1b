#!/usr/bin/env bash
# Cost of the pore fluid against the dry layer, in one run: the paper's layer from one prepared
# packing, the same time step, 0.005 s of shear each, runs interleaved (dry, drained, dry,
# undrained-lumped, ...) and the best of REPS kept per case. Prints the stage seconds, the fluid
# stage per step and the throughput relative to the dry layer of the same packing and dt.
# Usage (from the repository root, after building the release preset):
#   simulator/bench/run_fluid_bench.sh [OUTDIR] [REPS] [THREADS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$root/build/bench-fluid}
reps=${2:-3}
threads=${3:-1}
exe=$root/build/release/apps/liqcrit
scenes=$root/datasets/scenes
mkdir -p "$out"
[[ -x $exe ]] || { echo "run_fluid_bench.sh: $exe not built (cmake --build --preset release)" >&2; exit 2; }
# Packings: the drained scene's layer (kappa = 100) and the undrained scene's (kappa = 1000).
[[ -f $out/drained.pack ]] || "$exe" simulate "$scenes/drained.ini" --set shear.duration=0 \
  --save-packing "$out/drained.pack" --out "$out/prep.nc" -q
[[ -f $out/undrained.pack ]] || "$exe" simulate "$scenes/undrained.ini" --set shear.duration=0 \
  --save-packing "$out/undrained.pack" --out "$out/prep.nc" -q
run() {  # label scene packing extra-sets... -> "label stages_s fluid_us_per_step"
  local label=$1 scene=$2 pack=$3
  shift 3
  "$exe" simulate "$scenes/$scene.ini" --packing "$out/$pack.pack" --set shear.duration=0.005 \
    --threads "$threads" "$@" --profile -q --out "$out/run.nc" 2>&1 |
    awk -v l="$label" '/in stages/{for(i=1;i<=NF;i++) if($(i+1)=="s" && $(i+2)=="in") t=$i}
                       /fluidForces/{f=$3} END{print l, t, f}'
}
for ((r = 0; r < reps; r++)); do
  run dry-k100 drained drained --set fluid.model=none
  run drained-grid drained drained
  run dry-k1000 undrained undrained --set fluid.model=none
  run undrained-lumped undrained undrained
done > "$out/runs.txt"
awk '{if(!($1 in best) || $2 < best[$1]) {best[$1]=$2; fluid[$1]=$3}}
     END {
       print "| case | stages (s), best of runs | fluid (us/step) | throughput vs dry |"
       print "|---|---|---|---|"
       n = split("dry-k100 drained-grid dry-k1000 undrained-lumped", order, " ")
       for (i = 1; i <= n; i++) {
         c = order[i]; dry = (i <= 2) ? best["dry-k100"] : best["dry-k1000"]
         printf "| %s | %.3f | %.1f | %.2f |\n", c, best[c], fluid[c], dry / best[c]
       }
     }' "$out/runs.txt"
