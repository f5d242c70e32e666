#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz; the `fuzz` preset: clang, ASan + UBSan, in
# build/fuzz) and runs each for N seconds, CORTEXFOLD_FUZZ_JOBS (default 2) targets at a time.
# Seed corpus of a target: the files of its format in tests/data/good and tests/data/bad, plus
# tests/fuzz/corpus/<target>/ (fuzz_toml: studies/*.toml, tests/data/studies/*.toml and
# tests/data/bad/config/*.toml);
# dictionary: tests/fuzz/dict/<format>.dict. The working corpus grows in build/fuzz/corpus.
# Prints executions per target; exits non-zero if any target finds a crash, a sanitizer
# report, a leak, a timeout (> 10 s for one input) or an out-of-memory (> 2 GiB).
# A crashing input is left in build/fuzz/artifacts/<target>/: add it to tests/data/bad with a
# MANIFEST.tsv line (readers) or to tests/fuzz/corpus/fuzz_toml (configs) once fixed, so
# every later run replays it.
#   scripts/run-fuzz.sh [seconds-per-target] [target...]   e.g. scripts/run-fuzz.sh 60 fuzz_netgen
#   scripts/run-fuzz.sh --targets        prints every target's name, one a line, and exits
#   scripts/run-fuzz.sh --seeds TARGET   prints TARGET's seed files (relative to the source tree),
#                                        one a line, and exits (no build; tests/cli/fuzz_seeds.sh)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
all=(fuzz_netgen fuzz_medit fuzz_gmsh fuzz_vtu fuzz_off fuzz_stl fuzz_ply fuzz_gifti fuzz_freesurfer
  fuzz_freesurfer_morph fuzz_toml)

seed_globs() {  # file patterns of the target's format
  case "$1" in
    fuzz_netgen) echo "tests/data/good/netgen_*.mesh tests/data/bad/netgen_*.mesh" ;;
    fuzz_medit) echo "tests/data/good/medit_*.mesh tests/data/bad/medit_*.mesh" ;;
    fuzz_gmsh) echo "tests/data/good/*.msh tests/data/bad/*.msh" ;;
    fuzz_vtu) echo "tests/data/good/*.vtu tests/data/bad/*.vtu" ;;
    fuzz_off) echo "tests/data/good/*.off tests/data/bad/*.off" ;;
    fuzz_stl) echo "tests/data/good/*.stl tests/data/bad/*.stl" ;;
    fuzz_ply) echo "tests/data/good/*.ply tests/data/bad/*.ply" ;;
    fuzz_gifti) echo "tests/data/good/*.gii tests/data/bad/*.gii" ;;
    fuzz_freesurfer) echo "tests/data/bad/freesurfer_*.pial tests/data/bad/freesurfer_*.white" ;;
    fuzz_freesurfer_morph) echo "tests/data/bad/freesurfer_morph*" ;;
    fuzz_toml) echo "studies/*.toml tests/data/studies/*.toml tests/data/bad/config/*.toml" ;;
  esac
}

seed_files() {  # target -> its seed files, one a line
  local f
  cd "$root"
  # shellcheck disable=SC2046
  for f in $(seed_globs "$1") tests/fuzz/corpus/"$1"/*; do
    if [ -f "$f" ]; then echo "$f"; fi
  done
}

if [ "${1:-}" = --targets ]; then
  printf '%s\n' "${all[@]}"
  exit 0
fi
if [ "${1:-}" = --seeds ]; then
  seed_files "${2:?--seeds TARGET}"
  exit 0
fi
secs="${1:-30}"
shift || true
build="$root/build/fuzz"
par="${CORTEXFOLD_FUZZ_JOBS:-2}"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=("${all[@]}"); fi
cd "$root"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${targets[@]}"

run_one() {  # target -> build/fuzz/<target>.log and .rc
  local t="$1" corpus="$build/corpus/$1" dict="$root/tests/fuzz/dict/${1#fuzz_}.dict"
  mkdir -p "$corpus" "$build/artifacts/$t"
  local f
  while read -r f; do cp -n "$f" "$corpus/" || true; done < <(seed_files "$t")
  local dict_opt=()
  if [ -f "$dict" ]; then dict_opt=(-dict="$dict"); fi
  local rc=0
  # detect_leaks: a leak in one input is a finding too (third-party process-lifetime
  # allocations are suppressed in tests/sanitizers/lsan.supp).
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1 \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0" \
    "$build/tests/fuzz/$t" -max_total_time="$secs" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "${dict_opt[@]}" -artifact_prefix="$build/artifacts/$t/" "$corpus" \
    >"$build/$t.log" 2>&1 || rc=$?
  echo "$rc" >"$build/$t.rc"
}

for t in "${targets[@]}"; do
  rm -f "$build/$t.rc"
  run_one "$t" &
  while [ "$(jobs -rp | wc -l)" -ge "$par" ]; do wait -n || true; done
done
wait

status=0
printf '%-12s %10s %8s %8s  %s\n' target executions exec/s corpus result
for t in "${targets[@]}"; do
  log="$build/$t.log"
  rc="$(cat "$build/$t.rc" 2>/dev/null || echo missing)"
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  rate="$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  if [ -z "$execs" ]; then execs="$(grep -Eo '^#[0-9]+' "$log" | tail -1 | tr -d '#' || true)"; fi
  ncorp="$(find "$build/corpus/$t" -type f | wc -l)"
  if [ "$rc" = 0 ]; then
    printf '%-12s %10s %8s %8s  ok (%s s)\n' "$t" "${execs:-?}" "${rate:-?}" "$ncorp" "$secs"
  else
    status=1
    printf '%-12s %10s %8s %8s  FAILED (rc=%s)\n' "$t" "${execs:-?}" "${rate:-?}" "$ncorp" "$rc"
    echo "---- $log (last 60 lines); the input is in $build/artifacts/$t/"
    tail -60 "$log"
  fi
done
exit $status
