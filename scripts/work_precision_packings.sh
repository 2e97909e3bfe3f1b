#!/bin/sh
# Prepares the three packings the work-precision studies shear (docs/work-precision.md): the
# drained layer (datasets/scenes/drained.ini) compacted from seeds 1, 2 and 3, saved into
# datasets/studies/work_precision_packings/seedN.pack (exact text form). About 50 s of one core
# per seed; an existing packing is kept. Usage: scripts/work_precision_packings.sh [LIQCRIT]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
exe=${1:-$here/build/release/apps/liqcrit}
dir=$here/datasets/studies/work_precision_packings
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$dir"
for seed in 1 2 3; do
  [ -s "$dir/seed$seed.pack" ] && continue
  nice "$exe" simulate "$here/datasets/scenes/drained.ini" -q --set seed=$seed \
    --set shear.duration=1e-4 --save-packing "$dir/seed$seed.pack" --out "$scratch/seed$seed.nc"
done
ls -l "$dir"
