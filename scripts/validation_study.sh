#!/usr/bin/env bash
# Runs the validation study (docs/validation.md) through `liqcrit study`, block by block, with
# --resume: an interrupted run of this script continues where it stopped. Then scores every
# block with `liqcrit validate`.
# Usage: scripts/validation_study.sh [OUTDIR] [JOBS]     (default build/validation-study, 2)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/validation-study}
jobs=${2:-2}
exe=${LIQCRIT_EXE:-$root/build/release/apps/liqcrit}
[[ -x $exe ]] || { echo "validation_study.sh: build first (scripts/setup.sh release)" >&2; exit 2; }
mkdir -p "$out"
for block in k dry walls grid storage; do
  "$exe" study "$root/datasets/studies/validation_$block.ini" --jobs "$jobs" --out "$out/$block" \
    --resume -q
done
