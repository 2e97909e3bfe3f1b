#!/usr/bin/env bash
# The main job: set up and build the `liqcrit` command and the Python module (the README's
# Python block imports it from build/release/python), then
#   1. analyse the shipped reference map series (datasets/maps/band_series.nc) with every default
#      criterion: out/demo.json, out/demo.nc, out/demo.svg;
#   2. run a short drained simulation of the paper's layer (datasets/scenes/drained.ini, 0.02 s
#      of shear after compaction, about half a minute) and analyse its pressure maps:
#      out/drained.nc, out/drained.json, out/drained.svg;
#   3. the same reference series from Python (import liqcrit), checked against step 1;
# and print a summary of what it found and which files to open.
# Extra arguments go to both `liqcrit analyze` calls.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release liqcrit _liqcrit
exe=build/release/apps/liqcrit
mkdir -p out
echo "== liqcrit analyze datasets/maps/band_series.nc"
"$exe" analyze datasets/maps/band_series.nc --json out/demo.json --out out/demo.nc \
  --figure out/demo.svg "$@" | tee out/demo.txt
echo "== liqcrit simulate datasets/scenes/drained.ini (0.02 s of shear)"
"$exe" simulate datasets/scenes/drained.ini --set shear.duration=0.02 --out out/drained.nc --overwrite
echo "== liqcrit analyze out/drained.nc"
"$exe" analyze out/drained.nc --json out/drained.json --figure out/drained.svg "$@" |
  tee out/drained.txt
echo "== python3: import liqcrit (PYTHONPATH=build/release/python)"
PYTHONPATH=$PWD/build/release/python /usr/bin/python3 - <<'PY'
import liqcrit
import xarray as xr
ds = liqcrit.analyze("datasets/maps/band_series.nc")
cli = xr.open_dataset("out/demo.nc")
same = bool((ds.surface_best_average.values == cli.surface_best_average.values).all())
print(f"liqcrit.analyze: {ds.sizes['frame']} frames, surface liquefied in "
      f"{int(ds.surface_liquefied.sum())}; the same records as analyze --out: {same}")
PY
cat <<SUMMARY

== summary
Reference maps (datasets/maps/band_series.nc, a high-pressure band that rises through the layer):
$(grep '^# [a-z_]* *liquefied' out/demo.txt | sed 's/^# /  /')
Drained layer (0.02 s of shear, out/drained.nc):
$(grep '^# [a-z_]* *liquefied' out/drained.txt | sed 's/^# /  /')
Open:
  out/demo.svg, out/drained.svg   a frame's map, sigma_n contour, best plane and surface (browser)
  out/demo.json, out/drained.json every criterion's record per frame (python: json.load)
  out/demo.nc                      the same as CF netCDF (xarray.open_dataset, ncdump, ParaView)
  out/drained.nc                   the simulated run: time series and pressure maps
SUMMARY
