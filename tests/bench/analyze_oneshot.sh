#!/usr/bin/env bash
# The one-shot `liqcrit analyze` on an N x N map, old binaries against the new one, interleaved on
# the same machine, beside the library's warm search (Google Benchmark, bench_analyze). Not a test.
#
#   tests/bench/analyze_oneshot.sh [OLD_LIQCRIT] [REPEATS] [N]
#
# OLD_LIQCRIT: liqcrit binaries to compare with, separated by commas; when omitted, each commit in
# $BASE (default d2621ae, issue 25's starting point; several separated by spaces) is exported
# with `git archive` to /tmp/liqcrit-oneshot-COMMIT and built there with its release preset
# (ccache when installed; only the liqcrit target). The new binary and bench_analyze come from
# build/release. Each repeat runs every case once with every binary, rotating which goes first;
# the table gives the median and the spread (min - max) of the CPU time (user + system, which a
# loaded machine disturbs less) and of the wall time per case and binary, and each binary's CPU
# median over the first one's. The `start` case is `liqcrit --version`: the process start alone
# (the executable and its shared libraries loaded). CSV rows go to out/bench/analyze_oneshot.csv.
set -euo pipefail
cd "$(dirname "$0")/../.."
new=build/release/apps/liqcrit
bench=build/release/tests/bench/bench_analyze
olds=${1:-}
reps=${2:-11}
n=${3:-1024}
bases=${BASE:-d2621ae}
out=out/bench
mkdir -p "$out"
[[ -x $new && -x $bench ]] || { echo "build build/release first (liqcrit, bench_analyze)" >&2; exit 2; }

build_old() {  # COMMIT: prints the path of its liqcrit, built once under /tmp
  # The old tree laid out as a checkout (its release preset, build/release inside it), so that
  # with CCACHE_BASEDIR at its root ccache finds the objects a checkout of the same commit built.
  local base=$1 root=/tmp/liqcrit-oneshot-$1
  if [[ ! -x $root/build/release/apps/liqcrit ]]; then
    mkdir -p "$root"
    [[ -f $root/CMakeLists.txt ]] || git archive "$base" | tar -x -C "$root"
    local launcher=()
    command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    (cd "$root" && export CCACHE_BASEDIR=$root &&
      cmake --preset release "${launcher[@]}" > "$root/configure.log" &&
      nice cmake --build --preset release --target liqcrit -j2 > "$root/build.log")
  fi
  echo "$root/build/release/apps/liqcrit"
}
labels=()
binaries=()
if [[ -z $olds ]]; then
  for b in $bases; do
    labels+=("$b")
    binaries+=("$(build_old "$b")")
  done
else
  IFS=, read -r -a binaries <<< "$olds"
  for i in "${!binaries[@]}"; do labels+=("old$((i + 1))"); done
fi
labels+=(new)
binaries+=("$new")

map=/tmp/liqcrit-oneshot-map-$n.nc
[[ -f $map ]] || "$bench" map "$map" "$n"
machine="$(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"
echo "# $machine; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
for i in "${!binaries[@]}"; do echo "# ${labels[$i]}: ${binaries[$i]}"; done
echo "# map: $map ($n x $n)   repeats: $reps"

# The outputs first: the same JSON from every binary (the timings below write none).
for c in planar surface ""; do
  "$new" analyze "$map" ${c:+--criteria $c} --json - > /tmp/liqcrit-oneshot-new.json
  for i in "${!binaries[@]}"; do
    "${binaries[$i]}" analyze "$map" ${c:+--criteria $c} --json - > /tmp/liqcrit-oneshot-old.json
    cmp -s /tmp/liqcrit-oneshot-old.json /tmp/liqcrit-oneshot-new.json ||
      echo "# JSON differs for --criteria '${c:-default}' (${labels[$i]})"
  done
done

csv=$out/analyze_oneshot.csv
# Wall time from a monotonic clock, CPU time (user + system) from wait4's rusage (microseconds).
pairs=()
for i in "${!binaries[@]}"; do pairs+=("${labels[$i]}=${binaries[$i]}"); done
/usr/bin/python3 - "$map" "$reps" "$csv" "${pairs[@]}" << 'EOF'
import os, subprocess, sys, time
path, reps, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
binaries = [a.split("=", 1) for a in sys.argv[4:]]
cases = {"start": None, "planar": ["--criteria", "planar"], "surface": ["--criteria", "surface"],
         "default": [], "decide": ["--criteria", "surface", "--decide"]}
with open(out, "w") as f:
    f.write("binary,case,repeat,wall_s,cpu_s\n")
    for r in range(reps):
        for case, extra in cases.items():
            k = r % len(binaries)
            for label, exe in binaries[k:] + binaries[:k]:
                argv = [exe, "--version"] if extra is None else [exe, "analyze", path, "-q", *extra]
                t0 = time.perf_counter()
                p = subprocess.Popen(argv, stdout=subprocess.DEVNULL)
                _, status, ru = os.wait4(p.pid, 0)
                wall = time.perf_counter() - t0
                if status != 0:
                    sys.exit(f"{exe} failed on {case}")
                f.write(f"{label},{case},{r},{wall:.6f},{ru.ru_utime + ru.ru_stime:.6f}\n")
EOF

# The library's warm search on the same map (the same generator and seed as `bench_analyze map`).
"$bench" --benchmark_filter="BM_Surface(Warm|Cold)/$n/1\$|BM_SurfaceCriterionWarm/$n\$" \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=csv 2> /dev/null | grep -E 'median|stddev' | tee "$out/analyze_library.csv"

/usr/bin/python3 - "$csv" "$out/analyze_library.csv" << 'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
labels = list(dict.fromkeys(r["binary"] for r in rows))
library = []  # (name, real ms, CPU ms) of the Google Benchmark medians
for f in csv.reader(open(sys.argv[2])):
    if len(f) > 4 and f[0].endswith("_median"):
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[f[4]]
        library.append((f[0][: -len("_median")], float(f[2]) * scale, float(f[3]) * scale))
def pick(b, case, key):
    return [float(r[key]) for r in rows if r["binary"] == b and r["case"] == case]
def cell(v):
    return f"{1e3 * statistics.median(v):.0f} ms ({1e3 * min(v):.0f}-{1e3 * max(v):.0f})"
print("| case | binary | CPU, median (min-max) | CPU / " + labels[0] + " | wall, median (min-max) |")
print("|---|---|---|---|---|")
for case in ("start", "planar", "surface", "default", "decide"):
    first = statistics.median(pick(labels[0], case, "cpu_s"))
    for b in labels:
        cpu, wall = pick(b, case, "cpu_s"), pick(b, case, "wall_s")
        print(f"| {case} | {b} | {cell(cpu)} | {statistics.median(cpu) / first:.2f} | {cell(wall)} |")
for name, wall, cpu in library:
    print(f"library {name}: wall {wall:.1f} ms, CPU {cpu:.1f} ms (medians of 5 repetitions)")
for b in labels:
    c = statistics.median(pick(b, "surface", "cpu_s"))
    for name, wall, cpu in library:
        if name.startswith("BM_SurfaceWarm"):
            print(f"{b}: process (--criteria surface, CPU) / library warm search (CPU): "
                  f"{1e3 * c / cpu:.1f}")
EOF
