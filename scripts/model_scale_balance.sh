#!/usr/bin/env bash
# Runs for the balance at the model scale (issue 21 item 3(a), docs/validation.md "The balance on
# surfaces searched at the model scale"): for each seed a packing of datasets/scenes/drained.ini
# (compaction, then 1 ms of shear), then DURATION s of shear from it at each permeability with the
# in-run criteria at the model scale (criterion.coarse_grain = model) and a frame every
# FRAME s; one simulation at a time under nice. Existing runs are kept (delete them to rerun).
# Then scripts/model_scale_balance.py on all of them.
#
# Usage: scripts/model_scale_balance.sh [OUTDIR] [SEEDS] [DURATION] [FRAME]
#   defaults: build/model-scale-balance, "1 2 3 4", 0.2, 2.5e-3 (docs/validation.md: seeds 1-8);
#   LIQCRIT_EXE names the liqcrit (default build/release/apps/liqcrit), LIQCRIT_BALANCE_SKIP
#   the seconds of shear left out of the analysis (default 0.05).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/model-scale-balance}
seeds=${2:-1 2 3 4}
duration=${3:-0.2}
frame=${4:-2.5e-3}
exe=${LIQCRIT_EXE:-$root/build/release/apps/liqcrit}
scene=$root/datasets/scenes/drained.ini
# The step the documented balance was measured at (drained.ini's default was 10 until
# docs/work-precision.md "Steps per contact" moved it to 7).
step=(--set contact.steps_per_contact=10)
mkdir -p "$out"
for s in $seeds; do
  [[ -f $out/packed_$s.nc ]] || nice "$exe" simulate "$scene" "${step[@]}" --set seed="$s" \
    --set shear.duration=0.001 --set output.packing="$out/packed_$s.nc" \
    --out "$out/prepare_$s.nc" --overwrite -q
  for k in 1e-14 1.2e-15; do
    run=$out/balance_k${k}_s$s.nc
    [[ -f $run ]] && continue
    nice "$exe" simulate "$scene" "${step[@]}" --set seed="$s" --set grains.packing="$out/packed_$s.nc" \
      --set shear.duration="$duration" --set fluid.permeability="$k" \
      --set criterion.coarse_grain=model --set output.frame_interval="$frame" \
      --set output.grain_snapshots=false --out "$out/part.nc" --overwrite -q
    mv "$out/part.nc" "$run"
  done
done
/usr/bin/python3 "$root/scripts/model_scale_balance.py" --skip "${LIQCRIT_BALANCE_SKIP:-0.05}" \
  "$out"/balance_k*_s*.nc
