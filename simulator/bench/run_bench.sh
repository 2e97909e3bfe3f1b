#!/usr/bin/env bash
# Side-by-side throughput of liqcrit and LAMMPS on the paper's dry layer in steady shear
# (datasets/scenes/dry.ini): the same packing, contact parameters, time step, skin and walls.
# Usage (from the repository root, after building the release preset):
#   flock /tmp/liqcrit-build.lock simulator/bench/run_bench.sh [OUTDIR] [STEPS]
# Writes OUTDIR/results.csv and prints a markdown table. Needs the Debian package `lammps`.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$root/build/bench-shear}
steps=${2:-20000}
bench=$root/build/release/simulator/bench/liqcrit_bench_shear
mkdir -p "$out"
"$root/scripts/install_packages.sh" lammps
export LIQCRIT_SOURCE_DIR=$root OMP_PROC_BIND=${OMP_PROC_BIND:-true} OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active}
packing=()
[[ -f $out/prepared.packing ]] && packing=(--packing "$out/prepared.packing")
"$bench" "${packing[@]}" --steps "$steps" --threads 1,2 --csv "$out/liqcrit.csv" \
  --lammps-data "$out/dry_shear.data" --lammps-params "$out/params.lmp"
run_lammps() {  # ranks
  local log=$out/lammps_np$1.log
  if [[ $1 == 1 ]]; then
    (cd "$out" && lmp -in "$root/simulator/bench/lammps/in.dry_shear" -var dir "$out" \
      -var steps "$steps" -log "$log" -screen none)
  else
    (cd "$out" && mpirun --allow-run-as-root --oversubscribe -np "$1" lmp \
      -in "$root/simulator/bench/lammps/in.dry_shear" -var dir "$out" -var steps "$steps" \
      -log "$log" -screen none)
  fi
  # The second "Loop time" line is the timed run.
  local t atoms
  t=$(grep "^Loop time" "$log" | tail -1 | awk '{print $4}')
  atoms=$(grep "^Loop time" "$log" | tail -1 | awk '{print $(NF-1)}')
  echo "lammps,$1,$atoms,$steps,$t,$(awk -v a="$atoms" -v s="$steps" -v t="$t" 'BEGIN{printf "%.6g", a*s/t}')"
}
{
  cat "$out/liqcrit.csv"
  run_lammps 1
  run_lammps 2
} > "$out/results.csv"
awk -F, 'NR==1{next} {rate[$1","$2]=$6; print}
  END {
    print "";
    print "| code | threads / ranks | particle-steps/s | vs LAMMPS 1 rank |";
    print "|---|---|---|---|";
    base=rate["lammps,1"];
    n=split("liqcrit,1 liqcrit,2 lammps,1 lammps,2", keys, " ");
    for (k=1;k<=n;k++) { split(keys[k], p, ",");
      printf "| %s | %s | %.3g | %.2fx |\n", p[1], p[2], rate[keys[k]], rate[keys[k]]/base }
  }' "$out/results.csv"
