#!/usr/bin/env bash
# The fuzzers start from the whole corpus: every reader file of tests/data/good and tests/data/bad
# (MANIFEST.tsv aside) is a seed of a reader target of scripts/run-fuzz.sh, every bad config of
# fuzz_toml, and every target has seeds. The damaged HDF5 results (tests/data/bad/h5) have no
# fuzzer: HDF5 files are read by libhdf5, not by a cortexfold parser; tests/cli/bad_results.sh runs them.
source "$(dirname "$0")/common.sh"
SRC="$CORTEXFOLD_SOURCE_DIR"
seeds="$SCRATCH/seeds.txt"
mapfile -t targets < <(bash "$SRC/scripts/run-fuzz.sh" --targets)
[ "${#targets[@]}" -ge 10 ] && pass_count=$((pass_count + 1)) || { echo "FAIL: run-fuzz.sh --targets lists ${#targets[@]}"; fail=1; }
for t in "${targets[@]}"; do
  bash "$SRC/scripts/run-fuzz.sh" --seeds "$t" > "$SCRATCH/$t.txt" || { echo "FAIL: run-fuzz.sh --seeds $t"; fail=1; }
  n=$(wc -l < "$SCRATCH/$t.txt")
  [ "$n" -ge 3 ] && pass_count=$((pass_count + 1)) || { echo "FAIL: $t has only $n seeds"; fail=1; }
  cat "$SCRATCH/$t.txt" >> "$seeds"
done
n=0
for f in "$SRC"/tests/data/good/* "$SRC"/tests/data/bad/* "$SRC"/tests/data/bad/config/*.toml; do
  [ -f "$f" ] || continue
  case "$(basename "$f")" in MANIFEST.tsv) continue ;; esac
  rel="${f#"$SRC"/}"
  n=$((n + 1))
  grep -qxF -- "$rel" "$seeds" && pass_count=$((pass_count + 1)) || { echo "FAIL: $rel seeds no fuzzer"; fail=1; }
done
echo "$n corpus files checked"
[ "$n" -ge 100 ] || { echo "FAIL: only $n corpus files"; fail=1; }
finish
