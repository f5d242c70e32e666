#!/usr/bin/env bash
# Builds the libFuzzer reader targets (tests/fuzz) in build/fuzz with clang and runs each for
# N seconds (default 20), seeded from tests/data/good and tests/data/bad (files of the target's
# format). Prints executions per target; exits non-zero if any target finds a crash.
#   scripts/run-fuzz.sh [seconds] [target...]      e.g. scripts/run-fuzz.sh 60 fuzz_netgen
set -euo pipefail
secs="${1:-20}"
shift || true
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build/fuzz"
jobs="${CORTEXFOLD_JOBS:-2}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCORTEXFOLD_FUZZ=ON \
  -DCORTEXFOLD_BUILD_TESTS=OFF -DCORTEXFOLD_BUILD_BENCH=OFF -DCORTEXFOLD_WERROR=OFF >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(fuzz_netgen fuzz_medit fuzz_gmsh fuzz_vtu fuzz_off fuzz_stl fuzz_ply fuzz_gifti)
fi
cmake --build "$build" --target "${targets[@]}" -j"$jobs"
seed_glob() {
  case "$1" in
    fuzz_netgen) echo "netgen_*.mesh" ;;
    fuzz_medit) echo "medit_*.mesh" ;;
    fuzz_gmsh) echo "*.msh" ;;
    fuzz_vtu) echo "*.vtu" ;;
    fuzz_off) echo "*.off" ;;
    fuzz_stl) echo "*.stl" ;;
    fuzz_ply) echo "*.ply" ;;
    fuzz_gifti) echo "*.gii" ;;
  esac
}
status=0
summary=""
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  mkdir -p "$corpus" "$build/artifacts/$t"
  pat="$(seed_glob "$t")"
  for d in "$root/tests/data/good" "$root/tests/data/bad"; do
    # shellcheck disable=SC2086
    for f in "$d"/$pat; do [ -f "$f" ] && cp -n "$f" "$corpus/" ; done
  done
  log="$build/$t.log"
  set +e
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$build/tests/fuzz/$t" -max_total_time="$secs" -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t/" "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  if [ -z "$execs" ]; then execs="$(grep -Eo '#[0-9]+' "$log" | tail -1 | tr -d '#')"; fi
  if [ $rc -ne 0 ]; then status=1; summary+="$t: FAILED (rc=$rc, see $log and $build/artifacts/$t/)"$'\n'; 
  else summary+="$t: ${execs:-?} executions in ${secs}s, corpus $(ls "$corpus" | wc -l) files"$'\n'; fi
done
printf '%s' "$summary"
exit $status
