#!/usr/bin/env bash
# Set up, then build and run the whole test suite twice: the Release build and the
# AddressSanitizer + UndefinedBehaviorSanitizer build; then a short, reproducible run of each
# libFuzzer target (clang; scripts/fuzz.sh). Long physics validations are opt-in:
#   ctest --preset release -L validation
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
scripts/setup.sh release
ctest --preset release -LE validation -j "$jobs"
scripts/fuzz.sh "${LIQCRIT_FUZZ_RUNS:-20000}"
scripts/setup.sh asan
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --preset asan -LE 'validation|slow' -j "$jobs"
