#!/usr/bin/env bash
# README command 2: install, build, and run the whole test suite with OMP_NUM_THREADS=2.
# CI (.ci/run) runs exactly this. Stages, in order (each prints its wall time):
#   format   every C++ source is clang-formatted (scripts/check-format.sh; seconds);
#   release  release build (scripts/setup.sh), every test: fast and slow labels, CLI scripts,
#            benchmark smoke tests;
#   tidy     clang-tidy's naming rules (.clang-tidy) on the sources the submission changed
#            (scripts/check-tidy.sh; needs the release build's compile_commands.json);
#   asan     AddressSanitizer + UndefinedBehaviorSanitizer build (preset asan: GCC, -O1, no
#            benchmarks) and every fast-label test under it except cli.study_mpi (Open MPI's
#            dlclose'd components defeat LeakSanitizer: the asan test preset's description in
#            CMakePresets.json; cli.asan_scope fails if the preset drops any other test). The slow label (long
#            simulations, real-brain meshes, the Slurm cluster test) is left to the release
#            stage: at the sanitizers' 2-4x slowdown it alone would exceed the CI budget, and
#            it runs the same code paths as the fast tests, only on larger inputs;
#   tsan     ThreadSanitizer build of the kernel tests (preset tsan: clang + LLVM libomp +
#            the Archer OMPT tool) and those tests: bitwise determinism at 1/2/4 threads of
#            the solver and of contact, every scatter variant against the serial assembly;
#   aarch64  the kernels and their tests cross-built for aarch64 (Debian's g++-aarch64-linux-gnu)
#            and run under qemu-aarch64-static (scripts/test-aarch64.sh): every test passes and
#            the cross-ISA fixtures' bits equal the x86-64 ones; no fused multiply-add in the
#            kernel objects;
#   fuzz     libFuzzer: every reader's target (scripts/run-fuzz.sh) for
#            CORTEXFOLD_FUZZ_SECONDS (default 20) s, two at a time; any crash fails.
# Environment:
#   CORTEXFOLD_SANITIZERS=0        only the format, release and tidy stages (quick local runs);
#   CORTEXFOLD_STAGES="asan fuzz"  exactly these stages (dependencies are always installed).
set -euo pipefail
cd "$(dirname "$0")/.."
export OMP_NUM_THREADS=2
stages="${CORTEXFOLD_STAGES:-format release tidy asan tsan aarch64 fuzz}"
if [ "${CORTEXFOLD_SANITIZERS:-1}" = 0 ]; then stages="format release tidy"; fi
stage() { echo "=== $1 ($(date -u +%H:%M:%S))"; }
has() { [[ " $stages " == *" $1 "* ]]; }
t0=$(date +%s)
summary=""
lap() {  # name, start time
  local s=$(($(date +%s) - $2))
  echo "=== $1: $s s"
  summary+="$(printf '  %-34s %5d s' "$1" "$s")"$'\n'
}

# Seeds ctest's scheduling costs of a fresh build folder $1 so that `ctest -j` starts the long
# tests first instead of last (tests/ctest-costs.txt says more).
seed_test_costs() {
  local costs="$1/Testing/Temporary/CTestCostData.txt"
  [ -s "$costs" ] && return 0
  mkdir -p "$(dirname "$costs")"
  { grep -v '^#' tests/ctest-costs.txt; echo ---; } >"$costs"
}

if has format; then
  t=$(date +%s)
  stage "format"
  bash scripts/install-deps.sh --tier test
  bash scripts/check-format.sh
  lap "format" "$t"
fi

if has release; then
  t=$(date +%s)
  stage "dependencies and release build"
  bash scripts/setup.sh --tier test
  lap "release build (with dependencies)" "$t"
  t=$(date +%s)
  stage "release tests"
  seed_test_costs build/release
  ctest --preset release
  lap "release tests" "$t"
else
  bash scripts/install-deps.sh --tier test
fi

if has tidy; then
  t=$(date +%s)
  stage "tidy (naming rules on the changed sources)"
  [ -f build/release/compile_commands.json ] || cmake --preset release >/dev/null
  bash scripts/check-tidy.sh
  lap "tidy" "$t"
fi

# A sanitizer stage: configure + build preset $1, then its test preset. $2: what it is, $3: its tests.
preset_stage() {
  local t
  t=$(date +%s)
  stage "$2 build"
  cmake --preset "$1"
  cmake --build --preset "$1"
  lap "$2 build" "$t"
  t=$(date +%s)
  stage "$2 tests ($3)"
  seed_test_costs "build/$1"
  ctest --preset "$1"
  lap "$2 tests" "$t"
}
if has asan; then preset_stage asan "ASan + UBSan" "fast label"; fi
if has tsan; then preset_stage tsan "TSan" "kernels, determinism"; fi

if has aarch64; then
  t=$(date +%s)
  stage "aarch64 (cross build of the kernels and their tests, run under qemu-aarch64-static)"
  bash scripts/test-aarch64.sh
  lap "aarch64 build + tests" "$t"
fi

if has fuzz; then
  t=$(date +%s)
  stage "fuzzing (build + every reader target)"
  bash scripts/run-fuzz.sh "${CORTEXFOLD_FUZZ_SECONDS:-20}"
  lap "fuzz build + runs" "$t"
fi

echo "=== stage times"
printf '%s' "$summary"
echo "all test stages ($stages) passed in $(($(date +%s) - t0)) s"
