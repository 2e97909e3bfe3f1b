#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan; the `fuzz` preset) and runs each on its seed
# corpus (tests/fuzz/corpus/TARGET) for RUNS inputs with a fixed seed, so that a run is
# reproducible. New inputs go to a scratch corpus under build/fuzz/corpus, never into the
# tree; a finding is written to build/fuzz/findings/ and fails the script.
#   scripts/fuzz.sh [RUNS] [TARGET...]      (default: 20000 runs each of csv netcdf hdf5 scene checkpoint)
#   scripts/fuzz.sh 0 netcdf                 (replay the seed corpus only)
# Longer campaigns: LIQCRIT_FUZZ_SECONDS=3600 scripts/fuzz.sh (time-limited, random seed).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-20000}
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(csv netcdf hdf5 scene checkpoint)
scripts/install_packages.sh clang libclang-rt-dev  # libFuzzer and the sanitizer runtimes
cmake --preset fuzz >/dev/null
jobs=$(nproc 2>/dev/null || echo 2)
build_targets=()
for t in "${targets[@]}"; do build_targets+=(--target "fuzz_$t"); done
cmake --build --preset fuzz -j "$jobs" "${build_targets[@]}"
mkdir -p build/fuzz/findings
status=0
for t in "${targets[@]}"; do
  work=build/fuzz/corpus/$t
  rm -rf "$work"
  mkdir -p "$work"
  cp tests/fuzz/corpus/"$t"/* "$work"/
  args=(-timeout=20 -rss_limit_mb=2048 -artifact_prefix=build/fuzz/findings/"$t"- -print_final_stats=1)
  if [[ -n "${LIQCRIT_FUZZ_SECONDS:-}" ]]; then
    args+=(-max_total_time="$LIQCRIT_FUZZ_SECONDS")
  else
    args+=(-seed=1 -runs="$runs")
  fi
  echo "== fuzz_$t (${LIQCRIT_FUZZ_SECONDS:-$runs runs}${LIQCRIT_FUZZ_SECONDS:+ s})"
  if ! ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 \
       build/fuzz/tests/fuzz/fuzz_"$t" "${args[@]}" "$work" > build/fuzz/fuzz_"$t".log 2>&1; then
    echo "fuzz_$t: FINDING (log: build/fuzz/fuzz_$t.log)"
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" build/fuzz/fuzz_"$t".log | head -5
    status=1
  fi
  grep -E "^liqcrit fuzz:|^stat::peak_rss_mb" build/fuzz/fuzz_"$t".log || true
done
exit $status
