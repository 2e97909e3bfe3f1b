#!/usr/bin/env bash
# The main job: set up, build, and analyse the embedded reference map series
# (datasets/maps/band_series.nc) with every criterion; writes out/demo.json, out/demo.nc and
# the figure out/demo.svg.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
mkdir -p out
build/release/apps/liqcrit analyze datasets/maps/band_series.nc \
  --json out/demo.json --out out/demo.nc --figure out/demo.svg "$@"
echo "demo: wrote out/demo.json, out/demo.nc and out/demo.svg"
