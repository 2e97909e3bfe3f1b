#!/usr/bin/env bash
# One thread against two on a large layer: 13,440 free grains (dry.ini's 70 x 24 layer eight
# times along x), in compaction (from the loose packing of 560 x 24 grains) and in shear (from
# dry.ini's compacted packing tiled eight times along x, which is dense and periodic). Wall time
# of each run, so run it on an otherwise idle machine with two free cores; the runs alternate
# 1, 2, 1, 2 threads. About 2 minutes on a quiet 2-core machine (the compaction of dry.ini for
# the tile, once, included; it is kept in OUTDIR).
# Usage (from the repository root, after building the release preset):
#   simulator/bench/run_threads_bench.sh [REPEATS] [OUTDIR]
# (LIQCRIT_BIN=PATH times another build, e.g. the old one, on the same layers.)
# Prints each run's wall and CPU seconds and, per phase, the speed-up (median wall time at 1
# thread / median at 2).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
repeats=${1:-3}
out=${2:-$root/build/bench-threads}
bin=${LIQCRIT_BIN:-$root/build/release/apps/liqcrit}  # LIQCRIT_BIN=old/apps/liqcrit: the old build
scene=$root/datasets/scenes/dry.ini
mkdir -p "$out"
export OMP_PROC_BIND=${OMP_PROC_BIND:-true} OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active}
if [[ ! -f $out/dry.packing ]]; then
  "$bin" simulate "$scene" -q --set shear.duration=1e-6 --set "output.packing=$out/dry.packing" \
    --overwrite > /dev/null
fi
if [[ ! -f $out/large.packing ]]; then  # the compacted layer, 8 copies side by side
  /usr/bin/python3 - "$out/dry.packing" "$out/large.packing" 8 << 'EOF'
import sys
src, dst, m = sys.argv[1], sys.argv[2], int(sys.argv[3])
lines = open(src).read().split("\n")
head = lines[1].split()
lx = float.fromhex(head[1])
head[1] = (m * lx).hex()
n = int(lines[2].split()[1])
rows = [l.split() for l in lines[3:3 + n]]
with open(dst, "w") as f:
    f.write(lines[0] + "\n" + " ".join(head) + "\n" + "grains %d\n" % (m * n))
    for c in range(m):
        for r in rows:
            x = float.fromhex(r[1]) + c * lx
            f.write(" ".join([r[0], x.hex()] + r[2:]) + "\n")
EOF
fi
# One run: phase (compaction|shear), threads -> "wall cpu" seconds.
run() {
  local args=()
  if [[ $1 == compaction ]]; then  # 3 ms of compaction (about 13,000 steps), one step of shear
    args=(--set grains.columns=560 --set shear.compaction_max_time=3e-3
      --set shear.compaction_window=5e-4 --set shear.duration=1e-9)
  else  # 3 ms of shear (about 13,000 steps) from the tiled compacted layer
    args=(--set grains.columns=560 --set "grains.packing=$out/large.packing"
      --set shear.duration=3e-3)
  fi
  /usr/bin/time -f "%e %U %S" "$bin" simulate "$scene" -q --threads "$2" "${args[@]}" \
    > /dev/null 2> "$out/run.err"
  tail -1 "$out/run.err" | awk '{printf "%.2f %.2f", $1, $2 + $3}'
}
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
echo "phase,threads,run,wall_s,cpu_s" > "$out/results.csv"
for phase in compaction shear; do
  for ((r = 1; r <= repeats; r++)); do
    for t in 1 2; do
      read -r wall cpu <<< "$(run $phase $t)"
      echo "$phase,$t,$r,$wall,$cpu" | tee -a "$out/results.csv"
    done
  done
done
echo
echo "| phase (13,440 free grains) | 1 thread, s (median of $repeats) | 2 threads, s | speed-up |"
echo "|---|---|---|---|"
for phase in compaction shear; do
  one=$(awk -F, -v p=$phase '$1==p && $2==1 {print $4}' "$out/results.csv" | median)
  two=$(awk -F, -v p=$phase '$1==p && $2==2 {print $4}' "$out/results.csv" | median)
  awk -v p=$phase -v a="$one" -v b="$two" 'BEGIN {printf "| %s | %.2f | %.2f | %.2fx |\n", p, a, b, a/b}'
done
