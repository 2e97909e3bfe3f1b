#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan; the `fuzz` preset) and runs each on its seed
# corpus (tests/fuzz/corpus/TARGET) for RUNS inputs with a fixed seed, so that a run is
# repeatable. New inputs go to a scratch corpus under build/fuzz/corpus, never into the tree; a
# finding is written to build/fuzz/findings/ and fails the script, unless it lies inside the
# HDF5 library (see below). libFuzzer runs with one seed are close to, not
# exactly, repeatable: the libraries' own state changes which paths an input takes.
#   scripts/fuzz.sh [RUNS] [TARGET...]      (default: 20000 runs each of csv netcdf hdf5 scene checkpoint study run)
#   scripts/fuzz.sh 0 netcdf                 (replay the seed corpus only)
#   scripts/fuzz.sh study run                (20000 runs each of those targets)
# Longer campaigns: LIQCRIT_FUZZ_SECONDS=3600 scripts/fuzz.sh (time-limited, random seed).
set -euo pipefail
cd "$(dirname "$0")/.."
# RUNS is optional: a first argument that is not a number is a target
# (LIQCRIT_FUZZ_SECONDS=240 scripts/fuzz.sh study run ran only `run`, for RUNS = "study").
runs=20000
if [[ $# -gt 0 && $1 =~ ^[0-9]+$ ]]; then
  runs=$1
  shift
fi
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(csv netcdf hdf5 scene checkpoint study run)
scripts/install_packages.sh clang libclang-rt-dev  # libFuzzer and the sanitizer runtimes
cmake --preset fuzz >/dev/null
jobs=$(nproc 2>/dev/null || echo 2)
build_targets=()
for t in "${targets[@]}"; do build_targets+=(--target "fuzz_$t"); done
cmake --build --preset fuzz -j "$jobs" "${build_targets[@]}"
mkdir -p build/fuzz/findings/upstream
status=0
# A finding inside libhdf5 (or a compression library it calls) on a corrupt file is that
# library's defect, not one liqcrit can guard against: it is kept under findings/upstream/ and
# named in the log, and the campaign goes on with the next seed for the inputs still to run
# (at most 4 restarts; a time-limited campaign restarts for the time still left, at most 49
# times, since a corrupt-HDF5 crash can come every few hundred inputs). A finding in liqcrit's
# own code, or one the classifier cannot place, fails the script. scripts/fuzz_classify.py
# says which.
for t in "${targets[@]}"; do
  work=build/fuzz/corpus/$t
  log=build/fuzz/fuzz_"$t".log
  rm -rf "$work"
  mkdir -p "$work"
  cp tests/fuzz/corpus/"$t"/* "$work"/
  echo "== fuzz_$t (${LIQCRIT_FUZZ_SECONDS:-$runs runs}${LIQCRIT_FUZZ_SECONDS:+ s})"
  left=$runs
  seed=1
  rm -f build/fuzz/fuzz_"$t".attempt*.log
  attempts=5
  [[ -z "${LIQCRIT_FUZZ_SECONDS:-}" ]] || attempts=50
  started=$SECONDS
  for ((attempt = 0; attempt < attempts; attempt++)); do
    args=(-timeout=20 -rss_limit_mb=2048 -artifact_prefix=build/fuzz/findings/"$t"- -print_final_stats=1)
    if [[ -n "${LIQCRIT_FUZZ_SECONDS:-}" ]]; then
      seconds_left=$((LIQCRIT_FUZZ_SECONDS - (SECONDS - started)))
      [[ $seconds_left -gt 0 ]] || break
      args+=(-max_total_time="$seconds_left")
    else
      args+=(-seed="$seed" -runs="$left")
    fi
    if ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 \
       LIQCRIT_FUZZ_SCRATCH="$PWD/build/fuzz/scratch-$t" \
       build/fuzz/tests/fuzz/fuzz_"$t" "${args[@]}" "$work" > "$log" 2>&1; then
      cp "$log" build/fuzz/fuzz_"$t".attempt"$attempt".log
      grep -E "^liqcrit fuzz:|^stat::peak_rss_mb" "$log" || true
      break
    fi
    cp "$log" build/fuzz/fuzz_"$t".attempt"$attempt".log
    read -r kind where < <(python3 scripts/fuzz_classify.py "$log")
    unit=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
    if [[ $kind == upstream && $attempt -lt $((attempts - 1)) ]]; then
      [[ -n $unit && -f $unit ]] && mv "$unit" build/fuzz/findings/upstream/
      done_units=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
      echo "fuzz_$t: upstream finding in $where (seed $seed; input kept in build/fuzz/findings/upstream/)"
      grep -E "ERROR:|SUMMARY" "$log" | head -2
      left=$((left - ${done_units:-0}))
      seed=$((seed + 1))
      [[ $left -gt 0 || -n "${LIQCRIT_FUZZ_SECONDS:-}" ]] || break
      continue
    fi
    echo "fuzz_$t: FINDING in $where (log: $log)"
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$log" | head -5
    grep -E "^ +#[0-9]+ " "$log" | head -16
    status=1
    break
  done
  # Over every attempt: the inputs run (libFuzzer's count), and the clean errors and accepted
  # inputs counted (an attempt that a finding ends prints no exit line: its last "so far"
  # line, every 100 inputs, stands for it).
  python3 - "$t" build/fuzz/fuzz_"$t".attempt*.log <<'PY'
import re, sys
inputs = clean = executed = 0
for path in sys.argv[2:]:
    text = open(path, errors="replace").read()
    units = re.findall(r"^stat::number_of_executed_units: *(\d+)", text, re.M)
    executed += int(units[-1]) if units else 0
    done = re.findall(r"^liqcrit fuzz: (\d+) inputs, (\d+) clean", text, re.M)
    part = done or re.findall(r"^liqcrit fuzz so far: (\d+) inputs, (\d+) clean", text, re.M)
    if part:
        inputs += int(part[-1][0]); clean += int(part[-1][1])
ends = len(sys.argv) - 2
print(f"fuzz_{sys.argv[1]} total: {ends} attempt(s), {executed} inputs run; of {inputs} "
      f"counted, {clean} clean errors, {inputs - clean} accepted")
PY
done
exit $status
