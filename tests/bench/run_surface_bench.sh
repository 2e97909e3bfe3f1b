#!/usr/bin/env bash
# Runs every surface benchmark of docs/surfaces.md; CSV files land in out/bench/.
# Usage (from the repository root, after building bench_surfaces in build/release):
#   flock /tmp/liqcrit-build.lock tests/bench/run_surface_bench.sh [2d|frames|3d|skimage|refine|all]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/release/tests/bench/bench_surfaces
out=out/bench
mkdir -p "$out"
what=${1:-all}
[[ $what == skimage || $what == all ]] && scripts/install_packages.sh python3-skimage
machine="$(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"

run_2d() { "$bin" 2d 4096 | tee "$out/surface_2d.csv"; }
run_frames() { "$bin" frames 10000 | tee "$out/surface_frames.csv"; }
run_refine() { "$bin" refine | tee "$out/surface_refine.csv"; }
run_3d() {
  local f="$out/surface_3d.csv"
  echo "# $machine" > "$f"
  echo "suite,nz,ny,nx,backend,graph,time_s,cells_per_s,nodes,arcs,peak_rss_MiB,average" >> "$f"
  for n in 32 48 64; do
    "$bin" 3d "$n" "$n" native | grep '^3d' | tee -a "$f"
    "$bin" 3d "$n" "$n" lemon plain | grep '^3d' | tee -a "$f"
    "$bin" 3d "$n" "$n" lemon | grep '^3d' | tee -a "$f"
  done
  "$bin" 3d 32 32 bk plain | grep '^3d' | tee -a "$f"
  "$bin" 3d 32 32 pr plain | grep '^3d' | tee -a "$f"
  "$bin" 3d 128 64 native | grep '^3d' | tee -a "$f"
}
run_skimage() {
  local f="$out/surface_skimage.csv"
  echo "# $machine" > "$f"
  echo "suite,N,K,liqcrit_s,skimage_s,skimage_starts_run,skimage_over_liqcrit,liqcrit_sum,skimage_sum" >> "$f"
  for n in 128 256 512 1024; do
    for k in 1 4; do
      read -r ours tours < <("$bin" dump "$n" "$k" "$out/map.f64" | tail -1)
      local starts=$n
      [[ $n -ge 1024 ]] && starts=64  # the full per-start sweep would take minutes: extrapolated
      read -r theirs ttheirs runs < <(/usr/bin/python3 tests/bench/skimage_csp.py "$out/map.f64" "$n" "$k" "$starts")
      ratio=$(/usr/bin/python3 -c "print(f'{$ttheirs/$tours:.4g}')")
      echo "skimage,$n,$k,$tours,$ttheirs,$runs,$ratio,$ours,$theirs" | tee -a "$f"
    done
  done
  rm -f "$out/map.f64"
}

case $what in
  2d) run_2d ;; frames) run_frames ;; 3d) run_3d ;; skimage) run_skimage ;; refine) run_refine ;;
  all) run_2d; run_frames; run_refine; run_skimage; run_3d ;;
  *) echo "usage: $0 [2d|frames|3d|skimage|refine|all]" >&2; exit 2 ;;
esac
