#!/usr/bin/env bash
# The main job: set up and build, then
#   1. analyse the shipped reference map series (datasets/maps/band_series.nc) with every default
#      criterion: out/demo.json, out/demo.nc, out/demo.svg;
#   2. run a short drained simulation of the paper's layer (datasets/scenes/drained.ini, 0.02 s
#      of shear after compaction, about half a minute) and analyse its pressure maps:
#      out/drained.nc, out/drained.json, out/drained.svg.
# Extra arguments go to both `liqcrit analyze` calls.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
exe=build/release/apps/liqcrit
mkdir -p out
echo "== liqcrit analyze datasets/maps/band_series.nc"
"$exe" analyze datasets/maps/band_series.nc --json out/demo.json --out out/demo.nc \
  --figure out/demo.svg "$@"
echo "== liqcrit simulate datasets/scenes/drained.ini (0.02 s of shear)"
"$exe" simulate datasets/scenes/drained.ini --set shear.duration=0.02 --out out/drained.nc
echo "== liqcrit analyze out/drained.nc"
"$exe" analyze out/drained.nc --json out/drained.json --figure out/drained.svg "$@"
echo "demo: wrote out/demo.{json,nc,svg} and out/drained.{nc,json,svg}"
