#!/bin/sh
# Prepares the packings the work-precision studies shear (docs/work-precision.md): the drained
# layer (datasets/scenes/drained.ini) compacted from seeds 1, 2 and 3 (or the seeds given),
# saved into datasets/studies/work_precision_packings/seedN.pack (exact text form). About 30-50 s
# of one core per seed; an existing packing is kept.
# Usage: scripts/work_precision_packings.sh [LIQCRIT] [SEEDS]   (SEEDS e.g. "1 2 3 4 5 6 7 8")
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
exe=${1:-$here/build/release/apps/liqcrit}
dir=$here/datasets/studies/work_precision_packings
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$dir"
for seed in ${2:-1 2 3}; do
  [ -s "$dir/seed$seed.pack" ] && continue
  # compacted at 10 steps per contact, the step of the atlas's studies (drained.ini's default
  # until docs/work-precision.md "Steps per contact" moved it to 7)
  nice "$exe" simulate "$here/datasets/scenes/drained.ini" -q --set seed=$seed \
    --set contact.steps_per_contact=10 \
    --set shear.duration=1e-4 --save-packing "$dir/seed$seed.pack" --out "$scratch/seed$seed.nc"
done
ls -l "$dir"
