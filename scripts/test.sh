#!/usr/bin/env bash
# README command 2: install, build, and run the whole test suite with OMP_NUM_THREADS=2:
#   1. release build, every test (fast and slow labels, CLI scripts, benchmark smoke tests);
#   2. with CORTEXFOLD_SANITIZERS=1: the AddressSanitizer + UndefinedBehaviorSanitizer build
#      and every fast test under it (not yet on by default: see issue "Hardening").
# CI (.ci/run) runs exactly this. Each stage prints its wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
export OMP_NUM_THREADS=2
stage() { echo "=== $1 ($(date -u +%H:%M:%S))"; }
t0=$(date +%s)
stage "dependencies and release build"
bash scripts/setup.sh
stage "release tests"
ctest --preset release
t1=$(date +%s)
echo "release build + tests: $((t1 - t0)) s"
if [ -n "${CORTEXFOLD_SANITIZERS:-}" ]; then
  stage "ASan + UBSan build"
  cmake --preset asan
  cmake --build --preset asan
  stage "ASan + UBSan tests"
  ctest --preset asan
  echo "sanitizer build + tests: $(($(date +%s) - t1)) s"
fi
echo "all test stages passed in $(($(date +%s) - t0)) s"
