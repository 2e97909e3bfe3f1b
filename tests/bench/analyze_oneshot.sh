#!/usr/bin/env bash
# The one-shot `liqcrit analyze` on an N x N map, old binary against new, interleaved on the same
# machine, beside the library's warm search (Google Benchmark, bench_analyze). Not a test.
#
#   tests/bench/analyze_oneshot.sh [OLD_LIQCRIT] [REPEATS] [N]
#
# OLD_LIQCRIT: a liqcrit binary to compare with; when omitted, the commit in $BASE (default
# d2621ae, issue 25's starting point) is exported with `git archive` to /tmp/liqcrit-oneshot-BASE
# and built there with its release preset (ccache when installed; only the liqcrit target). The new binary and
# bench_analyze come from build/release. Each repeat runs every case once with the old binary
# and once with the new one, alternating which goes first; the table gives the median and the
# spread (min - max) of the wall time and of the CPU time (user + system, which a loaded machine
# disturbs less) per case, and new / old of the medians. CSV rows go to out/bench/analyze_oneshot.csv.
set -euo pipefail
cd "$(dirname "$0")/../.."
new=build/release/apps/liqcrit
bench=build/release/tests/bench/bench_analyze
old=${1:-}
reps=${2:-11}
n=${3:-1024}
base=${BASE:-d2621ae}
out=out/bench
mkdir -p "$out"
[[ -x $new && -x $bench ]] || { echo "build build/release first (liqcrit, bench_analyze)" >&2; exit 2; }

if [[ -z $old ]]; then
  # The old tree laid out as a checkout (its release preset, build/release inside it), so that
  # with CCACHE_BASEDIR at its root ccache finds the objects a checkout of the same commit built.
  root=/tmp/liqcrit-oneshot-$base
  if [[ ! -x $root/build/release/apps/liqcrit ]]; then
    mkdir -p "$root"
    [[ -f $root/CMakeLists.txt ]] || git archive "$base" | tar -x -C "$root"
    launcher=()
    command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    (cd "$root" && export CCACHE_BASEDIR=$root &&
      cmake --preset release "${launcher[@]}" > "$root/configure.log" &&
      nice cmake --build --preset release --target liqcrit -j2 > "$root/build.log")
  fi
  old=$root/build/release/apps/liqcrit
fi

map=/tmp/liqcrit-oneshot-map-$n.nc
[[ -f $map ]] || "$bench" map "$map" "$n"
machine="$(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"
echo "# $machine; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# old: $old ($base)   new: $new   map: $map ($n x $n)   repeats: $reps"

# The outputs first: the same JSON from both (the timings below write none).
for c in planar surface ""; do
  "$old" analyze "$map" ${c:+--criteria $c} --json - > /tmp/liqcrit-oneshot-old.json
  "$new" analyze "$map" ${c:+--criteria $c} --json - > /tmp/liqcrit-oneshot-new.json
  cmp -s /tmp/liqcrit-oneshot-old.json /tmp/liqcrit-oneshot-new.json ||
    echo "# JSON differs for --criteria '${c:-default}'"
done

csv=$out/analyze_oneshot.csv
# Wall time from a monotonic clock, CPU time (user + system) from wait4's rusage (microseconds).
/usr/bin/python3 - "$old" "$new" "$map" "$reps" "$csv" << 'EOF'
import os, subprocess, sys, time
old, new, path, reps, out = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
cases = {"planar": ["--criteria", "planar"], "surface": ["--criteria", "surface"],
         "default": [], "decide": ["--criteria", "surface", "--decide"]}
with open(out, "w") as f:
    f.write("binary,case,repeat,wall_s,cpu_s\n")
    for r in range(reps):
        for case, extra in cases.items():
            order = [("old", old), ("new", new)]
            for label, exe in (order if r % 2 == 0 else order[::-1]):
                t0 = time.perf_counter()
                p = subprocess.Popen([exe, "analyze", path, "-q", *extra], stdout=subprocess.DEVNULL)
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
library = []  # (name, real ms, CPU ms) of the Google Benchmark medians
for f in csv.reader(open(sys.argv[2])):
    if len(f) > 4 and f[0].endswith("_median"):
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[f[4]]
        library.append((f[0][: -len("_median")], float(f[2]) * scale, float(f[3]) * scale))
print("| case | old wall (median, min-max) | new wall | new/old wall | old CPU | new CPU | new/old CPU |")
print("|---|---|---|---|---|---|---|")
for case in ("planar", "surface", "default", "decide"):
    def pick(b, key):
        return [float(r[key]) for r in rows if r["binary"] == b and r["case"] == case]
    cells = []
    med = {}
    for key in ("wall_s", "cpu_s"):
        for b in ("old", "new"):
            v = pick(b, key)
            med[(b, key)] = statistics.median(v)
            cells.append(f"{1e3 * statistics.median(v):.0f} ms ({1e3 * min(v):.0f}-{1e3 * max(v):.0f})")
        cells.append(f"{med[('new', key)] / med[('old', key)]:.2f}")
    print(f"| {case} | " + " | ".join(cells) + " |")
for name, wall, cpu in library:
    print(f"library {name}: wall {wall:.1f} ms, CPU {cpu:.1f} ms (medians of 5 repetitions)")
new_cpu = statistics.median(float(r["cpu_s"]) for r in rows
                            if r["binary"] == "new" and r["case"] == "surface")
for name, wall, cpu in library:
    if name.startswith("BM_SurfaceWarm"):
        print(f"process (--criteria surface, CPU) / library warm search (CPU): "
              f"{1e3 * new_cpu / cpu:.1f}")
EOF
